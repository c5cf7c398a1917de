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
  evaluated_.clear();
  // Group by patch, facets ascending: the result does not depend on the candidates' order. The
  // coupled solver passes lists already in this order (CoupledSolver::collect_candidates), so
  // the sort is skipped then.
  auto before = [](const Candidate& a, const Candidate& b) {
    return a.patch != b.patch ? a.patch < b.patch : a.facet < b.facet;
  };
  candidates_.resize(candidates.size());
  bool ordered = true;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    // Field by field: a whole-struct temporary costs a store-forwarding stall here.
    Candidate& c = candidates_[i];
    const Index f = candidates[i];
    c.patch = facets.facet_patch(f);
    c.facet = f;
    c.slot = -1;
    c.gap2 = box_gap2(centre, facets.box_min(f), facets.box_max(f));
    ordered = ordered && (i == 0 || before(candidates_[i - 1], c));
  }
  if (!ordered) {
    std::sort(candidates_.begin(), candidates_.end(), before);
    candidates_.erase(std::unique(candidates_.begin(), candidates_.end(),
                                  [](const Candidate& a, const Candidate& b) { return a.facet == b.facet; }),
                      candidates_.end());
  }

  // Closest point of candidate i to the centre, computed at most once per call.
  auto evaluate = [&](std::size_t i) -> const Evaluated& {
    Candidate& c = candidates_[i];
    if (c.slot < 0) {
      c.slot = static_cast<Index>(evaluated_.size());
      Evaluated e;
      e.closest = closest_point_on_triangle(centre, facets.vertex(c.facet, 0), facets.vertex(c.facet, 1),
                                            facets.vertex(c.facet, 2));
      const Vec3 gap = centre - e.closest.point;
      e.distance = gap.norm();
      // Behind the surface only when the closest point is inside a face and the centre is on
      // the inner side of its plane. A closest point on an edge or vertex means the centre is
      // outside: from inside a solid the nearest surface point lies on a face (on a convex solid
      // always), and an open patch (a junction's top and bottom) has no inside at its rim.
      e.outside = e.closest.region != TriangleRegion::kFace || gap.dot(facets.normal(c.facet)) >= 0.0;
      evaluated_.push_back(e);
    }
    return evaluated_[static_cast<std::size_t>(c.slot)];
  };
  // Pruning by boxes: a facet whose box is farther than d from the centre is farther than d
  // itself, so it cannot be (nor tie) a minimum already at d. `slack` [m] keeps the test on the
  // safe side of round-off: the computed closest point may leave its box by a few ulps of the
  // coordinates, far below 1e-9 (r + |x|∞). Pruning only skips facets that cannot change the
  // answer, so the contacts are bitwise those of evaluating every candidate.
  const double slack = 1e-9 * (radius + centre.cwiseAbs().maxCoeff());
  auto beyond = [&](double gap2, double d) { return gap2 > (d + slack) * (d + slack); };

  // Unit direction from p to the centre; the facet normal when the centre lies on the facet.
  auto direction = [&](const Evaluated& e, Index facet) -> Vec3 {
    return e.distance > 0.0 ? Vec3((centre - e.closest.point) / e.distance) : facets.normal(facet);
  };
  // Contact against candidate i: pushed out along the direction if outside, back if behind.
  auto make = [&](std::size_t i, bool behind) {
    const Candidate& c = candidates_[i];
    const Evaluated& e = evaluated_[static_cast<std::size_t>(c.slot)];
    FacetContact k;
    k.patch = c.patch;
    k.facet = c.facet;
    k.quad = FacetSet::facet_quad(c.facet);
    k.region = e.closest.region;
    k.facet_point = e.closest.point;
    k.behind = behind;
    k.normal = behind ? Vec3(-direction(e, c.facet)) : direction(e, c.facet);
    k.overlap = behind ? radius + e.distance : radius - e.distance;
    return k;
  };

  const std::size_t n = candidates_.size();
  for (std::size_t begin = 0; begin < n;) {
    const Index patch = candidates_[begin].patch;
    std::size_t end = begin;
    std::size_t nearest_box = begin;
    double nearest_gap2 = candidates_[begin].gap2;
    for (; end < n && candidates_[end].patch == patch; ++end)
      if (candidates_[end].gap2 < nearest_gap2) {
        nearest_gap2 = candidates_[end].gap2;
        nearest_box = end;
      }

    Vec3 side = Vec3::Zero();
    for (const PatchSide& s : sides)
      if (s.patch == patch) side = s.normal;
    const bool has_side = side.squaredNorm() > 0.0;
    // A new contact needs d < r: no facet of the patch is nearer than its box.
    if (!has_side && beyond(nearest_gap2, radius)) {
      begin = end;
      continue;
    }

    // The closest point of the patch: the minimum of (distance, candidate order), so the first
    // facet wins an exact tie whatever the order of evaluation. Start from the nearest box, the
    // likely minimum, to prune the most.
    std::size_t best = nearest_box;
    double best_distance = evaluate(best).distance;
    for (std::size_t i = begin; i < end; ++i) {
      if (i == best || beyond(candidates_[i].gap2, best_distance)) continue;
      const double d = evaluate(i).distance;
      if (d < best_distance || (d == best_distance && i < best)) {
        best = i;
        best_distance = d;
      }
    }
    const Evaluated& b = evaluated_[static_cast<std::size_t>(candidates_[best].slot)];

    FacetContact k;
    std::size_t from = best;
    if (!has_side) {
      // A new contact: the centre must be within r of the surface (a centre deep inside a
      // member, more than r behind its nearest face, is not a contact).
      if (b.distance < radius) k = make(best, !b.outside);
    } else if (b.outside && direction(b, candidates_[best].facet).dot(side) > 0.0) {
      k = make(best, false);  // the sphere is still on the side it was on
    } else {
      // The centre is behind the surface or has passed through the member: take the facets that
      // face the side the sphere came from (first wins a tie, in candidate order).
      std::size_t facing = end;
      double facing_distance = 0.0;
      for (std::size_t i = begin; i < end; ++i) {
        if (!(facets.normal(candidates_[i].facet).dot(side) > 0.0) ||
            (facing != end && beyond(candidates_[i].gap2, facing_distance)))
          continue;
        const double d = evaluate(i).distance;
        if (facing == end || d < facing_distance) {
          facing = i;
          facing_distance = d;
        }
      }
      // Behind is judged against the stored side: the centre is past the facing surface.
      if (facing != end) from = facing;
      const Vec3 p = evaluated_[static_cast<std::size_t>(candidates_[from].slot)].closest.point;
      k = make(from, (centre - p).dot(side) < 0.0);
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
      const double reach = on_surface_tol + 1e-9 * (radius + p.cwiseAbs().maxCoeff());  // + round-off slack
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
    const Evaluated& e = evaluated_[static_cast<std::size_t>(candidates_[tentative_[i].candidate].slot)];
    double xi0 = 0.0, eta0 = 0.0;
    facet_natural_estimate(FacetSet::facet_corner(k.facet), e.closest.barycentric, xi0, eta0);
    const NaturalCoordinates nc = quad_natural_coordinates(facets.quad_corners(k.quad), k.facet_point, xi0, eta0);
    k.xi = nc.xi;
    k.eta = nc.eta;
    k.natural_converged = nc.converged;
  }
}

}  // namespace fedem::coupling
