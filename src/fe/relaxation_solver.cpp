#include "fedem/fe/relaxation_solver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "fedem/core/error.hpp"
#include "fedem/core/parallel.hpp"

namespace fedem::fe {

namespace {

Mesh checked(Mesh mesh) {
  mesh.validate();
  if (mesh.element_count() == 0) throw InputError("relaxation solver: the mesh has no elements");
  std::vector<char> used(static_cast<std::size_t>(mesh.node_count()), 0);
  for (const Hex8& c : mesh.elements)
    for (Index n : c) used[static_cast<std::size_t>(n)] = 1;
  for (Index n = 0; n < mesh.node_count(); ++n)
    if (!used[static_cast<std::size_t>(n)])
      throw InputError("relaxation solver: node " + std::to_string(n) +
                       " belongs to no element (it would have no mass and no stiffness)");
  return mesh;
}

void check_settings(const RelaxationSettings& s, const ElasticMaterial& material) {
  if (!(std::isfinite(s.time_step) && s.time_step >= 0.0))
    throw InputError("relaxation settings: time_step must be >= 0 s (0 = automatic)");
  if (s.kinematics == Kinematics::kCorotational && s.product != StiffnessProduct::kElementByElement)
    throw InputError("relaxation settings: corotational kinematics needs the element-by-element product");
  if (!(s.time_step_safety > 0.0 && s.time_step_safety <= 1.0))
    throw InputError("relaxation settings: time_step_safety must be in (0, 1]");
  if (!(s.mass_scale >= 1.0 && std::isfinite(s.mass_scale)))
    throw InputError(
        "relaxation settings: mass_scale must be >= 1 (fictitious masses below the Gershgorin "
        "scaling would make the requested step unstable)");
  if (!(s.damping_coefficient >= 0.0 && std::isfinite(s.damping_coefficient)))
    throw InputError("relaxation settings: damping_coefficient must be finite and >= 0 1/s");
  if (!(s.damping_smoothing >= 0.0 && s.damping_smoothing < 1.0))
    throw InputError("relaxation settings: damping_smoothing must be in [0, 1)");
  if (!(s.max_displacement_ratio > 0.0)) throw InputError("relaxation settings: max_displacement_ratio must be > 0");
  if (s.mass == MassKind::kPhysical && !(material.density() > 0.0))
    throw InputError("relaxation settings: physical masses need a material density > 0 kg/m^3");
}

/// Below this many dofs a dof loop runs on one thread (a parallel region costs more than it saves).
constexpr Index kParallelDofs = 16384;

/// Sums over the dofs of one evaluated state (see step()).
using StateSums = Eigen::Matrix<double, 6, 1>;  // r_f², (Kx)², P², v_fᵀ K Δx, v_fᵀ M v_f, x²

}  // namespace

RelaxationSolver::RelaxationSolver(Mesh mesh, const ElasticMaterial& material, RelaxationSettings settings)
    : mesh_(checked(std::move(mesh))),
      material_(material),
      settings_(settings),
      stiffness_((check_settings(settings, material), mesh_), material, settings.element, settings.product, true,
                 settings.kinematics) {
  const Index ndof = 3 * mesh_.node_count();
  row_sums_ = settings_.kinematics == Kinematics::kCorotational ? stiffness_.rotation_invariant_row_bounds()
                                                                 : stiffness_.absolute_row_sums();
  node_stiffness_ = Eigen::VectorXd::Zero(ndof);
  u_ = v_ = internal_ = previous_internal_ = loads_ = external_ = reactions_ = base_ = smoothed_velocity_ =
      smoothed_increment_ = Eigen::VectorXd::Zero(ndof);
  free_ = Eigen::VectorXd::Ones(ndof);
  group_of_dof_.assign(static_cast<std::size_t>(ndof), -1);
  if (settings_.mass == MassKind::kPhysical) {
    physical_mass_ = Eigen::VectorXd::Zero(ndof);
    for (Index e = 0; e < mesh_.element_count(); ++e) {
      const Hex8ShapeValues m = hex8_lumped_mass(element_coordinates(mesh_, e), material_.density());
      const Hex8& c = mesh_.elements[static_cast<std::size_t>(e)];
      for (int a = 0; a < 8; ++a) physical_mass_.segment<3>(3 * c[static_cast<std::size_t>(a)]).array() += m(a);
    }
  }
  Vec3 lo = mesh_.nodes.front(), hi = lo;
  for (const Vec3& x : mesh_.nodes) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  diagonal_ = (hi - lo).norm();
  prepare();
}

// ---- Boundary conditions -------------------------------------------------------------------

Index RelaxationSolver::constrain(const std::vector<Index>& nodes, DofMask dofs) {
  const auto id = static_cast<Index>(groups_.size());
  ConstraintGroup g;
  g.dofs = dofs;
  for (Index n : nodes) {
    if (n < 0 || n >= node_count())
      throw InputError("constraint: node " + std::to_string(n) + " does not exist in the mesh");
    for (int c = 0; c < 3; ++c) {
      if (!dofs[static_cast<std::size_t>(c)]) continue;
      const auto dof = static_cast<std::size_t>(3 * n + c);
      if (group_of_dof_[dof] >= 0)
        throw InputError("constraint: dof " + std::to_string(c) + " of node " + std::to_string(n) +
                         " is already constrained by group " + std::to_string(group_of_dof_[dof]));
      group_of_dof_[dof] = id;
      base_(static_cast<Index>(dof)) = u_(static_cast<Index>(dof));
    }
    g.nodes.push_back(n);
  }
  groups_.push_back(std::move(g));
  dirty_ = true;
  return id;
}

Index RelaxationSolver::constrain(const std::string& node_set, DofMask dofs) {
  const auto it = mesh_.node_sets.find(node_set);
  if (it == mesh_.node_sets.end()) throw InputError("constraint: the mesh has no node set '" + node_set + "'");
  return constrain(it->second, dofs);
}

void RelaxationSolver::move_constraint(Index group, const Vec3& increment, double speed) {
  if (group < 0 || group >= static_cast<Index>(groups_.size()))
    throw InputError("move_constraint: no constraint group " + std::to_string(group));
  if (!(speed > 0.0)) throw InputError("move_constraint: speed must be > 0 m/s (infinity = at once)");
  ConstraintGroup& g = groups_[static_cast<std::size_t>(group)];
  Vec3 inc = increment;
  for (int c = 0; c < 3; ++c)
    if (!g.dofs[static_cast<std::size_t>(c)]) inc(c) = 0.0;  // a free component is not driven
  g.start = g.offset;
  g.increment = inc;
  g.length = inc.norm();
  g.remaining = g.length;
  g.speed = speed;
}

bool RelaxationSolver::constraint_moving(Index group) const {
  return groups_.at(static_cast<std::size_t>(group)).remaining > 0.0;
}

bool RelaxationSolver::any_constraint_moving() const {
  return std::any_of(groups_.begin(), groups_.end(), [](const ConstraintGroup& g) { return g.remaining > 0.0; });
}

Vec3 RelaxationSolver::constraint_offset(Index group) const {
  return groups_.at(static_cast<std::size_t>(group)).offset;
}

Vec3 RelaxationSolver::reaction(Index group) const {
  const ConstraintGroup& g = groups_.at(static_cast<std::size_t>(group));
  Vec3 r = Vec3::Zero();
  for (Index n : g.nodes) r += reactions_.segment<3>(3 * n);
  return r;
}

void RelaxationSolver::set_nodal_load(Index node, const Vec3& force) {
  if (node < 0 || node >= node_count())
    throw InputError("nodal load: node " + std::to_string(node) + " does not exist");
  if (!force.allFinite()) throw InputError("nodal load: non-finite force at node " + std::to_string(node));
  loads_.segment<3>(3 * node) = force;
}

void RelaxationSolver::clear_nodal_loads() { loads_.setZero(); }

void RelaxationSolver::add_node_stiffness(Index node, double stiffness) {
  if (node < 0 || node >= node_count())
    throw InputError("add_node_stiffness: node " + std::to_string(node) + " does not exist");
  if (!(stiffness >= 0.0 && std::isfinite(stiffness)))
    throw InputError("add_node_stiffness: stiffness must be finite and >= 0 N/m");
  node_stiffness_.segment<3>(3 * node).array() += stiffness;
  dirty_ = true;
}

void RelaxationSolver::clear_node_stiffness() {
  node_stiffness_.setZero();
  dirty_ = true;
}

void RelaxationSolver::set_time_step(double dt) {
  if (!(std::isfinite(dt) && dt >= 0.0)) throw InputError("set_time_step: the step must be >= 0 s");
  settings_.time_step = dt;
  dirty_ = true;
}

const FeTimeStepReport& RelaxationSolver::time_step_report() {
  if (dirty_) prepare();
  return report_;
}

const Eigen::VectorXd& RelaxationSolver::masses() {
  if (dirty_) prepare();
  return mass_;
}

// ---- Set-up after a change ------------------------------------------------------------------

void RelaxationSolver::prepare() {
  const Index ndof = stiffness_.dof_count();
  constrained_dofs_.clear();
  for (Index i = 0; i < ndof; ++i) {
    const bool fixed = group_of_dof_[static_cast<std::size_t>(i)] >= 0;
    free_(i) = fixed ? 0.0 : 1.0;
    if (fixed) constrained_dofs_.push_back(i);
  }
  constrained_old_.assign(constrained_dofs_.size(), 0.0);
  const Eigen::VectorXd row = row_sums_ + node_stiffness_;
  const bool fictitious = settings_.mass == MassKind::kFictitious;
  const double requested = settings_.time_step > 0.0 ? settings_.time_step : 1.0;
  mass_ = fictitious ? Eigen::VectorXd(settings_.mass_scale * 0.25 * requested * requested * row) : physical_mass_;
  inv_mass_ = mass_.cwiseInverse();
  double lambda = 0.0;  // Eq. 3 over the free dofs
  for (Index i = 0; i < ndof; ++i)
    if (free_(i) > 0.0) lambda = std::max(lambda, row(i) * inv_mass_(i));
  report_.lambda_bound = lambda;
  report_.bound = lambda > 0.0 ? 2.0 / std::sqrt(lambda) : std::numeric_limits<double>::infinity();
  report_.automatic = !fictitious && settings_.time_step == 0.0;
  if (fictitious)
    report_.step = requested;
  else
    report_.step = report_.automatic ? settings_.time_step_safety * report_.bound : settings_.time_step;
  if (!std::isfinite(report_.step))
    throw InputError("relaxation solver: every dof is constrained, so no automatic step exists; set time_step");

  dirty_ = false;
}

// ---- Stepping -------------------------------------------------------------------------------

void RelaxationSolver::advance_constraints() {
  const double dt = report_.step;
  for (ConstraintGroup& g : groups_) {
    if (g.remaining <= 0.0) continue;
    const double move = std::min(g.remaining, g.speed * dt);  // speed = ∞ moves it at once
    g.remaining = move >= g.remaining ? 0.0 : g.remaining - move;
    // From the motion's start, so the final offset is start + increment to the last bit.
    g.offset = g.remaining == 0.0 ? Vec3(g.start + g.increment)
                                  : Vec3(g.start + ((g.length - g.remaining) / g.length) * g.increment);
  }
}

void RelaxationSolver::step() {
  if (dirty_) prepare();
  evaluated_state_settled_ = !any_constraint_moving();
  previous_internal_.swap(internal_);  // keep K x^{n−1} for the adaptive damping
  stiffness_.internal_force(u_, internal_);
  const bool adaptive = settings_.damping == DampingKind::kAdaptive;

  const Index ndof = stiffness_.dof_count();
  const double* kx = internal_.data();
  const double* p = loads_.data();
  const double* pe = external_.data();
  const double* x = u_.data();
  const double* fr = free_.data();
  const double* m = mass_.data();
  const double* kxp = previous_internal_.data();
  // The increment the adaptive rule measures: v^{n−½} and K Δx, or with damping_smoothing β > 0
  // their moving averages (updated only then: fixed damping and β = 0 read the raw increment).
  const double* v_now = v_.data();
  const bool smoothed = adaptive && settings_.damping_smoothing > 0.0;
  if (smoothed) {
    const double beta = settings_.damping_smoothing;
    double* sv = smoothed_velocity_.data();
    double* sk = smoothed_increment_.data();
#pragma omp parallel for schedule(static) if (ndof >= kParallelDofs)
    for (Index i = 0; i < ndof; ++i) {
      sv[i] = beta * sv[i] + (1.0 - beta) * v_now[i];
      sk[i] = beta * sk[i] + (1.0 - beta) * (kx[i] - kxp[i]);
    }
  }
  const auto state_sums = [&](const double* vq, auto increment) {
    return deterministic_sum<StateSums>(ndof, StateSums::Zero(), [&](std::ptrdiff_t i) {
      const double load = p[i] + pe[i];
      const double r = load - kx[i];
      StateSums s;
      s << fr[i] * r * r, kx[i] * kx[i], load * load, fr[i] * vq[i] * increment(i), fr[i] * m[i] * vq[i] * vq[i],
          x[i] * x[i];
      return s;
    });
  };
  const double* sk = smoothed_increment_.data();
  const StateSums sums = smoothed ? state_sums(smoothed_velocity_.data(), [sk](std::ptrdiff_t i) { return sk[i]; })
                                  : state_sums(v_now, [kx, kxp](std::ptrdiff_t i) { return kx[i] - kxp[i]; });
  if (!sums.allFinite()) fail("non-finite displacements or forces");
  const double rms = std::sqrt(sums(5) / static_cast<double>(node_count()));
  if (rms > settings_.max_displacement_ratio * diagonal_) {
    std::ostringstream s;
    s << "RMS nodal displacement " << rms << " m exceeds " << settings_.max_displacement_ratio
      << " x the mesh diagonal (" << diagonal_ << " m), the relaxation is diverging";
    fail(s.str());
  }
  const double scale = std::sqrt(std::max(sums(1), sums(2)));
  residual_ratio_ = scale > 0.0 ? std::sqrt(sums(0)) / scale : 0.0;

  const double dt = report_.step;
  if (adaptive) {
    // c = 2 ω₀, ω₀² = Δx_fᵀ K Δx_f / Δx_fᵀ M Δx_f with Δx = x^n − x^{n−1} = Δt v^{n−½} and
    // K Δx = K x^n − K x^{n−1} (both averaged when damping_smoothing > 0). Capped at 2/Δt (beyond, the velocity factor (2 − cΔt) would
    // change sign; the scheme stays stable but relaxes no faster).
    const double w2 = sums(4) > 0.0 ? std::max(0.0, sums(3) / (dt * sums(4))) : 0.0;
    damping_ = std::min(2.0 * std::sqrt(w2), 2.0 / dt);
  } else {
    damping_ = settings_.damping_coefficient;
  }
  const double a = (2.0 - damping_ * dt) / (2.0 + damping_ * dt);
  const double b = 2.0 * dt / (2.0 + damping_ * dt);
  double* v = v_.data();
  double* xw = u_.data();
  const double* im = inv_mass_.data();
  for (std::size_t k = 0; k < constrained_dofs_.size(); ++k) constrained_old_[k] = xw[constrained_dofs_[k]];
#pragma omp parallel for schedule(static) if (ndof >= kParallelDofs)
  for (Index i = 0; i < ndof; ++i) {
    v[i] = a * v[i] + b * (p[i] + pe[i] - kx[i]) * im[i];
    xw[i] += dt * v[i];
  }

  // Constrained dofs: reaction of state n, then the prescribed displacement of state n+1.
  advance_constraints();
  reactions_.setZero();
  for (std::size_t k = 0; k < constrained_dofs_.size(); ++k) {
    const Index i = constrained_dofs_[k];
    reactions_(i) = kx[i] - p[i] - pe[i];
    const ConstraintGroup& g = groups_[static_cast<std::size_t>(group_of_dof_[static_cast<std::size_t>(i)])];
    const double target = base_(i) + g.offset(i % 3);
    v[i] = (target - constrained_old_[k]) / dt;
    xw[i] = target;
  }
  time_ += dt;
  ++steps_;
}

RelaxationResult RelaxationSolver::run_to_convergence(double tolerance, long max_steps) {
  if (!(tolerance > 0.0)) throw InputError("run_to_convergence: the tolerance must be > 0");
  if (max_steps < 0) throw InputError("run_to_convergence: max_steps must be >= 0");
  RelaxationResult r;
  for (long k = 0; k < max_steps; ++k) {
    step();
    ++r.steps;
    if (evaluated_state_settled_ && residual_ratio_ <= tolerance) {
      r.converged = true;
      break;
    }
  }
  r.residual_ratio = residual_ratio_;
  return r;
}

void RelaxationSolver::fail(const std::string& symptom) const {
  std::ostringstream s;
  s << "FE relaxation unstable at step " << steps_ << " (t = " << time_ << " s): " << symptom << ". ";
  if (report_.ratio() > 1.0) {
    s << "The time step dt = " << report_.step
      << " s exceeds the Gershgorin stability bound 2/sqrt(lambda_m) = " << report_.bound << " s (ratio "
      << report_.ratio() << ", Eqs. 2-3): reduce the step, or use fictitious masses scaled for it.";
  } else {
    s << "The time step dt = " << report_.step << " s is within the stability bound " << report_.bound << " s (ratio "
      << report_.ratio()
      << "): check the nodal loads and external forces for huge or non-finite values, and that the stiffness "
         "added at nodes (add_node_stiffness) covers the springs acting there.";
  }
  throw InstabilityError(s.str());
}

// ---- Results --------------------------------------------------------------------------------

Hex8GaussStress RelaxationSolver::gauss_stress(Index element) const {
  const Hex8& c = mesh_.elements.at(static_cast<std::size_t>(element));
  Hex8Vector ue;
  for (int a = 0; a < 8; ++a) ue.segment<3>(3 * a) = u_.segment<3>(3 * c[static_cast<std::size_t>(a)]);
  return hex8_gauss_stress(element_coordinates(mesh_, element), material_.elasticity_matrix(), ue, settings_.element,
                           settings_.kinematics);
}

std::vector<Hex8GaussStress> RelaxationSolver::gauss_stresses() const {
  std::vector<Hex8GaussStress> s(static_cast<std::size_t>(mesh_.element_count()));
  const Index ne = mesh_.element_count();
#pragma omp parallel for schedule(static)
  for (Index e = 0; e < ne; ++e) s[static_cast<std::size_t>(e)] = gauss_stress(e);
  return s;
}

std::vector<ProfilePoint> RelaxationSolver::displacement_profile(const Vec3& point, const Vec3& direction,
                                                                 double tolerance) const {
  if (!(direction.norm() > 0.0)) throw InputError("displacement_profile: the direction must be non-zero");
  const Vec3 d = direction.normalized();
  std::vector<ProfilePoint> out;
  for (Index n = 0; n < node_count(); ++n) {
    const Vec3& x = mesh_.nodes[static_cast<std::size_t>(n)];
    const double s = (x - point).dot(d);
    if ((x - point - s * d).norm() <= tolerance) out.push_back({n, s, x, displacement(n)});
  }
  std::sort(out.begin(), out.end(),
            [](const ProfilePoint& a, const ProfilePoint& b) { return a.s < b.s || (a.s == b.s && a.node < b.node); });
  return out;
}

}  // namespace fedem::fe
