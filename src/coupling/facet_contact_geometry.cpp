#include "fedem/coupling/facet_contact_geometry.hpp"

#include <algorithm>

#include "fedem/coupling/quad_face.hpp"

namespace fedem::coupling {

void SphereFacetNarrowPhase::find(const FacetSet& facets, const Vec3& centre, double radius,
                                  std::span<const Index> candidates, std::span<const PatchSide> sides,
                                  std::vector<FacetContact>& out) {
  out.clear();
  had_side_.clear();
  candidates_.clear();
  for (Index f : candidates) candidates_.push_back(
        {facets.facet_patch(f), f, {Vec3::Zero(), Vec3::Zero(), TriangleRegion::kFace}, 0.0, false});
  // Group by patch, facets ascending: the result does not depend on the candidates' order.
  std::sort(candidates_.begin(), candidates_.end(), [](const Candidate& a, const Candidate& b) {
    return a.patch != b.patch ? a.patch < b.patch : a.facet < b.facet;
  });
  candidates_.erase(std::unique(candidates_.begin(), candidates_.end(),
                                [](const Candidate& a, const Candidate& b) { return a.facet == b.facet; }),
                    candidates_.end());
  for (Candidate& c : candidates_) {
    c.closest = closest_point_on_triangle(centre, facets.vertex(c.facet, 0), facets.vertex(c.facet, 1),
                                          facets.vertex(c.facet, 2));
    const Vec3 gap = centre - c.closest.point;
    c.distance = gap.norm();
    // Behind the surface only when the closest point is inside a face and the centre is on
    // the inner side of its plane. A closest point on an edge or vertex means the centre is
    // outside: from inside a solid the nearest surface point lies on a face (on a convex solid
    // always), and an open patch (a junction's top and bottom) has no inside at its rim.
    c.outside = c.closest.region != TriangleRegion::kFace || gap.dot(facets.normal(c.facet)) >= 0.0;
  }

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
    while (end < n && candidates_[end].patch == patch) ++end;

    Vec3 side = Vec3::Zero();
    for (const PatchSide& s : sides)
      if (s.patch == patch) side = s.normal;

    // The closest point of the patch (first facet wins an exact tie).
    std::size_t best = begin;
    for (std::size_t i = begin + 1; i < end; ++i)
      if (candidates_[i].distance < candidates_[best].distance) best = i;
    const Candidate& b = candidates_[best];

    FacetContact k;
    if (side.squaredNorm() == 0.0) {
      // A new contact: the centre must be within r of the surface (a centre deep inside a
      // member, more than r behind its nearest face, is not a contact).
      if (b.distance < radius) k = make(b, !b.outside);
    } else if (b.outside && direction(b).dot(side) > 0.0) {
      k = make(b, false);  // the sphere is still on the side it was on
    } else {
      // The centre is behind the surface or has passed through the member: take the facets that
      // face the side the sphere came from.
      std::size_t facing = end;
      for (std::size_t i = begin; i < end; ++i)
        if (facets.normal(candidates_[i].facet).dot(side) > 0.0 &&
            (facing == end || candidates_[i].distance < candidates_[facing].distance))
          facing = i;
      // Behind is judged against the stored side: the centre is past the facing surface.
      const Candidate& c = facing == end ? b : candidates_[facing];
      k = make(c, (centre - c.closest.point).dot(side) < 0.0);
    }
    if (k.overlap > 0.0) {
      out.push_back(k);
      had_side_.push_back(side.squaredNorm() > 0.0);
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
    auto on_patch = [&](const Vec3& p, Index patch) {
      for (const Candidate& c : candidates_) {
        if (c.patch != patch) continue;
        const Vec3 q =
            closest_point_on_triangle(p, facets.vertex(c.facet, 0), facets.vertex(c.facet, 1), facets.vertex(c.facet, 2))
                .point;
        if ((q - p).squaredNorm() <= on_surface_tol * on_surface_tol) return true;
      }
      return false;
    };
    dropped_by_.assign(out.size(), -1);
    for (std::size_t i = 0; i < out.size(); ++i)
      for (std::size_t j = 0; j < out.size(); ++j)
        if (j != i && closer(j, i) && (dropped_by_[i] < 0 || closer(j, static_cast<std::size_t>(dropped_by_[i]))) &&
            on_patch(out[i].facet_point, out[j].patch))
          dropped_by_[i] = static_cast<Index>(j);
    // Seam handover: a contact with history dropped in favour of a new one (the sphere has just
    // crossed onto that patch) passes its history on. Follow the chain to the surviving contact
    // (keys strictly decrease along it, so it ends).
    for (std::size_t i = 0; i < out.size(); ++i) {
      if (dropped_by_[i] < 0 || !had_side_[i]) continue;
      auto j = static_cast<std::size_t>(dropped_by_[i]);
      while (dropped_by_[j] >= 0) j = static_cast<std::size_t>(dropped_by_[j]);
      if (!had_side_[j] && out[j].inherits_from < 0) out[j].inherits_from = out[i].patch;
    }
    std::size_t kept = 0;
    for (std::size_t i = 0; i < out.size(); ++i)
      if (dropped_by_[i] < 0) out[kept++] = out[i];
    out.resize(kept);
  }

  // Natural coordinates of each contact point on its quad face, for Eq. 12.
  for (FacetContact& k : out) {
    const Candidate* c = nullptr;
    for (const Candidate& cand : candidates_)
      if (cand.facet == k.facet) c = &cand;
    double xi0 = 0.0, eta0 = 0.0;
    facet_natural_estimate(FacetSet::facet_corner(k.facet), c->closest.barycentric, xi0, eta0);
    const NaturalCoordinates nc = quad_natural_coordinates(facets.quad_corners(k.quad), k.facet_point, xi0, eta0);
    k.xi = nc.xi;
    k.eta = nc.eta;
    k.natural_converged = nc.converged;
  }
}

}  // namespace fedem::coupling
