#include "fedem/fe/geogrid.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "fedem/core/error.hpp"

namespace fedem::fe {
namespace {

/// What a plan interval along one axis is: a gap between junctions (or an end stub), the band of
/// the member crossing this axis, or a junction flange (junction wider than that band).
enum class Span { kGap, kBand, kFlange };

/// Breakpoints of one plan axis: intervals [coord[k], coord[k+1]] with their kind and, for bands
/// and flanges, the member they belong to.
struct Axis {
  std::vector<double> coord;
  std::vector<Span> span;
  std::vector<int> member;
  std::size_t lead_cells = 0;  ///< intervals of the lead [−lead, 0] at the start
};

void add_interval(Axis& axis, double end, int divisions, Span span, int member) {
  const double start = axis.coord.back();
  for (int k = 1; k <= divisions; ++k) {
    axis.coord.push_back(k == divisions ? end : start + (end - start) * k / divisions);
    axis.span.push_back(span);
    axis.member.push_back(member);
  }
}

/// Cuts [0, extent] for `count` members of plan width `band` centred in equal pitches, each inside
/// a junction of size `junction` ≥ band, preceded by a lead [−lead, 0] (a gap interval; none when
/// lead = 0). Gaps get `along` elements, end stubs and the lead proportionally fewer (at least
/// one), bands `across`, flanges one.
Axis make_axis(double extent, int count, double band, double junction, int across, int along, double lead = 0.0) {
  const double pitch = extent / count;
  const double gap = pitch - junction;
  Axis axis;
  auto stub_divisions = [&](double len) {
    return std::max(1, static_cast<int>(std::lround(along * len / gap)));
  };
  axis.coord.push_back(-lead);
  if (lead > 0.0) {
    axis.lead_cells = static_cast<std::size_t>(stub_divisions(lead));
    add_interval(axis, 0.0, static_cast<int>(axis.lead_cells), Span::kGap, -1);
  }
  for (int i = 0; i < count; ++i) {
    const double centre = (i + 0.5) * pitch;
    const double j0 = centre - 0.5 * junction;
    add_interval(axis, j0, i == 0 ? stub_divisions(j0) : along, Span::kGap, -1);
    if (junction > band) add_interval(axis, centre - 0.5 * band, 1, Span::kFlange, i);
    add_interval(axis, centre + 0.5 * band, across, Span::kBand, i);
    if (junction > band) add_interval(axis, centre + 0.5 * junction, 1, Span::kFlange, i);
  }
  add_interval(axis, extent, stub_divisions(extent - axis.coord.back()), Span::kGap, -1);
  return axis;
}

void require(bool ok, const std::string& what) {
  if (!ok) throw InputError("geogrid: " + what);
}

double junction_length_of(const GeogridParams& p) {
  return p.junction_length > 0.0 ? p.junction_length : p.transverse_width;
}
double junction_width_of(const GeogridParams& p) {
  return p.junction_width > 0.0 ? p.junction_width : p.longitudinal_width;
}

}  // namespace

void GeogridParams::validate() const {
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  require(positive(length), "length must be positive and finite");
  require(positive(width), "width must be positive and finite");
  require(longitudinal_count >= 1, "longitudinal_count must be at least 1");
  require(transverse_count >= 1, "transverse_count must be at least 1");
  require(positive(longitudinal_width), "longitudinal_width must be positive");
  require(positive(longitudinal_thickness), "longitudinal_thickness must be positive");
  require(positive(transverse_width), "transverse_width must be positive");
  require(positive(transverse_thickness), "transverse_thickness must be positive");
  require(positive(junction_thickness), "junction_thickness must be positive");
  require(std::isfinite(junction_length) && junction_length >= 0.0, "junction_length must be zero or positive");
  require(std::isfinite(junction_width) && junction_width >= 0.0, "junction_width must be zero or positive");
  const double jl = junction_length_of(*this);
  const double jw = junction_width_of(*this);
  require(jl >= transverse_width, "junction_length must be at least transverse_width");
  require(jw >= longitudinal_width, "junction_width must be at least longitudinal_width");
  require(jl < length / transverse_count,
          "junctions overlap along x: junction_length (or transverse_width) must be below length / transverse_count");
  require(jw < width / longitudinal_count,
          "junctions overlap along y: junction_width (or longitudinal_width) must be below width / longitudinal_count");
  require(std::isfinite(clamp_length) && clamp_length >= 0.0, "clamp_length must be zero or positive");
  require(elements_across >= 1, "elements_across must be at least 1");
  require(elements_along >= 1, "elements_along must be at least 1");
  require(elements_through_thickness >= 1, "elements_through_thickness must be at least 1");
  require(origin.allFinite(), "origin must be finite");
  require(orientation.allFinite() && (orientation.transpose() * orientation - Mat3::Identity()).norm() < 1e-9 &&
              orientation.determinant() > 0.0,
          "orientation must be a rotation matrix (orthonormal, determinant +1)");
}

GeogridParams pullout_ss1_geogrid() {
  GeogridParams p;
  p.length = 0.5;
  p.width = 0.3;
  p.longitudinal_count = 8;
  p.transverse_count = 19;
  p.longitudinal_thickness = p.transverse_thickness = p.junction_thickness = 0.76e-3;
  // Analytic first estimate (tensile_stiffness_estimate): n_L b t = J W / E
  // = 285.6e3 × 0.3 / 2.8e9 = 30.6 mm², b = 30.6 / (8 × 0.76) = 5.03 mm. On this mesh the
  // transverse ribs stiffen the junctions and the FE gives 319 kN/m with b = 5.03 mm; b = 4.53 mm
  // gives 285.8 kN/m (docs/geogrid.md, tests/verification/fe/tensile_index_test.cpp).
  p.longitudinal_width = 4.53e-3;
  p.transverse_width = 4.53e-3;
  p.elements_across = 1;
  p.elements_along = 4;
  return p;
}

GeogridParams footing_ss0_geogrid() {
  GeogridParams p;
  p.length = 0.76;
  p.width = 0.3;
  p.longitudinal_count = 11;
  p.transverse_count = 21;
  p.longitudinal_thickness = p.transverse_thickness = p.junction_thickness = 0.76e-3;
  // Analytic first estimate: n_L b t = 182e3 × 0.3 / 1.4e9 = 39.0 mm², b = 39.0 / (11 × 0.76)
  // = 4.66 mm; the FE on this mesh gives 194 kN/m with it, and 182.2 kN/m with b = 4.38 mm.
  p.longitudinal_width = 4.38e-3;
  p.transverse_width = 4.38e-3;
  p.elements_across = 1;
  p.elements_along = 4;
  return p;
}

double transverse_member_x(const GeogridParams& params, int i) {
  require(i >= 0 && i < params.transverse_count, "transverse member index out of range");
  return (i + 0.5) * params.length / params.transverse_count;
}

double longitudinal_member_y(const GeogridParams& params, int j) {
  require(j >= 0 && j < params.longitudinal_count, "longitudinal member index out of range");
  return (j + 0.5) * params.width / params.longitudinal_count;
}

double tensile_stiffness_estimate(const GeogridParams& params, double youngs_modulus) {
  params.validate();
  const double jl = junction_length_of(params);
  const double rib_area = params.longitudinal_width * params.longitudinal_thickness;
  const double junction_area = junction_width_of(params) * params.junction_thickness;
  const double rib_length = params.length - params.transverse_count * jl;
  const double compliance_per_modulus = rib_length / rib_area + params.transverse_count * jl / junction_area;
  return params.longitudinal_count * youngs_modulus * params.length / (params.width * compliance_per_modulus);
}

Mesh make_geogrid(const GeogridParams& params) {
  params.validate();
  const Axis ax = make_axis(params.length, params.transverse_count, params.transverse_width,
                            junction_length_of(params), params.elements_across, params.elements_along,
                            params.clamp_length);
  // Plan columns at local x ≤ 0: the front end face, and the whole rigid clamp lead when there is one.
  const std::size_t clamp_columns = ax.lead_cells;
  const Axis ay = make_axis(params.width, params.longitudinal_count, params.longitudinal_width,
                            junction_width_of(params), params.elements_across, params.elements_along);

  // Thickness levels: ±t/2 of every member kind, each slab cut into elements_through_thickness.
  std::vector<double> levels;
  for (double t : {params.longitudinal_thickness, params.transverse_thickness, params.junction_thickness}) {
    levels.push_back(-0.5 * t);
    levels.push_back(0.5 * t);
  }
  std::sort(levels.begin(), levels.end());
  const double tol = 1e-9 * *std::max_element(levels.begin(), levels.end());
  levels.erase(std::unique(levels.begin(), levels.end(), [&](double a, double b) { return b - a <= tol; }),
               levels.end());
  std::vector<double> az{levels.front()};
  for (std::size_t k = 1; k < levels.size(); ++k)
    for (int s = 1; s <= params.elements_through_thickness; ++s)
      az.push_back(s == params.elements_through_thickness
                       ? levels[k]
                       : levels[k - 1] + (levels[k] - levels[k - 1]) * s / params.elements_through_thickness);

  const std::size_t nx = ax.span.size(), ny = ay.span.size(), nz = az.size() - 1;
  std::vector<Index> node_id((nx + 1) * (ny + 1) * (nz + 1), -1);
  auto grid_index = [&](std::size_t i, std::size_t j, std::size_t k) { return (i * (ny + 1) + j) * (nz + 1) + k; };

  Mesh mesh;
  std::vector<std::size_t> node_grid_x;  // plan column index along x of each created node
  auto node_at = [&](std::size_t i, std::size_t j, std::size_t k) {
    Index& id = node_id[grid_index(i, j, k)];
    if (id < 0) {
      id = mesh.node_count();
      const Vec3 local(ax.coord[i], ay.coord[j], az[k]);
      mesh.nodes.push_back(params.origin + params.orientation * local);
      node_grid_x.push_back(i);
    }
    return id;
  };

  const int n_l = params.longitudinal_count;
  for (std::size_t i = 0; i < nx; ++i) {
    for (std::size_t j = 0; j < ny; ++j) {
      const Span sx = ax.span[i], sy = ay.span[j];
      MemberTag tag = MemberTag::kNone;
      int index = -1;
      double thickness = 0.0;
      if (sx != Span::kGap && sy != Span::kGap) {
        tag = MemberTag::kJunction;
        index = ax.member[i] * n_l + ay.member[j];
        thickness = params.junction_thickness;
      } else if (sx == Span::kGap && sy == Span::kBand) {
        tag = i < clamp_columns ? MemberTag::kClamp : MemberTag::kLongitudinal;
        index = ay.member[j];
        thickness = params.longitudinal_thickness;
      } else if (sx == Span::kBand && sy == Span::kGap) {
        tag = MemberTag::kTransverse;
        index = ax.member[i];
        thickness = params.transverse_thickness;
      } else {
        continue;  // aperture, or a junction flange corner beside a rib
      }
      for (std::size_t k = 0; k < nz; ++k) {
        if (std::abs(0.5 * (az[k] + az[k + 1])) > 0.5 * thickness) continue;
        mesh.elements.push_back(Hex8{node_at(i, j, k), node_at(i + 1, j, k), node_at(i + 1, j + 1, k),
                                     node_at(i, j + 1, k), node_at(i, j, k + 1), node_at(i + 1, j, k + 1),
                                     node_at(i + 1, j + 1, k + 1), node_at(i, j + 1, k + 1)});
        mesh.member.push_back(tag);
        mesh.member_index.push_back(index);
      }
    }
  }

  auto& clamp = mesh.node_sets["clamp"];
  auto& far_end = mesh.node_sets["far_end"];
  for (Index n = 0; n < mesh.node_count(); ++n) {
    if (node_grid_x[static_cast<std::size_t>(n)] <= clamp_columns) clamp.push_back(n);
    if (node_grid_x[static_cast<std::size_t>(n)] == nx) far_end.push_back(n);
  }
  std::vector<std::vector<Index>> member_nodes(static_cast<std::size_t>(n_l));
  auto& set_l = mesh.element_sets["longitudinal"];
  auto& set_t = mesh.element_sets["transverse"];
  auto& set_j = mesh.element_sets["junction"];
  std::vector<Index> set_c;
  for (Index e = 0; e < mesh.element_count(); ++e) {
    const auto es = static_cast<std::size_t>(e);
    switch (mesh.member[es]) {
      case MemberTag::kLongitudinal: {
        set_l.push_back(e);
        auto& nodes = member_nodes[static_cast<std::size_t>(mesh.member_index[es])];
        nodes.insert(nodes.end(), mesh.elements[es].begin(), mesh.elements[es].end());
        break;
      }
      case MemberTag::kTransverse: set_t.push_back(e); break;
      case MemberTag::kJunction: set_j.push_back(e); break;
      case MemberTag::kClamp: set_c.push_back(e); break;
      case MemberTag::kNone: break;
    }
  }
  if (!set_c.empty()) mesh.element_sets["clamp_lead"] = std::move(set_c);
  for (int j = 0; j < n_l; ++j) {
    auto& nodes = member_nodes[static_cast<std::size_t>(j)];
    std::sort(nodes.begin(), nodes.end());
    nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
    mesh.node_sets["longitudinal_" + std::to_string(j)] = std::move(nodes);
  }
  mesh.validate();
  return mesh;
}

}  // namespace fedem::fe
