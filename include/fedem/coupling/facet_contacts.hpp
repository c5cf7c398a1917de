#pragma once
/// The persistent list of sphere-facet contacts: one contact per (sphere, surface patch) with
/// the DE law's history, evaluated with the interface material and carried from step to step
/// (DESIGN §1.4, issue 4).
///
/// ## Storage
/// Contacts are kept in sphere order, a sphere's contacts in patch order (the order the narrow
/// phase returns them). Only "active" spheres, those with candidate facets from the broad
/// phase, are visited; `remap` re-aligns the stored contacts with a new active list after a
/// broad-phase rebuild (a sphere that lost its candidates cannot be touching anything).
///
/// ## History
/// A contact of the current step takes the history of the previous step's contact of the same
/// sphere with the same patch; a contact that crossed a seam (FacetContact::inherits_from) takes
/// the history of the patch it came from. The previous normals are handed to the narrow phase as
/// the side the sphere is on (no slipping through a thin member).
///
/// ## Contact law and material
/// The DE law (Eqs. 4-10) with K_N of Eq. 5, the facet side taking the sphere's radius
/// (facet_contact_parameters, facet_contact_geometry.hpp), the sphere's modulus on one side and
/// the interface modulus on the other. α, friction, β_r and η_r are those of the interface as a
/// pair property: the paper's interface friction (0.95) is larger than the sand's (0.54), so the
/// smaller-friction mixing rule of particle pairs must not be applied here.
///
/// ## Parallel evaluation
/// Each active sphere is visited by exactly one thread, which forms its contacts, writes them
/// in its own buffer and writes their summed force and moment to that sphere's entry only. The threads'
/// buffers hold contiguous ranges of active spheres and are joined in range order, so the list
/// (and everything summed from it) is bitwise identical for any thread count.
#include <span>
#include <vector>

#include "fedem/core/types.hpp"
#include "fedem/coupling/facet_contact_geometry.hpp"
#include "fedem/coupling/facet_set.hpp"
#include "fedem/de/contact_law.hpp"
#include "fedem/de/material.hpp"
#include "fedem/de/particles.hpp"

namespace fedem::coupling {

/// Interface material of the sphere-facet contacts (the "interface elements" of Tables 1, 2).
struct InterfaceMaterial {
  double young_modulus = 1e8;      ///< E of the facet side in Eq. 5 [Pa]
  double stiffness_ratio = 0.1;    ///< α = K_T/K_N, Eq. 6 [-]
  double friction = 0.95;          ///< tan φ of the sphere-facet pair, Eq. 7 [-]
  double rolling_stiffness = 0.0;  ///< β_r, Eq. 10 [-]; 0: no rolling branch
  double rolling_limit = 0.0;      ///< η_r, Eq. 9 [-]
  /// Throws InputError naming the parameter when a value is out of range.
  void validate() const;
};

/// One sphere-patch contact of the current step (global frame).
struct FacetContactRecord {
  Index sphere = -1;           ///< particle index
  Index patch = -1;            ///< FacetSet patch
  Index quad = -1;             ///< FacetSet quad holding the contact point (Eq. 12)
  double xi = 0.0, eta = 0.0;  ///< natural coordinates of the contact point on the quad
  Vec3 normal = Vec3::Zero();  ///< unit, from the facet to the sphere
  double overlap = 0.0;        ///< Δ_N [m]
  Vec3 point = Vec3::Zero();   ///< contact point p on the facet [m]
  Vec3 force = Vec3::Zero();   ///< F_N + F_T on the sphere [N]; the facet gets −force
  double normal_force = 0.0;   ///< |F_N| [N]
  double kn = 0.0, kt = 0.0;   ///< K_N, K_T of the contact [N/m]
  de::ContactHistory history;  ///< shear force, rolling angle, normal after this step

  template <class F>
  static constexpr void saved_fields(F&& f) {
    f("sphere", &FacetContactRecord::sphere);
    f("patch", &FacetContactRecord::patch);
    f("quad", &FacetContactRecord::quad);
    f("xi", &FacetContactRecord::xi);
    f("eta", &FacetContactRecord::eta);
    f("normal", &FacetContactRecord::normal);
    f("overlap", &FacetContactRecord::overlap);
    f("point", &FacetContactRecord::point);
    f("force", &FacetContactRecord::force);
    f("normal_force", &FacetContactRecord::normal_force);
    f("kn", &FacetContactRecord::kn);
    f("kt", &FacetContactRecord::kt);
    f("history", &FacetContactRecord::history);
  }
};
static_assert(lists_every_member<FacetContactRecord>());

/// Counts of the last evaluation.
struct FacetContactStatistics {
  Index contacts = 0;              ///< touching sphere-patch contacts
  double max_overlap_ratio = 0.0;  ///< max Δ_N / r
  /// max over spheres of Σ_c [max(K_N/m, K_T (1/m + r²/I)) + K_r/I] [1/s²]: the facet
  /// contacts' share of the DE stability bound (each counted like a wall contact).
  double max_lambda = 0.0;

  template <class F>
  static constexpr void saved_fields(F&& f) {
    f("contacts", &FacetContactStatistics::contacts);
    f("max_overlap_ratio", &FacetContactStatistics::max_overlap_ratio);
    f("max_lambda", &FacetContactStatistics::max_lambda);
  }
};
static_assert(lists_every_member<FacetContactStatistics>());

class FacetContactList {
 public:
  /// Re-align the stored contacts with a new, ascending list of active spheres.
  void remap(std::span<const Index> active);

  /// Form this step's contacts of the active spheres (`active` as last passed to remap) from
  /// the spheres' positions, velocities and spins, and set force[i] / moment[i] of each active
  /// sphere i to the sum of its contacts' forces [N] and moments about its centre [N m] (+0
  /// when it touches nothing); the entries of the other spheres are not touched (the DE step
  /// adds them to the contact resultants: de::ExternalLoads).
  /// candidate_offset / candidate_facet: CSR of candidate facets per active sphere.
  /// node_velocity: per FE node [m/s] (facet velocity at the contact, Eq. 12 interpolation).
  /// dt: the DE step [s]. The law with or without rolling is chosen by `rolling` once per call.
  void evaluate(const FacetSet& facets, const std::vector<Vec3>& node_velocity, std::span<const Index> active,
                std::span<const Index> candidate_offset, std::span<const Index> candidate_facet,
                const de::MaterialTable& materials, const InterfaceMaterial& interface, bool rolling,
                const de::ParticleSet& particles, double dt, std::span<Vec3> force, std::span<Vec3> moment);

  /// Contacts of the last evaluation, in sphere then patch order.
  [[nodiscard]] std::span<const FacetContactRecord> records() const { return records_; }
  [[nodiscard]] const FacetContactStatistics& statistics() const { return stats_; }
  [[nodiscard]] Index size() const { return static_cast<Index>(records_.size()); }
  void clear();
  /// Take saved contacts and statistics of a last evaluation for the active spheres it was
  /// made with (checkpoints). Throws InputError if a contact's sphere is not in `active` or the
  /// contacts are not in active-sphere order.
  void restore(std::span<const FacetContactRecord> records, const FacetContactStatistics& statistics,
               std::span<const Index> active);

 private:
  template <de::Rolling R>
  void evaluate_impl(const FacetSet& facets, const std::vector<Vec3>& node_velocity, std::span<const Index> active,
                     std::span<const Index> candidate_offset, std::span<const Index> candidate_facet,
                     const de::MaterialTable& materials, const InterfaceMaterial& interface,
                     const de::ParticleSet& particles, double dt, std::span<Vec3> force, std::span<Vec3> moment);

  struct ThreadScratch {
    SphereFacetNarrowPhase narrow;
    std::vector<FacetContact> found;
    std::vector<PatchSide> sides;
    std::vector<Index> near;  // candidates whose box is within r of a sphere without contacts
    std::vector<FacetContactRecord> out;
    double max_ratio = 0.0;
    double max_lambda = 0.0;
  };

  std::vector<FacetContactRecord> records_;  // sphere order
  std::vector<Index> offset_;                // per active sphere + 1: its range in records_
  std::vector<ThreadScratch> scratch_;
  std::vector<FacetContactRecord> spare_records_;  // remap's output buffers, swapped in
  std::vector<Index> spare_offset_;
  FacetContactStatistics stats_;
};

}  // namespace fedem::coupling
