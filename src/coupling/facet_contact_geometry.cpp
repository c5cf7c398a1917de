#include "fedem/coupling/facet_contact_geometry.hpp"

#include <algorithm>

#include "fedem/coupling/quad_face.hpp"

namespace fedem::coupling {
namespace {

/// Squared distance [m²] from x to the axis-aligned box [lo, hi]: a lower bound of the
/// squared distance from x to anything inside the box (a facet lies inside its box).
double box_gap2(const Vec3& x, const Vec3& lo, const Vec3& hi) {
  return (lo - x).cwiseMax(x - hi).cwiseMax(0.0).squaredNorm();
}

}  // namespace

void SphereFacetNarrowPhase::find(const FacetSet& facets, const Vec3& centre, double radius,
                                  std::span<const Index> candidates, std::span<const PatchSide> sides,
                                  std::vector<FacetContact>& out) {
  out.clear();
  tentative_.clear();
  candidates_.clear();
  for (Index f : candidates) {
    Candidate c;
    c.patch = facets.facet_patch(f);
    c.facet = f;
    c.gap2 = box_gap2(centre, facets.box_min(f), facets.box_max(f));
    candidates_.push_back(c);
  }
  // Group by patch, facets ascending: the result does not depend on the candidates' order. The
  // coupled solver passes lists already in this order (CoupledSolver::collect_candidates), so
  // the sort is skipped then.
  auto before = [](const Candidate& a, const Candidate& b) {
    return a.patch != b.patch ? a.patch < b.patch : a.facet < b.facet;
  };
  if (std::adjacent_find(candidates_.begin(), candidates_.end(),
                         [&](const Candidate& a, const Candidate& b) { return !before(a, b); }) != candidates_.end()) {
    std::sort(candidates_.begin(), candidates_.end(), before);
    candidates_.erase(std::unique(candidates_.begin(), candidates_.end(),
                                  [](const Candidate& a, const Candidate& b) { return a.facet == b.facet; }),
                      candidates_.end());
  }

  // Closest point of candidate c to the centre, computed at most once per call.
  auto evaluate = [&](Candidate& c) {
    if (c.evaluated) return;
    c.evaluated = true;
    c.closest = closest_point_on_triangle(centre, facets.vertex(c.facet, 0), facets.vertex(c.facet, 1),
                                          facets.vertex(c.facet, 2));
    const Vec3 gap = centre - c.closest.point;
    c.distance = gap.norm();
    // Behind the surface only when the closest point is inside a face and the centre is on
    // the inner side of its plane. A closest point on an edge or vertex means the centre is
    // outside: from inside a solid the nearest surface point lies on a face (on a convex solid
    // always), and an open patch (a junction's top and bottom) has no inside at its rim.
    c.outside = c.closest.region != TriangleRegion::kFace || gap.dot(facets.normal(c.facet)) >= 0.0;
  };
  // Pruning by boxes: a facet whose box is farther than d from the centre is farther than d
  // itself, so it cannot be (nor tie) a minimum already at d. `slack` [m] keeps the test on the
  // safe side of round-off: the computed closest point may leave its box by a few ulps of the
  // coordinates, far below 1e-9 (r + |x|∞). Pruning only skips facets that cannot change the
  // answer, so the contacts are bitwise those of evaluating every candidate.
  const double slack = 1e-9 * (radius + centre.cwiseAbs().maxCoeff());
  auto beyond = [&](const Candidate& c, double d) { return c.gap2 > (d + slack) * (d + slack); };

  // Unit direction from p to the centre; the facet normal when the centre lies on the facet.
  auto direction = [&](const Candidate& c) -> Vec3 {
    return c.distance > 0.0 ? Vec3((centre - c.closest.point) / c.distance) : facets.normal(c.facet);
  };
  // Contact against candidate c: pushed out along the direction if outside, back if behind.
  auto make = [&](const Candidate& c, bool behind) {
    FacetContact k;
    k.patch = c.patch;
    k.facet = c.facet;
    k.quad = FacetSet::facet_quad(c.facet);
    k.region = c.closest.region;
    k.facet_point = c.closest.point;
    k.behind = behind;
    k.normal = behind ? Vec3(-direction(c)) : direction(c);
    k.overlap = behind ? radius + c.distance : radius - c.distance;
    return k;
  };

  const std::size_t n = candidates_.size();
  for (std::size_t begin = 0; begin < n;) {
    const Index patch = candidates_[begin].patch;
    std::size_t end = begin;
    std::size_t nearest_box = begin;
    while (end < n && candidates_[end].patch == patch) {
      if (candidates_[end].gap2 < candidates_[nearest_box].gap2) nearest_box = end;
      ++end;
    }

    Vec3 side = Vec3::Zero();
    for (const PatchSide& s : sides)
      if (s.patch == patch) side = s.normal;
    const bool has_side = side.squaredNorm() > 0.0;
    // A new contact needs d < r: no facet of the patch is nearer than its box.
    if (!has_side && beyond(candidates_[nearest_box], radius)) {
      begin = end;
      continue;
    }

    // The closest point of the patch: the minimum of (distance, candidate order), so the first
    // facet wins an exact tie whatever the order of evaluation. Start from the nearest box, the
    // likely minimum, to prune the most.
    std::size_t best = nearest_box;
    evaluate(candidates_[best]);
    for (std::size_t i = begin; i < end; ++i) {
      Candidate& c = candidates_[i];
      if (i == best || beyond(c, candidates_[best].distance)) continue;
      evaluate(c);
      if (c.distance < candidates_[best].distance || (c.distance == candidates_[best].distance && i < best)) best = i;
    }
    const Candidate& b = candidates_[best];

    FacetContact k;
    std::size_t from = best;
    if (!has_side) {
      // A new contact: the centre must be within r of the surface (a centre deep inside a
      // member, more than r behind its nearest face, is not a contact).
      if (b.distance < radius) k = make(b, !b.outside);
    } else if (b.outside && direction(b).dot(side) > 0.0) {
      k = make(b, false);  // the sphere is still on the side it was on
    } else {
      // The centre is behind the surface or has passed through the member: take the facets that
      // face the side the sphere came from (first wins a tie, in candidate order).
      std::size_t facing = end;
      for (std::size_t i = begin; i < end; ++i) {
        Candidate& c = candidates_[i];
        if (!(facets.normal(c.facet).dot(side) > 0.0) || (facing != end && beyond(c, candidates_[facing].distance)))
          continue;
        evaluate(c);
        if (facing == end || c.distance < candidates_[facing].distance) facing = i;
      }
      // Behind is judged against the stored side: the centre is past the facing surface.
      if (facing != end) from = facing;
      const Candidate& c = candidates_[from];
      k = make(c, (centre - c.closest.point).dot(side) < 0.0);
    }
    if (k.overlap > 0.0) {
      out.push_back(k);
      tentative_.push_back({begin, end, from, has_side});
    }
    begin = end;
  }

  // Seams between patches: drop a contact whose point lies on another touched patch that is
  // closer (larger Δ_N, lower patch on a tie); it is dropped in favour of the closest such patch.
  // Decisions use the full set, then compact.
  if (out.size() >= 2) {
    const double on_surface_tol = 1e-9 * radius;  // far above the round-off of a shared edge
    auto closer = [&](std::size_t j, std::size_t i) {
      return out[j].overlap > out[i].overlap || (out[j].overlap == out[i].overlap && out[j].patch < out[i].patch);
    };
    // p lies on the patch of tentative contact j: within the tolerance of one of its candidate
    // facets (facets whose box is farther cannot be).
    auto on_patch = [&](const Vec3& p, std::size_t j) {
      const double reach = on_surface_tol + 1e-9 * p.cwiseAbs().maxCoeff();
      for (std::size_t i = tentative_[j].begin; i < tentative_[j].end; ++i) {
        const Index f = candidates_[i].facet;
        if (box_gap2(p, facets.box_min(f), facets.box_max(f)) > reach * reach) continue;
        const Vec3 q = closest_point_on_triangle(p, facets.vertex(f, 0), facets.vertex(f, 1), facets.vertex(f, 2)).point;
        if ((q - p).squaredNorm() <= on_surface_tol * on_surface_tol) return true;
      }
      return false;
    };
    dropped_by_.assign(out.size(), -1);
    for (std::size_t i = 0; i < out.size(); ++i)
      for (std::size_t j = 0; j < out.size(); ++j)
        if (j != i && closer(j, i) && (dropped_by_[i] < 0 || closer(j, static_cast<std::size_t>(dropped_by_[i]))) &&
            on_patch(out[i].facet_point, j))
          dropped_by_[i] = static_cast<Index>(j);
    // Seam handover: a contact with history dropped in favour of a new one (the sphere has just
    // crossed onto that patch) passes its history on. Follow the chain to the surviving contact
    // (keys strictly decrease along it, so it ends).
    for (std::size_t i = 0; i < out.size(); ++i) {
      if (dropped_by_[i] < 0 || !tentative_[i].had_side) continue;
      auto j = static_cast<std::size_t>(dropped_by_[i]);
      while (dropped_by_[j] >= 0) j = static_cast<std::size_t>(dropped_by_[j]);
      if (!tentative_[j].had_side && out[j].inherits_from < 0) out[j].inherits_from = out[i].patch;
    }
    std::size_t kept = 0;
    for (std::size_t i = 0; i < out.size(); ++i)
      if (dropped_by_[i] < 0) {
        out[kept] = out[i];
        tentative_[kept++] = tentative_[i];
      }
    out.resize(kept);
    tentative_.resize(kept);
  }

  // Natural coordinates of each contact point on its quad face, for Eq. 12.
  for (std::size_t i = 0; i < out.size(); ++i) {
    FacetContact& k = out[i];
    const Candidate& c = candidates_[tentative_[i].candidate];
    double xi0 = 0.0, eta0 = 0.0;
    facet_natural_estimate(FacetSet::facet_corner(k.facet), c.closest.barycentric, xi0, eta0);
    const NaturalCoordinates nc = quad_natural_coordinates(facets.quad_corners(k.quad), k.facet_point, xi0, eta0);
    k.xi = nc.xi;
    k.eta = nc.eta;
    k.natural_converged = nc.converged;
  }
}

}  // namespace fedem::coupling
