#pragma once
/// Explicit dynamic relaxation of a hex8 model (paper §2.1, Eqs. 1-3):
///
///   M ẍ + c M ẋ + K x = P        (Eq. 1; x = nodal displacements, P = nodal loads + external forces)
///
/// integrated with central differences and a lumped (diagonal) M, per degree of freedom i:
///
///   v_i^{n+½} = [(2 − cΔt) v_i^{n−½} + 2Δt (P_i − (K x^n)_i) / M_ii] / (2 + cΔt)
///   x_i^{n+1} = x_i^n + Δt v_i^{n+½}
///
/// The scheme is stable for Δt ≤ 2/√λ_max(M⁻¹K) whatever c ≥ 0 (Eq. 2); the solver bounds λ_max
/// by Gershgorin, λ_m ≤ max_i (Σ_j |K_ij| + k_i) / M_ii (Eq. 3), over the free dofs, where k_i is
/// the stiffness of external springs at node i (add_node_stiffness: the FE-DE interface contacts).
///
/// Masses (RelaxationSettings::mass):
///  - kPhysical: M_ii = Σ_e ρ ∫ N_i dV (row-sum lumping, fedem/fe/hex8_element.hpp). Δt is
///    `time_step` if given, else time_step_safety × the bound.
///  - kFictitious: M_ii = s (Δt²/4) (Σ_j |K_ij| + k_i), s = mass_scale ≥ 1 (Underwood), so the
///    requested Δt is stable by construction (its ratio to the bound is 1/√s).
/// Damping c (RelaxationSettings::damping): fixed, or adaptive c = 2 ω₀ with ω₀² the Rayleigh
/// quotient Δxᵀ K Δx / Δxᵀ M Δx of the current increment Δx = x^n − x^{n−1} over the free dofs
/// (K Δx is the change of the internal forces, so it costs no extra product). As relaxation
/// proceeds the increment is dominated by the slowest mode still moving, so c tracks critical
/// damping of that mode (Papadrakakis 1981; Underwood 1983 uses the same quotient with a
/// diagonal local stiffness). On the pullout grid it converged about ten times faster than the
/// quotient of the total displacement, which damps soft modes far above critical.
///
/// Boundary conditions: constraint groups (a node set and a dof mask) held at their displacement
/// or moved rigidly by an increment at a speed and then held (the pullout clamp); nodal loads;
/// an external force array the coupling fills before each step. Reactions R = K x − P at
/// constrained dofs are the forces the supports apply to the structure [N].
///
/// Convergence: residual ratio ‖P − K x‖_free / max(‖K x‖, ‖P‖) (2-norms, free dofs in the
/// numerator, all dofs in the denominator so that a displacement-driven problem is measured
/// against its reactions). Instability (non-finite state, or an RMS nodal displacement above
/// max_displacement_ratio × the mesh's bounding-box diagonal) throws fedem::InstabilityError
/// naming the step, its bound and their ratio; the state is never carried on with NaNs.
///
/// Results are deterministic for any thread count (element slots, node sums in fixed order,
/// reductions by fedem::deterministic_sum).
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <array>
#include <string>
#include <vector>

#include "fedem/core/saved_fields.hpp"
#include "fedem/core/types.hpp"
#include "fedem/fe/elastic_material.hpp"
#include "fedem/fe/hex8_element.hpp"
#include "fedem/fe/mesh.hpp"
#include "fedem/fe/stiffness_operator.hpp"

namespace fedem::fe {

enum class MassKind {
  kPhysical,    ///< ρ ∫ N_i dV (needs density > 0)
  kFictitious,  ///< relaxation masses scaled to the requested step
};

enum class DampingKind {
  kFixed,     ///< c = damping_coefficient
  kAdaptive,  ///< c = 2 √(Rayleigh quotient of the current increment)
};

struct RelaxationSettings {
  Hex8Formulation element = Hex8Formulation::kStandard;            ///< the paper's element by default
  StiffnessProduct product = StiffnessProduct::kElementByElement;  ///< faster on geogrids (measured)
  /// Small strain (the paper's) or corotational (large rotations: fedem/fe/corotation.hpp; needs
  /// the element-by-element product, and bounds the step by rotation-invariant row bounds).
  Kinematics kinematics = Kinematics::kSmallStrain;
  MassKind mass = MassKind::kFictitious;
  /// Δt [s]. Physical masses: 0 = automatic (time_step_safety × bound), > 0 forced as given.
  /// Fictitious masses: the step the masses are scaled for; 0 = 1 s (the relaxation path does
  /// not depend on the scale of Δt when M is scaled with it).
  double time_step = 0.0;
  double time_step_safety = 0.9;  ///< automatic Δt / bound, in (0, 1] (physical masses)
  double mass_scale = 1.1;        ///< s ≥ 1 of the fictitious masses
  DampingKind damping = DampingKind::kAdaptive;
  double damping_coefficient = 0.0;     ///< c [1/s] when damping is kFixed, ≥ 0
  /// β in [0, 1): the adaptive rule takes its Rayleigh quotient of the increment smoothed as
  /// Δx̄ ← β Δx̄ + (1 − β) Δx (and K Δx̄ alike, so no extra product), a moving average over about
  /// 1/(1 − β) steps. 0 = the current increment. Loads that jitter every step (sphere contacts
  /// in a coupled stage) make the raw increment follow the stiffest modes and pin c near its
  /// cap; the average keeps the slow modes that are still relaxing.
  double damping_smoothing = 0.0;
  double max_displacement_ratio = 1.0;  ///< instability: RMS |u| / bounding-box diagonal above this
};

/// The step in use and the Gershgorin bound it is checked against (Eqs. 2-3).
struct FeTimeStepReport {
  double step = 0.0;          ///< Δt [s]
  double bound = 0.0;         ///< 2/√λ_m [s], λ_m the Gershgorin bound over the free dofs
  double lambda_bound = 0.0;  ///< λ_m [1/s²]
  bool automatic = true;      ///< Δt follows the bound (physical masses, time_step = 0)
  [[nodiscard]] double ratio() const { return bound > 0.0 ? step / bound : 0.0; }
};

struct RelaxationResult {
  bool converged = false;     ///< residual ratio ≤ tolerance with every constraint at rest
  long steps = 0;             ///< steps taken by this call
  double residual_ratio = 0;  ///< at the last evaluated state
};

/// A node on a profile line: reference position, distance s along the line, displacement.
struct ProfilePoint {
  Index node = 0;
  double s = 0.0;     ///< (X − point)·direction [m]
  Vec3 position;      ///< reference coordinates [m]
  Vec3 displacement;  ///< [m]
};

using DofMask = std::array<bool, 3>;  ///< which of x, y, z a constraint holds
inline constexpr DofMask kAllDofs{true, true, true};

/// Where a constraint group stands in its prescribed motion (RelaxationSolver::move_constraint).
struct ConstraintMotion {
  Vec3 offset = Vec3::Zero();     ///< moved so far [m]
  Vec3 start = Vec3::Zero();      ///< offset when the motion in progress began [m]
  Vec3 increment = Vec3::Zero();  ///< the motion in progress [m]
  double length = 0.0;            ///< |increment| [m]
  double remaining = 0.0;         ///< distance still to move [m]
  double speed = 0.0;             ///< [m/s]

  template <class F>
  static constexpr void saved_fields(F&& f) {
    f("offset", &ConstraintMotion::offset);
    f("start", &ConstraintMotion::start);
    f("increment", &ConstraintMotion::increment);
    f("length", &ConstraintMotion::length);
    f("remaining", &ConstraintMotion::remaining);
    f("speed", &ConstraintMotion::speed);
  }
};
static_assert(lists_every_member<ConstraintMotion>());

struct RelaxationState;  // fedem/fe/relaxation_state.hpp

class RelaxationSolver {
 public:
  /// Checks the mesh (Mesh::validate), the settings and that every node belongs to an element;
  /// computes element matrices, masses and the step. Throws InputError.
  RelaxationSolver(Mesh mesh, const ElasticMaterial& material, RelaxationSettings settings = {});

  // ---- Boundary conditions and loads --------------------------------------------------------
  /// Constrain the `dofs` of `nodes` at their current displacement; returns the group id.
  /// Throws InputError for a missing node or a dof that is already constrained.
  Index constrain(const std::vector<Index>& nodes, DofMask dofs = kAllDofs);
  /// Same for a named node set of the mesh.
  Index constrain(const std::string& node_set, DofMask dofs = kAllDofs);
  /// Move group `group` rigidly by `increment` [m] (constrained components only) at `speed`
  /// [m/s] (infinity: in one step), then hold it. Replaces a motion still in progress.
  void move_constraint(Index group, const Vec3& increment, double speed);
  [[nodiscard]] bool constraint_moving(Index group) const;
  [[nodiscard]] bool any_constraint_moving() const;
  /// Displacement the group has been moved by since it was constrained [m].
  [[nodiscard]] Vec3 constraint_offset(Index group) const;
  /// Sum of the reactions over the group's nodes [N] (e.g. the clamp force).
  [[nodiscard]] Vec3 reaction(Index group) const;
  /// Reactions per dof [N] (zero at free dofs), of the last evaluated state.
  [[nodiscard]] const Eigen::VectorXd& reactions() const { return reactions_; }

  void set_nodal_load(Index node, const Vec3& force);  ///< [N], held until changed
  void clear_nodal_loads();
  /// External nodal forces [N] (3 per node, node-major), added to P; the coupling fills them
  /// before each step. They are kept until changed.
  Eigen::VectorXd& external_forces() { return external_; }

  /// Add a spring stiffness [N/m] at a node to the step bound (and to the fictitious masses);
  /// it adds no force. The coupling adds interface-contact normal stiffness here.
  void add_node_stiffness(Index node, double stiffness);
  void clear_node_stiffness();
  /// Change the requested step [s] (fictitious masses are rescaled; physical: forced step).
  void set_time_step(double dt);

  // ---- Stepping -----------------------------------------------------------------------------
  /// One central-difference step.
  void step();
  /// Step until the residual ratio ≤ tolerance with no constraint moving, or max_steps.
  RelaxationResult run_to_convergence(double tolerance, long max_steps);

  // ---- State and results --------------------------------------------------------------------
  [[nodiscard]] const Mesh& mesh() const { return mesh_; }
  [[nodiscard]] Index node_count() const { return mesh_.node_count(); }
  [[nodiscard]] const RelaxationSettings& settings() const { return settings_; }
  [[nodiscard]] double time() const { return time_; }
  [[nodiscard]] long step_count() const { return steps_; }
  [[nodiscard]] double time_step() const { return report_.step; }
  /// Refreshes masses and bound if loads or stiffness changed since the last step.
  [[nodiscard]] const FeTimeStepReport& time_step_report();
  [[nodiscard]] double damping_coefficient() const { return damping_; }  ///< c of the last step [1/s]
  [[nodiscard]] double residual_ratio() const { return residual_ratio_; }
  [[nodiscard]] const Eigen::VectorXd& displacements() const { return u_; }  ///< [m], node-major
  [[nodiscard]] const Eigen::VectorXd& velocities() const { return v_; }     ///< [m/s], half step
  [[nodiscard]] const Eigen::VectorXd& masses();                             ///< M_ii [kg] per dof
  [[nodiscard]] Vec3 displacement(Index node) const { return u_.segment<3>(3 * node); }
  [[nodiscard]] Vec3 velocity(Index node) const { return v_.segment<3>(3 * node); }
  [[nodiscard]] Vec3 position(Index node) const {
    return mesh_.nodes[static_cast<std::size_t>(node)] + displacement(node);
  }
  /// Internal forces f_int(x) [N] of the last evaluated state (K x for small strain).
  [[nodiscard]] const Eigen::VectorXd& internal_forces() const { return internal_; }
  /// Gauss-point stresses of every element [Pa] for the current displacements.
  [[nodiscard]] std::vector<Hex8GaussStress> gauss_stresses() const;
  [[nodiscard]] Hex8GaussStress gauss_stress(Index element) const;
  /// Nodes whose reference position lies within `tolerance` [m] of the line through `point`
  /// along `direction`, sorted by s (then node id), with their displacements.
  [[nodiscard]] std::vector<ProfilePoint> displacement_profile(const Vec3& point, const Vec3& direction,
                                                               double tolerance) const;
  [[nodiscard]] StiffnessOperator& stiffness() { return stiffness_; }

  // ---- Checkpoints (fedem/fe/relaxation_state.hpp, src/fe/relaxation_state.cpp) -----------
  /// Everything stepping depends on beyond the mesh, material, settings and constraint sets.
  [[nodiscard]] RelaxationState save_state() const;
  /// Continue from a saved state; the solver must have been built and constrained as the saved one.
  void restore_state(const RelaxationState& state);
  /// The fields of a RelaxationState, each with the member it is saved from: f(name,
  /// &RelaxationState::field, &RelaxationSolver::member or computed(...)).
  template <class F>
  static constexpr void state_fields(F&& f);

 private:
  struct ConstraintGroup : ConstraintMotion {
    std::vector<Index> nodes;
    DofMask dofs{};
  };

  void prepare();  // masses, bound, step and constraint lists after a change
  void advance_constraints();
  [[noreturn]] void fail(const std::string& symptom) const;

  Mesh mesh_;
  ElasticMaterial material_;
  RelaxationSettings settings_;
  StiffnessOperator stiffness_;
  Eigen::VectorXd row_sums_;        ///< Σ_j |K_ij| (corotational: Σ_j ‖K_ij‖_F over node blocks)
  Eigen::VectorXd physical_mass_;   ///< ρ ∫ N_i dV per dof (empty for fictitious masses)
  Eigen::VectorXd node_stiffness_;  ///< k_i per dof [N/m]
  Eigen::VectorXd mass_, inv_mass_;
  Eigen::VectorXd free_;  ///< 1 at free dofs, 0 at constrained ones
  Eigen::VectorXd u_, v_, internal_, loads_, external_, reactions_;
  Eigen::VectorXd previous_internal_;  ///< K x^{n−1} (adaptive damping)
  Eigen::VectorXd smoothed_velocity_;   ///< moving average of v^{n−½} = Δx / Δt (damping_smoothing) [m/s]
  Eigen::VectorXd smoothed_increment_;  ///< moving average of K Δx [N]
  Eigen::VectorXd base_;               ///< constrained dofs: displacement when constrained
  std::vector<ConstraintGroup> groups_;
  std::vector<Index> constrained_dofs_;
  std::vector<double> constrained_old_;  ///< x^n of the constrained dofs (step workspace)
  std::vector<Index> group_of_dof_;      ///< −1 for free dofs
  double diagonal_ = 0.0;                ///< bounding-box diagonal of the mesh [m]
  FeTimeStepReport report_;
  bool dirty_ = true;
  bool evaluated_state_settled_ = false;
  double damping_ = 0.0;
  double residual_ratio_ = 0.0;
  double time_ = 0.0;
  long steps_ = 0;
};

}  // namespace fedem::fe
