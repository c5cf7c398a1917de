#pragma once
/// The coupled FE-DE stepper (paper §2.3 and Figure 2; DESIGN §1.4 and its "Multi-rate loop").
///
/// It references one de::Solver and, optionally, one fe::RelaxationSolver; both are set up by
/// the caller (materials, particles, walls, mesh, constraints, loads). One call of step() is one
/// FE step k of Δt_FE = n Δt_DE:
///
///     clear the interface impulse J
///     repeat n times (DE steps):
///         DE neighbour lists if needed; broad phase if needed (facet grid invalid, or a
///         sphere moved a skin)
///         facet contacts by the DE law with the interface material, from the spheres' state
///         at the start of the step; J += Δt_DE × Eq. 12 shares of the reactions
///         the DE step in one pass (de::Solver::compute_and_integrate): pair and wall contacts,
///         each sphere's resultant with its facet force and moment added after them, the
///         leapfrog; move the walls
///         move the facet nodes by Δt_DE × the nodal velocities, refresh the facets (Eq. 11)
///         that are candidates of some sphere (see "Facet refresh" below)
///     contact stiffness at the facet nodes into the FE step bound (add_node_stiffness)
///     one FE step with external force J / Δt_FE
///     facet nodes take the FE positions and velocities
///
/// Steps:
///  - DE: with the DE solver's automatic step (its settings().time_step = 0 at initialize) the
///    coupled solver sets Δt_DE = safety × 2/√(λ_DE + λ_facet) at the start of each FE step,
///    λ_DE from the DE solver's bound and λ_facet the facet contacts' share
///    (FacetContactStatistics::max_lambda), at least that of one contact with the interface for
///    every sphere (a contact may form within the step). A fixed DE step is kept as given.
///  - FE with physical masses: n ≤ ⌊safety_FE × bound_FE / Δt_DE⌋ (the paper's rule), bound_FE
///    including the contacts' stiffness at the nodes; substeps = 0 takes the largest such n, a
///    requested n is reduced to it. When even n = 1 exceeds the FE bound, Δt_DE is lowered to
///    safety_FE × bound_FE.
///  - FE with relaxation (fictitious) masses: any n (substeps = 0 means 1); the FE masses are
///    scaled for Δt_FE = n Δt_DE at every FE step.
///
/// Facet refresh: the narrow phase reads only the candidate facets of the active spheres, so
/// between broad-phase searches only their quads ("hot" quads) are moved to the current node
/// positions, bitwise as a full refresh would; none when the nodes have not moved (all nodal
/// velocities zero between FE steps, unchanged FE positions after an FE step). The other quads
/// are refreshed when the facet grid is re-binned, and on demand by facets(). The grid stays
/// valid while no facet node has moved more than the margin in any coordinate from where it
/// was binned: a facet's box (of its corners and the centre node, a mean of nodes) then lies
/// inside the box it was binned with, enlarged by the margin.
///
/// A scene without an FE solver (or with an empty mesh) builds no facets and runs no facet
/// search: step() is one plain DE step.
///
/// Checkpoints (fedem/coupling/coupled_state.hpp, src/coupling/coupled_state.cpp): between two
/// FE steps, save_state() takes what the solver carries to the next step; restore_state()
/// continues from it bitwise identically once the DE and FE solvers are restored.
#include <chrono>
#include <span>
#include <string>
#include <vector>

#include "fedem/core/types.hpp"
#include "fedem/coupling/facet_contacts.hpp"
#include "fedem/coupling/facet_grid.hpp"
#include "fedem/coupling/facet_set.hpp"
#include "fedem/coupling/force_transfer.hpp"
#include "fedem/coupling/resistance_split.hpp"
#include "fedem/de/solver.hpp"
#include "fedem/fe/relaxation_solver.hpp"

namespace fedem::coupling {

struct CoupledState;

struct CouplingSettings {
  /// n: DE steps per FE step; 0 = automatic (largest allowed with physical FE masses, 1 with
  /// relaxation masses).
  int substeps = 0;
  /// Physical FE masses: n Δt_DE ≤ fe_time_step_safety × the FE bound, in (0, 1].
  double fe_time_step_safety = 0.9;
  /// Broad-phase skin [m]: candidates are re-searched when a sphere has moved this far; 0 =
  /// the DE solver's skin.
  double skin = 0.0;
  /// Facets are binned with their boxes grown by this margin [m]; 0 = the skin.
  double facet_margin = 0.0;
  /// Instability: a facet contact's Δ_N / r above this throws InstabilityError.
  double max_overlap_ratio = 0.5;
};

/// Quasi-static state of both domains.
struct CoupledConvergence {
  double de_unbalanced_ratio = 0.0;  ///< over free particles; contacts incl. facet contacts
  double fe_residual_ratio = 0.0;    ///< fe::RelaxationSolver::residual_ratio (0 without FE)
  bool converged = false;            ///< both under their tolerances
};

/// Wall-clock time spent per part [s] (for benchmarks; never asserted on).
struct CouplingTimers {
  double de = 0.0;        ///< DE phases (neighbour lists, forces, integration, walls)
  double fe = 0.0;        ///< FE steps
  double coupling = 0.0;  ///< broad and narrow phase, facet contacts, transfer, facet motion
};

class CoupledSolver {
 public:
  /// A DE-only scene: no facets, no facet search.
  CoupledSolver(de::Solver& de, CouplingSettings settings = {});
  /// A coupled scene. The interface material is checked (InputError).
  CoupledSolver(de::Solver& de, fe::RelaxationSolver& fe, const InterfaceMaterial& interface,
                CouplingSettings settings = {});

  /// Initialise the DE solver, build facets and the broad phase, choose the steps. Call after
  /// set-up (and again after changing particles or materials).
  void initialize();
  /// One FE step with its n DE steps (one DE step without FE).
  void step();
  void run(long fe_steps);
  /// Step until both domains converge (checked after every FE step) or max_fe_steps.
  CoupledConvergence run_to_convergence(double de_tolerance, double fe_tolerance, long max_fe_steps);

  // ---- State --------------------------------------------------------------------------------
  [[nodiscard]] bool has_fe() const { return fe_ != nullptr && !facets_.empty(); }
  /// The facets at the current node positions (the quads no sphere can touch are brought up to
  /// date here, on the first call after they moved).
  [[nodiscard]] const FacetSet& facets() const;
  [[nodiscard]] const FacetContactList& facet_contacts() const { return contacts_; }
  [[nodiscard]] int substeps() const { return n_; }  ///< n of the last FE step
  [[nodiscard]] double de_time_step() const { return de_.time_step(); }
  [[nodiscard]] double fe_time_step() const { return fe_ ? fe_->time_step() : 0.0; }
  /// Broad-phase candidate searches and narrow-phase passes run so far (0 without a mesh).
  [[nodiscard]] long facet_searches() const { return searches_; }
  [[nodiscard]] long narrow_phase_passes() const { return narrow_passes_; }
  [[nodiscard]] const CouplingTimers& timers() const { return timers_; }
  /// Current node positions and velocities the facets use [m], [m/s].
  [[nodiscard]] const std::vector<Vec3>& node_positions() const { return node_x_; }
  [[nodiscard]] const std::vector<Vec3>& node_velocities() const { return node_v_; }
  /// The averaged interface force of the last FE step [N] (3 per node).
  [[nodiscard]] const Eigen::VectorXd& interface_force() const { return interface_force_; }

  /// DE unbalanced-force ratio with facet contacts counted: mean |F + m g| over free particles
  /// over the mean |F| of touching pair, wall and facet contacts; 0 when no free particle has a
  /// resultant, infinite when free particles have one but nothing touches (still falling).
  [[nodiscard]] double unbalanced_force_ratio() const;
  [[nodiscard]] CoupledConvergence convergence(double de_tolerance, double fe_tolerance) const;
  /// Eq. 13 split of the current facet contacts along `pull_direction`.
  [[nodiscard]] ResistanceSplit resistance(const Vec3& pull_direction = Vec3::UnitX(), double alignment = 0.9) const;

  // ---- Checkpoints --------------------------------------------------------------------------
  /// The state carried to the next FE step (call between steps, after initialize()).
  [[nodiscard]] CoupledState save_state() const;
  /// Continue from a saved state. The DE and FE solvers must already hold their restored
  /// states; this solver must have been initialised on the same scene. Throws InputError when
  /// the state does not fit it (particle or node count, contacts of inactive spheres).
  void restore_state(const CoupledState& state);
  /// The fields of a CoupledState, each with the member it is saved from: f(name,
  /// &CoupledState::field, &CoupledSolver::member or rebuilt(...)) (fedem/core/saved_fields.hpp).
  template <class F>
  static constexpr void state_fields(F&& f);

 private:
  void choose_steps();
  void de_substep(bool last);  // last: the FE step's final DE step (defers the facet refresh)
  /// The overlap detector's message: the deepest contact's sphere, facet and force (on failure only).
  [[nodiscard]] std::string overlap_failure_message(double dt) const;
  void update_broad_phase();
  void collect_candidates();  // active spheres, their candidates and the hot quads, from the grid
  bool load_fe_state();  // true when a node position changed
  void refresh_hot_quads();
  void refresh_all_facets() const;

  de::Solver& de_;
  fe::RelaxationSolver* fe_ = nullptr;
  InterfaceMaterial interface_;
  CouplingSettings settings_;

  mutable FacetSet facets_;  // mutable: facets() completes a partial refresh (logically const)
  FacetGrid grid_;
  FacetContactList contacts_;
  InterfaceImpulse impulse_;
  Eigen::VectorXd interface_force_;
  std::vector<double> node_stiffness_;
  std::vector<Vec3> node_x_, node_v_;
  std::vector<Vec3> node_x_binned_;  // node positions when the facet grid was last binned
  double node_drift_ = 0.0;          // max over nodes of |x − x_binned|_∞ [m]

  // Broad phase: candidates per active sphere.
  std::vector<Index> all_offset_, all_facet_;
  std::vector<Index> active_, cand_offset_, cand_facet_;
  // Per particle: the facet contacts' force [N] and moment [N m] of this DE step, handed to the
  // DE step as external loads; zero for every sphere not in active_.
  std::vector<Vec3> facet_force_, facet_moment_;
  std::vector<Vec3> position_at_search_;
  std::vector<Index> hot_quads_;   // quads of the candidate facets, ascending
  std::vector<char> quad_is_hot_;  // per quad (scratch for hot_quads_)
  double skin_ = 0.0, margin_ = 0.0, cell_ = 0.0;

  bool initialized_ = false;
  bool de_automatic_ = true;
  bool rolling_ = false;
  bool nodes_moving_ = false;      // some FE node velocity is non-zero (facets move between FE steps)
  mutable bool facets_stale_ = false;  // some quad not hot is behind the node positions
  mutable bool hot_quads_behind_ = false;  // the hot quads too (from the last DE step to the end of step())
  double lambda_potential_ = 0.0;  // one interface contact per sphere, max over spheres [1/s²]
  int n_ = 1;
  long searches_ = 0, narrow_passes_ = 0;
  CouplingTimers timers_;
};

}  // namespace fedem::coupling
