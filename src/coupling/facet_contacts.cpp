#include "fedem/coupling/facet_contacts.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "fedem/core/error.hpp"
#include "fedem/core/parallel.hpp"
#include "fedem/coupling/quad_face.hpp"

namespace fedem::coupling {

void InterfaceMaterial::validate() const {
  auto fail = [](const std::string& what) { throw InputError("interface material: " + what); };
  if (!(young_modulus > 0.0 && std::isfinite(young_modulus))) fail("young_modulus must be > 0 Pa");
  if (!(stiffness_ratio >= 0.0 && std::isfinite(stiffness_ratio))) fail("stiffness_ratio (K_T/K_N) must be >= 0");
  if (!(friction >= 0.0 && std::isfinite(friction))) fail("friction must be >= 0");
  if (!(rolling_stiffness >= 0.0 && std::isfinite(rolling_stiffness))) fail("rolling_stiffness must be >= 0");
  if (!(rolling_limit >= 0.0 && std::isfinite(rolling_limit))) fail("rolling_limit must be >= 0");
}

void FacetContactList::clear() {
  records_.clear();
  offset_.assign(1, 0);
  stats_ = {};
}

void FacetContactList::restore(std::span<const FacetContactRecord> records, const FacetContactStatistics& statistics,
                               std::span<const Index> active) {
  records_.assign(records.begin(), records.end());
  stats_ = statistics;
  offset_.assign(active.size() + 1, 0);
  std::size_t r = 0;
  for (std::size_t a = 0; a < active.size(); ++a) {
    while (r < records_.size() && records_[r].sphere == active[a]) ++r;
    offset_[a + 1] = static_cast<Index>(r);
  }
  if (r != records_.size())
    throw InputError("facet contacts: saved contacts are not of the active spheres, in their order");
}

void FacetContactList::remap(std::span<const Index> active) {
  // records_ is in ascending sphere order, `active` ascending: one merge walk into the spare
  // buffers, then swapped in (no allocation once the buffers have grown).
  std::vector<FacetContactRecord>& kept = spare_records_;
  std::vector<Index>& offset = spare_offset_;
  kept.clear();
  offset.assign(active.size() + 1, 0);
  std::size_t r = 0;
  for (std::size_t a = 0; a < active.size(); ++a) {
    while (r < records_.size() && records_[r].sphere < active[a]) ++r;  // sphere no longer active
    while (r < records_.size() && records_[r].sphere == active[a]) kept.push_back(records_[r++]);
    offset[a + 1] = static_cast<Index>(kept.size());
  }
  records_.swap(kept);
  offset_.swap(offset);
}

void FacetContactList::evaluate(const FacetSet& facets, const std::vector<Vec3>& node_velocity,
                                std::span<const Index> active, std::span<const Index> candidate_offset,
                                std::span<const Index> candidate_facet, const de::MaterialTable& materials,
                                const InterfaceMaterial& interface, bool rolling, const de::ParticleSet& particles,
                                double dt, std::span<Vec3> force, std::span<Vec3> moment) {
  FEDEM_VERIFY(offset_.size() == active.size() + 1,
               "FacetContactList::evaluate: call remap with the active list first");
  const auto n = static_cast<std::size_t>(particles.size());
  FEDEM_VERIFY(force.size() == n && moment.size() == n,
               "FacetContactList::evaluate: one force and one moment entry per particle");
  if (rolling)
    evaluate_impl<de::Rolling::kOn>(facets, node_velocity, active, candidate_offset, candidate_facet, materials,
                                    interface, particles, dt, force, moment);
  else
    evaluate_impl<de::Rolling::kOff>(facets, node_velocity, active, candidate_offset, candidate_facet, materials,
                                     interface, particles, dt, force, moment);
}

template <de::Rolling R>
void FacetContactList::evaluate_impl(const FacetSet& facets, const std::vector<Vec3>& node_velocity,
                                     std::span<const Index> active, std::span<const Index> candidate_offset,
                                     std::span<const Index> candidate_facet, const de::MaterialTable& materials,
                                     const InterfaceMaterial& interface, const de::ParticleSet& particles,
                                     double dt, std::span<Vec3> force, std::span<Vec3> moment) {
  const auto n_active = static_cast<std::ptrdiff_t>(active.size());
  const int threads = thread_count();
  if (scratch_.size() < static_cast<std::size_t>(threads)) scratch_.resize(static_cast<std::size_t>(threads));
  for (ThreadScratch& s : scratch_) {  // a team smaller than requested leaves some unused
    s.out.clear();
    s.max_ratio = 0.0;
    s.max_lambda = 0.0;
  }

  // A few spheres are not worth a parallel region (the team's start-up costs more than them).
#pragma omp parallel num_threads(threads) if (n_active > 64)
  {
#ifdef _OPENMP
    const int tid = omp_get_thread_num();
    const int nt = omp_get_num_threads();
#else
    const int tid = 0;
    const int nt = 1;
#endif
    // Contiguous range of active spheres per thread: joined in thread order = sphere order.
    const std::ptrdiff_t begin = n_active * tid / nt;
    const std::ptrdiff_t end = n_active * (tid + 1) / nt;
    ThreadScratch& s = scratch_[static_cast<std::size_t>(tid)];
    for (std::ptrdiff_t a = begin; a < end; ++a) {
      const auto i = static_cast<std::size_t>(active[static_cast<std::size_t>(a)]);
      force[i] = Vec3::Zero();  // until contacts are found
      moment[i] = Vec3::Zero();
      const auto old_begin = static_cast<std::size_t>(offset_[static_cast<std::size_t>(a)]);
      const auto old_end = static_cast<std::size_t>(offset_[static_cast<std::size_t>(a) + 1]);
      s.sides.clear();
      for (std::size_t k = old_begin; k < old_end; ++k)
        s.sides.push_back({records_[k].patch, records_[k].history.normal});
      const auto c0 = static_cast<std::size_t>(candidate_offset[static_cast<std::size_t>(a)]);
      const auto c1 = static_cast<std::size_t>(candidate_offset[static_cast<std::size_t>(a) + 1]);
      const Vec3& x = particles.position[i];
      const double r = particles.radius[i];
      std::span<const Index> candidates = candidate_facet.subspan(c0, c1 - c0);
      if (s.sides.empty()) {
        // No contact at the previous step: only facets whose current box is within r of the
        // centre can make a new one (a new contact needs d < r), so skip the rest cheaply.
        s.near.clear();
        for (Index f : candidates) {
          const Vec3 gap = (facets.box_min(f) - x).cwiseMax(x - facets.box_max(f)).cwiseMax(0.0);
          if (gap.squaredNorm() < r * r) s.near.push_back(f);
        }
        if (s.near.empty()) continue;
        candidates = s.near;
      }
      s.narrow.find(facets, x, r, candidates, s.sides, s.found);
      if (s.found.empty()) continue;

      const de::Material& mat = materials[particles.material[i]];
      const de::ContactParameters cp =
          facet_contact_parameters(mat.young_modulus, interface.young_modulus, r, interface.stiffness_ratio,
                                   interface.friction, interface.rolling_stiffness, interface.rolling_limit);
      const double inv_m = 1.0 / particles.mass[i];
      const double inv_inertia = 1.0 / particles.inertia[i];
      const double lambda_one = std::max(cp.kn * inv_m, cp.kt * (inv_m + r * r * inv_inertia)) + cp.kr * inv_inertia;
      Vec3 f_sum = Vec3::Zero(), t_sum = Vec3::Zero();
      for (const FacetContact& c : s.found) {
        FacetContactRecord rec;
        rec.sphere = static_cast<Index>(i);
        rec.patch = c.patch;
        rec.quad = c.quad;
        rec.xi = c.xi;
        rec.eta = c.eta;
        rec.normal = c.normal;
        rec.overlap = c.overlap;
        rec.point = c.facet_point;
        // History: same patch, else the patch it crossed from at a seam, else new.
        for (std::size_t k = old_begin; k < old_end; ++k)
          if (records_[k].patch == c.patch) rec.history = records_[k].history;
        if (rec.history.normal.squaredNorm() == 0.0 && c.inherits_from >= 0)
          for (std::size_t k = old_begin; k < old_end; ++k)
            if (records_[k].patch == c.inherits_from) rec.history = records_[k].history;
        const fe::QuadFace& qn = facets.quad_nodes(c.quad);
        const QuadCorners corner_v{
            node_velocity[static_cast<std::size_t>(qn[0])], node_velocity[static_cast<std::size_t>(qn[1])],
            node_velocity[static_cast<std::size_t>(qn[2])], node_velocity[static_cast<std::size_t>(qn[3])]};
        const Vec3 v_facet = quad_velocity(corner_v, c.xi, c.eta);  // Eq. 12 interpolation
        const de::ContactGeometry g =
            facet_contact_kinematics(c, x, r, particles.velocity[i], particles.angular_velocity[i], v_facet);
        const de::ContactResponse out = de::contact_law<R>(g, cp, rec.history, dt);
        rec.force = out.force;
        rec.normal_force = out.normal_force;
        rec.kn = cp.kn;
        rec.kt = cp.kt;
        f_sum += out.force;
        t_sum += (c.facet_point - x).cross(out.force) + out.moment;
        s.max_ratio = std::max(s.max_ratio, c.overlap / r);
        s.out.push_back(rec);
      }
      force[i] = f_sum;
      moment[i] = t_sum;
      s.max_lambda = std::max(s.max_lambda, static_cast<double>(s.found.size()) * lambda_one);
    }
  }

  // Join the thread buffers in thread order, rebuild the per-active offsets.
  records_.clear();
  stats_ = {};
  for (const ThreadScratch& s : scratch_) {
    records_.insert(records_.end(), s.out.begin(), s.out.end());
    stats_.max_overlap_ratio = std::max(stats_.max_overlap_ratio, s.max_ratio);
    stats_.max_lambda = std::max(stats_.max_lambda, s.max_lambda);
  }
  stats_.contacts = static_cast<Index>(records_.size());
  std::size_t r = 0;
  for (std::size_t a = 0; a < active.size(); ++a) {
    while (r < records_.size() && records_[r].sphere == active[a]) ++r;
    offset_[a + 1] = static_cast<Index>(r);
  }
}

}  // namespace fedem::coupling
