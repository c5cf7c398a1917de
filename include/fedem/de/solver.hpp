#pragma once
/// The discrete element solver: spheres, walls, persistent contacts, damped leapfrog.
///
/// One step (Solver::step) is
///   begin_step()             rebuild the neighbour lists when a particle or wall has moved half
///                            the skin
///   compute_and_integrate()  contact forces of every pair and wall contact, summed per particle,
///                            and the Cundall-damped leapfrog of free particles (gravity added
///                            there), in one pass: each particle moves right after its contacts
///   advance_walls()          prescribed and servo wall motion
/// compute_and_integrate() is bitwise compute_forces() followed by integrate(); those two stay
/// for callers that read or change particles().force / torque in between. Code that couples
/// other forces in (the FE interface) passes them as ExternalLoads to
/// compute_and_integrate(loads): each resultant is then (pairs + walls) + load, bitwise what
/// adding the load to particles().force / torque between compute_forces() and integrate() gives.
#include <span>
#include <string>
#include <vector>

#include "fedem/core/types.hpp"
#include "fedem/de/contact_list.hpp"
#include "fedem/de/material.hpp"
#include "fedem/de/neighbor_search.hpp"
#include "fedem/de/particles.hpp"
#include "fedem/de/time_step.hpp"
#include "fedem/de/wall.hpp"

namespace fedem::de {

struct SolverSettings {
  Vec3 gravity = Vec3(0.0, 0.0, -9.81);  ///< [m/s²]
  double local_damping = 0.2;            ///< Cundall's λ in [0, 1) (Tables 1 and 2: 0.2)
  double time_step = 0.0;                ///< fixed Δt [s]; 0 = automatic from the bound
  double time_step_safety = 0.3;         ///< automatic Δt = safety × bound, in (0, 1]
  double skin = 0.0;                     ///< Verlet skin [m]; 0 = 0.4 × smallest radius
  double max_overlap_ratio = 0.5;        ///< instability: overlap / smaller radius above this
  double max_step_travel_ratio = 0.2;    ///< instability: |v| Δt / r above this
};

/// Contact counts and the largest overlap of the last force evaluation.
struct ContactStatistics {
  Index pair_contacts = 0;      ///< touching particle-particle pairs
  Index wall_contacts = 0;      ///< touching particle-wall pairs
  double max_overlap_ratio = 0; ///< max Δ_N / min(r_A, r_B)

  template <class F>
  static constexpr void saved_fields(F&& f) {
    f("pair_contacts", &ContactStatistics::pair_contacts);
    f("wall_contacts", &ContactStatistics::wall_contacts);
    f("max_overlap_ratio", &ContactStatistics::max_overlap_ratio);
  }
};
static_assert(lists_every_member<ContactStatistics>());

/// Per-particle loads of a step besides the contacts and gravity, in the global frame: force [N]
/// and moment about the centre [N m], one entry per particle (particles().size() each). A
/// particle without a load has +0 or −0 (both leave its resultant's bits unchanged: a sum of
/// contact terms that starts from +0 is never −0, so adding a zero is exact).
struct ExternalLoads {
  std::span<const Vec3> force;
  std::span<const Vec3> moment;
};

struct SolverState;  // fedem/de/solver_state.hpp
namespace detail {
struct StepArrays;  // src/de/step_kernels.hpp
/// A particle's running sums of the fused step, force [N] and moment [N m], on one cache line.
struct alignas(64) PairSum {
  Vec3 force = Vec3::Zero();
  Vec3 torque = Vec3::Zero();
};
}

class Solver {
 public:
  explicit Solver(SolverSettings settings = {});

  // ---- Scene set-up -------------------------------------------------------------------------
  MaterialTable& materials() { return materials_; }
  [[nodiscard]] const MaterialTable& materials() const { return materials_; }
  ParticleSet& particles() { return particles_; }
  [[nodiscard]] const ParticleSet& particles() const { return particles_; }
  std::vector<Wall>& walls() { return walls_; }
  [[nodiscard]] const std::vector<Wall>& walls() const { return walls_; }
  SolverSettings& settings() { return settings_; }
  [[nodiscard]] const SolverSettings& settings() const { return settings_; }
  Index add_wall(const Wall& w);

  /// Check the scene, choose the contact law (with or without rolling), build the lists and
  /// choose Δt. Call after set-up and after any change of particles, radii or materials.
  void initialize();
  /// Sort particles along a cell-ordered curve for memory locality (before initialize()).
  void sort_particles_spatially();
  /// Radii or positions were changed by hand: rebuild lists and Δt at the next step.
  void invalidate_neighbors() { needs_rebuild_ = true; }
  /// Fix Δt [s] from the next step on (settings().time_step = dt; the bound is still measured
  /// at each rebuild). Code that adds its own contacts (the FE interface) and so knows a
  /// tighter bound than the solver sets the step through this.
  void set_time_step(double dt);

  // ---- Stepping -----------------------------------------------------------------------------
  void step();
  void run(long steps);
  void begin_step();
  /// compute_forces() and integrate() in one pass (bitwise the same results).
  void compute_and_integrate();
  /// The same with `loads` added to each particle's contact resultant before the leapfrog
  /// (particles().force / torque then hold contacts + load, as after the separate phases).
  void compute_and_integrate(const ExternalLoads& loads);
  void compute_forces();
  void integrate();
  void advance_walls();

  // ---- State and measurements ---------------------------------------------------------------
  [[nodiscard]] double time() const { return time_; }
  [[nodiscard]] long step_count() const { return steps_; }
  [[nodiscard]] double time_step() const { return dt_; }
  [[nodiscard]] const TimeStepReport& time_step_report() const { return dt_report_; }
  [[nodiscard]] bool rolling_enabled() const { return rolling_; }
  [[nodiscard]] double skin() const { return skin_; }
  [[nodiscard]] long rebuild_count() const { return rebuilds_; }
  [[nodiscard]] const ContactList& pair_contacts() const { return pairs_; }
  [[nodiscard]] const ContactList& wall_contacts() const { return wall_pairs_; }
  [[nodiscard]] const ContactStatistics& contact_statistics() const { return stats_; }

  /// Unbalanced-force ratio (YADE): mean |resultant force| over free particles divided by
  /// the mean |F_N + F_T| over touching contacts (pair and wall). 0 when nothing touches.
  [[nodiscard]] double unbalanced_force_ratio() const;
  /// Translational plus rotational kinetic energy [J] (half-step velocities).
  [[nodiscard]] double kinetic_energy() const;
  /// Mean number of touching contacts per particle, walls excluded (2 C / N).
  [[nodiscard]] double coordination_number() const;
  /// Hash of the positions' bit patterns (bitwise-identity checks).
  [[nodiscard]] std::uint64_t state_checksum() const;

  // ---- Checkpoints (fedem/de/solver_state.hpp, src/de/solver_state.cpp) -------------------
  /// Everything stepping depends on, so that restore_state() continues bitwise identically.
  [[nodiscard]] SolverState save_state() const;
  /// Continue from a saved state; the materials must be those of the saved scene.
  void restore_state(const SolverState& state);
  /// The fields of a SolverState, each with the member it is saved from: f(name,
  /// &SolverState::field, &Solver::member or computed(...)) (fedem/core/saved_fields.hpp).
  template <class F>
  static constexpr void state_fields(F&& f);

 private:
  /// Reductions of the integration pass.
  struct StepChecks {
    double max_travel2;     // max |x − x_build|² [m²]
    double max_step_ratio;  // max |v| Δt / r
    int bad;                // a non-finite state
  };
  template <Rolling R> void compute_pair_forces();
  template <Rolling R, bool Finite> void compute_wall_forces();  // Finite: some wall has an extent
  void compute_contact_forces();
  void wall_totals();
  void gather_forces();
  template <bool Gather> void integrate_all();  // Gather: sum each particle's contacts first
  // Contacts, sum and leapfrog in one pass; Loads: load_force / load_moment (per particle) are
  // added to the resultants.
  template <Rolling R, bool Finite, bool Loads> void fused_step(const Vec3* load_force, const Vec3* load_moment);
  template <bool Loads> void fused_step_for(const Vec3* load_force, const Vec3* load_moment);
  detail::StepArrays step_arrays();
  void finish_step(const StepChecks& checks);
  void rebuild_neighbors();
  void update_contact_parameters();
  void update_time_step();
  [[noreturn]] void fail(const std::string& symptom) const;

  SolverSettings settings_;
  MaterialTable materials_;
  ParticleSet particles_;
  std::vector<Wall> walls_;

  CellGrid grid_;
  ContactList pairs_;
  ContactList wall_pairs_;
  ContactAdjacency adjacency_;
  std::vector<Index> wall_first_;  // wall contacts of particle i: wall_first_[i] .. wall_first_[i + 1]
  std::vector<Vec3> position_at_build_;
  std::vector<Vec3> wall_point_at_build_;
  std::vector<Index> build_a_, build_b_;
  // The fused step's running sums of each particle's pair contacts [N], [N m]: zero between steps.
  std::vector<detail::PairSum> pair_sums_;
  // Per-contact law parameters (Eqs. 5, 6, 9, 10), functions of the radii and materials only:
  // made at each list build and whenever the material table changes (its revision moves).
  std::vector<ContactParameters> pair_params_, wall_params_;
  unsigned long params_revision_ = 0;

  bool initialized_ = false;
  bool rolling_ = false;
  bool finite_walls_ = false;  // some wall has a finite extent (settled in initialize)
  int kernel_isa_ = 0;  // detail::KernelIsa: the kernels' form the CPU runs (same results)
  bool needs_rebuild_ = true;
  double skin_ = 0.0;
  double dt_ = 0.0;
  TimeStepReport dt_report_;
  double time_ = 0.0;
  long steps_ = 0;
  long rebuilds_ = 0;
  double max_travel2_ = 0.0;  // max |x − x_build|² since the last build
  ContactStatistics stats_;
};

}  // namespace fedem::de
