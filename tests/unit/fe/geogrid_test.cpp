#include "fedem/fe/geogrid.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <set>

#include "fedem/core/error.hpp"

namespace fedem::fe {
namespace {

/// Volume of a hex8 with planar faces, split into six tetrahedra around the diagonal 0-6.
double hex_volume(const Mesh& m, Index e) {
  const auto& h = m.elements[static_cast<std::size_t>(e)];
  auto x = [&](int k) { return m.nodes[static_cast<std::size_t>(h[static_cast<std::size_t>(k)])]; };
  static constexpr int kTets[6][3] = {{1, 2, 6}, {2, 3, 6}, {3, 7, 6}, {7, 4, 6}, {4, 5, 6}, {5, 1, 6}};
  double v = 0.0;
  for (const auto& t : kTets) v += (x(t[0]) - x(0)).dot((x(t[1]) - x(0)).cross(x(t[2]) - x(0))) / 6.0;
  return v;
}

Vec3 face_area_vector(const Mesh& m, const ExteriorFace& f) {
  const auto p = [&](int k) { return m.nodes[static_cast<std::size_t>(f.nodes[static_cast<std::size_t>(k)])]; };
  return 0.5 * (p(2) - p(0)).cross(p(3) - p(1));
}

/// Plan area of a grid whose junctions have plan size jl × jw.
double plan_area(const GeogridParams& p, double jl, double jw) {
  return p.longitudinal_count * p.longitudinal_width * (p.length - p.transverse_count * jl) +
         p.transverse_count * p.transverse_width * (p.width - p.longitudinal_count * jw) +
         p.longitudinal_count * p.transverse_count * jl * jw;
}

TEST(Geogrid, PulloutPresetMatchesThePapersDescription) {
  const GeogridParams p = pullout_ss1_geogrid();
  const Mesh m = make_geogrid(p);
  EXPECT_NO_THROW(m.validate());
  // Paper §3.1: "over 1300 finite elements and 20,000 interface elements" (4 triangles per quad).
  EXPECT_GT(m.element_count(), 1300);
  const auto faces = exterior_faces(m);
  EXPECT_GT(4 * faces.size(), 19000u);
  EXPECT_LT(4 * faces.size(), 23000u);
  std::set<int> longitudinal, transverse, junction;
  for (Index e = 0; e < m.element_count(); ++e) {
    const auto es = static_cast<std::size_t>(e);
    switch (m.member[es]) {
      case MemberTag::kLongitudinal: longitudinal.insert(m.member_index[es]); break;
      case MemberTag::kTransverse: transverse.insert(m.member_index[es]); break;
      case MemberTag::kJunction: junction.insert(m.member_index[es]); break;
      case MemberTag::kNone: ADD_FAILURE() << "untagged element " << e; break;
      case MemberTag::kClamp: ADD_FAILURE() << "clamp lead element " << e << " without a lead"; break;
    }
  }
  EXPECT_EQ(longitudinal.size(), 8u);
  EXPECT_EQ(*longitudinal.rbegin(), 7);
  EXPECT_EQ(transverse.size(), 19u);
  EXPECT_EQ(*transverse.rbegin(), 18);
  EXPECT_EQ(junction.size(), 8u * 19u);
  EXPECT_EQ(m.element_sets.at("longitudinal").size() + m.element_sets.at("transverse").size() +
                m.element_sets.at("junction").size(),
            static_cast<std::size_t>(m.element_count()));
}

TEST(Geogrid, FootingPresetHasTheMemberCounts) {
  const GeogridParams p = footing_ss0_geogrid();
  const Mesh m = make_geogrid(p);
  std::set<int> longitudinal, transverse;
  for (Index e = 0; e < m.element_count(); ++e) {
    if (m.member[static_cast<std::size_t>(e)] == MemberTag::kLongitudinal)
      longitudinal.insert(m.member_index[static_cast<std::size_t>(e)]);
    if (m.member[static_cast<std::size_t>(e)] == MemberTag::kTransverse)
      transverse.insert(m.member_index[static_cast<std::size_t>(e)]);
  }
  EXPECT_EQ(longitudinal.size(), 11u);
  EXPECT_EQ(transverse.size(), 21u);
  double xmax = -1.0, ymax = -1.0;
  for (const Vec3& x : m.nodes) {
    xmax = std::max(xmax, x.x());
    ymax = std::max(ymax, x.y());
  }
  EXPECT_NEAR(xmax, 0.76, 1e-12);
  EXPECT_NEAR(ymax, 0.30, 1e-12);
}

// A conforming mesh has no interior face counted as exterior: the boundary area then equals the
// analytic surface of the grid (top + bottom + rib and junction sides). Volume checks the cells.
TEST(Geogrid, UniformThicknessMeshIsConformingAndFillsTheGrid) {
  GeogridParams p = pullout_ss1_geogrid();
  const Mesh m = make_geogrid(p);
  const double t = p.longitudinal_thickness;
  const double area = plan_area(p, p.transverse_width, p.longitudinal_width);
  double volume = 0.0;
  for (Index e = 0; e < m.element_count(); ++e) volume += hex_volume(m, e);
  EXPECT_NEAR(volume, area * t, 1e-9 * area * t);
  const double perimeter =
      p.longitudinal_count * (2.0 * (p.length - p.transverse_count * p.transverse_width) + 2.0 * p.longitudinal_width) +
      p.transverse_count * (2.0 * (p.width - p.longitudinal_count * p.longitudinal_width) + 2.0 * p.transverse_width);
  double surface = 0.0;
  Vec3 closure = Vec3::Zero();
  for (const auto& f : exterior_faces(m)) {
    const Vec3 a = face_area_vector(m, f);
    surface += a.norm();
    closure += a;
  }
  EXPECT_NEAR(surface, 2.0 * area + perimeter * t, 1e-9 * surface);
  EXPECT_LT(closure.norm(), 1e-12 * surface);  // a closed surface: outward areas sum to zero
}

TEST(Geogrid, ThickJunctionsStayConforming) {
  GeogridParams p;
  p.length = 0.12;
  p.width = 0.09;
  p.longitudinal_count = 3;
  p.transverse_count = 4;
  p.longitudinal_width = 4e-3;
  p.transverse_width = 5e-3;
  p.longitudinal_thickness = 0.8e-3;
  p.transverse_thickness = 1.2e-3;
  p.junction_length = 8e-3;
  p.junction_width = 9e-3;
  p.junction_thickness = 2.0e-3;
  p.elements_across = 2;
  p.elements_along = 3;
  p.elements_through_thickness = 2;
  const Mesh m = make_geogrid(p);
  EXPECT_NO_THROW(m.validate());
  const double jl = 8e-3, jw = 9e-3;
  const double vol_l = p.longitudinal_count * p.longitudinal_width * (p.length - p.transverse_count * jl) *
                       p.longitudinal_thickness;
  const double vol_t = p.transverse_count * p.transverse_width * (p.width - p.longitudinal_count * jw) *
                       p.transverse_thickness;
  const double vol_j = p.longitudinal_count * p.transverse_count * jl * jw * p.junction_thickness;
  double volume = 0.0;
  for (Index e = 0; e < m.element_count(); ++e) volume += hex_volume(m, e);
  EXPECT_NEAR(volume, vol_l + vol_t + vol_j, 1e-9 * volume);
  // Surface: top and bottom of every part, rib sides, and the junction sides not covered by ribs.
  const double nl = p.longitudinal_count, nt = p.transverse_count;
  const double sides_l = nl * (2.0 * (p.length - nt * jl) + 2.0 * p.longitudinal_width) * p.longitudinal_thickness;
  const double sides_t = nt * (2.0 * (p.width - nl * jw) + 2.0 * p.transverse_width) * p.transverse_thickness;
  const double sides_j = nl * nt *
                         (2.0 * (jl + jw) * p.junction_thickness -
                          2.0 * p.longitudinal_width * p.longitudinal_thickness -
                          2.0 * p.transverse_width * p.transverse_thickness);
  double surface = 0.0;
  for (const auto& f : exterior_faces(m)) surface += face_area_vector(m, f).norm();
  EXPECT_NEAR(surface, 2.0 * plan_area(p, jl, jw) + sides_l + sides_t + sides_j, 1e-9 * surface);
}

TEST(Geogrid, ClampAndFarEndNodeSetsAreTheEndFaces) {
  const GeogridParams p = pullout_ss1_geogrid();
  const Mesh m = make_geogrid(p);
  const auto& clamp = m.node_sets.at("clamp");
  const auto& far_end = m.node_sets.at("far_end");
  // One element across and through the thickness: 2 × 2 nodes at each end of 8 members.
  EXPECT_EQ(clamp.size(), 8u * 4u);
  EXPECT_EQ(far_end.size(), 8u * 4u);
  std::size_t on_front = 0, on_back = 0;
  for (const Vec3& x : m.nodes) {
    on_front += std::abs(x.x()) < 1e-12;
    on_back += std::abs(x.x() - p.length) < 1e-12;
  }
  EXPECT_EQ(on_front, clamp.size());
  EXPECT_EQ(on_back, far_end.size());
  for (Index n : clamp) EXPECT_NEAR(m.nodes[static_cast<std::size_t>(n)].x(), 0.0, 1e-12);
  for (Index n : far_end) EXPECT_NEAR(m.nodes[static_cast<std::size_t>(n)].x(), p.length, 1e-12);
  for (int j = 0; j < 8; ++j) {
    const auto& line = m.node_sets.at("longitudinal_" + std::to_string(j));
    for (Index n : line)
      EXPECT_LE(std::abs(m.nodes[static_cast<std::size_t>(n)].y() - longitudinal_member_y(p, j)),
                0.5 * p.longitudinal_width + 1e-12);
  }
}

// A clamp lead continues each longitudinal member ahead of x = 0 over [−clamp_length, 0]: rib
// elements cut like an end stub (round(4 × 30 / 21.77) = 6 along), tagged as the clamp's with the
// index of the member they continue, every one of whose nodes is in the clamp set; the mesh at
// x ≥ 0 is the lead-less one.
TEST(Geogrid, ClampLeadExtendsTheLongitudinalMembersIntoTheClampSet) {
  const GeogridParams plain = pullout_ss1_geogrid();
  GeogridParams p = plain;
  p.clamp_length = 0.03;
  const Mesh a = make_geogrid(plain);
  const Mesh m = make_geogrid(p);
  EXPECT_NO_THROW(m.validate());
  EXPECT_EQ(m.element_count(), a.element_count() + 8 * 6);
  EXPECT_EQ(m.node_count(), a.node_count() + 8 * 6 * 4);
  double x_min = 0.0;
  for (const Vec3& x : m.nodes) x_min = std::min(x_min, x.x());
  EXPECT_NEAR(x_min, -0.03, 1e-15);
  std::set<Index> clamp(m.node_sets.at("clamp").begin(), m.node_sets.at("clamp").end());
  for (Index n = 0; n < m.node_count(); ++n)
    EXPECT_EQ(clamp.count(n) == 1, m.nodes[static_cast<std::size_t>(n)].x() <= 1e-12) << "node " << n;
  EXPECT_EQ(clamp.size(), a.node_sets.at("clamp").size() + 8u * 6u * 4u);
  EXPECT_EQ(m.node_sets.at("far_end").size(), a.node_sets.at("far_end").size());
  for (Index n : m.node_sets.at("far_end")) EXPECT_NEAR(m.nodes[static_cast<std::size_t>(n)].x(), p.length, 1e-12);
  std::size_t lead_elements = 0;
  for (Index e = 0; e < m.element_count(); ++e) {
    const auto es = static_cast<std::size_t>(e);
    Vec3 centre = Vec3::Zero();
    for (Index n : m.elements[es]) centre += m.nodes[static_cast<std::size_t>(n)] / 8.0;
    if (centre.x() > 0.0) continue;
    ++lead_elements;
    EXPECT_EQ(m.member[es], MemberTag::kClamp);
    const int j = m.member_index[es];
    EXPECT_LE(std::abs(centre.y() - longitudinal_member_y(p, j)), 0.5 * p.longitudinal_width);
    for (Index n : m.elements[es]) EXPECT_EQ(clamp.count(n), 1u);
  }
  EXPECT_EQ(lead_elements, 8u * 6u);
  EXPECT_EQ(m.element_sets.at("clamp_lead").size(), lead_elements);
  EXPECT_EQ(m.element_sets.at("longitudinal").size(), a.element_sets.at("longitudinal").size());
  // The member node sets hold the grid's nodes only: the lead's are not in them.
  for (int j = 0; j < 8; ++j)
    for (Index n : m.node_sets.at("longitudinal_" + std::to_string(j)))
      EXPECT_GE(m.nodes[static_cast<std::size_t>(n)].x(), -1e-12);
}

// The bearing faces of Eq. 13 are the ±x faces of transverse members: each transverse member
// has two of them per element along y (7 gaps × 4 elements + 2 stubs × 2 elements).
TEST(Geogrid, ExteriorFacesCarryTheirElementsTag) {
  const GeogridParams p = pullout_ss1_geogrid();
  const Mesh m = make_geogrid(p);
  std::size_t bearing = 0;
  for (const auto& f : exterior_faces(m)) {
    const Vec3 n = face_area_vector(m, f).normalized();
    if (m.member[static_cast<std::size_t>(f.element)] == MemberTag::kTransverse && std::abs(n.x()) > 0.999) ++bearing;
  }
  EXPECT_EQ(bearing, 19u * 2u * (7u * 4u + 2u * 2u));
}

TEST(Geogrid, PlacementIsARigidMotionOfTheLocalMesh) {
  GeogridParams p = pullout_ss1_geogrid();
  const Mesh local = make_geogrid(p);
  p.origin = Vec3(0.1, -0.2, 0.35);
  p.orientation = (Eigen::AngleAxisd(0.5, Vec3::UnitZ()) * Eigen::AngleAxisd(0.2, Vec3(1, 1, 0).normalized()))
                      .toRotationMatrix();
  const Mesh placed = make_geogrid(p);
  ASSERT_EQ(placed.node_count(), local.node_count());
  EXPECT_EQ(placed.elements, local.elements);
  for (Index n = 0; n < local.node_count(); ++n) {
    const auto ns = static_cast<std::size_t>(n);
    EXPECT_LT((placed.nodes[ns] - (p.origin + p.orientation * local.nodes[ns])).norm(), 1e-14);
  }
  EXPECT_NO_THROW(placed.validate());
}

TEST(Geogrid, AnalyticStiffnessEstimate) {
  GeogridParams p = pullout_ss1_geogrid();
  const double e = 2.8e9;
  // Uniform section along every longitudinal line: J = E n_L b t / W.
  EXPECT_NEAR(tensile_stiffness_estimate(p, e),
              e * 8 * p.longitudinal_width * p.longitudinal_thickness / p.width, 1e-9 * 285.6e3);
  // A doubled junction section (thickness ×2) halves the compliance of the junction lengths.
  p.junction_thickness = 2.0 * p.longitudinal_thickness;
  const double a = p.longitudinal_width * p.longitudinal_thickness;
  const double rib = p.length - 19 * p.transverse_width, joint = 19 * p.transverse_width;
  EXPECT_NEAR(tensile_stiffness_estimate(p, e), 8 * e * p.length / (p.width * (rib / a + joint / (2.0 * a))),
              1e-9 * 285.6e3);
}

TEST(Geogrid, RejectsBadParameters) {
  auto expect_error = [](GeogridParams p, const char* what) {
    try {
      (void)make_geogrid(p);
      ADD_FAILURE() << "no error for " << what;
    } catch (const InputError& err) {
      EXPECT_NE(std::string(err.what()).find(what), std::string::npos) << err.what();
    }
  };
  GeogridParams p = pullout_ss1_geogrid();
  p.transverse_width = 0.03;  // wider than the 26.3 mm pitch
  expect_error(p, "junctions overlap along x");
  p = pullout_ss1_geogrid();
  p.longitudinal_count = 0;
  expect_error(p, "longitudinal_count");
  p = pullout_ss1_geogrid();
  p.junction_width = 1e-3;  // narrower than the rib it joins
  expect_error(p, "junction_width");
  p = pullout_ss1_geogrid();
  p.orientation(0, 0) = 2.0;
  expect_error(p, "orientation");
  p = pullout_ss1_geogrid();
  p.orientation = -Mat3::Identity();  // a reflection would invert every element
  expect_error(p, "orientation");
  p = pullout_ss1_geogrid();
  p.elements_along = 0;
  expect_error(p, "elements_along");
  p = pullout_ss1_geogrid();
  p.clamp_length = -1e-3;
  expect_error(p, "clamp_length");
}

}  // namespace
}  // namespace fedem::fe
