#include "fedem/de/solver.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <sstream>

#include "fedem/core/error.hpp"
#include "fedem/core/parallel.hpp"

namespace fedem::de {
namespace {

/// Loops shorter than this run on one thread: below it the fork/join of a parallel region costs
/// more than the work it shares (results are the same either way).
constexpr fedem::Index kParallelMin = 4096;
/// The same for loops over contacts: a contact costs several particle updates.
constexpr fedem::Index kParallelMinContacts = 1024;

/// Rows [lo, hi) of thread t of nt for a CSR row split `first` (size n + 1): each thread gets
/// about the same number of contacts, since a row costs its contact count. Every row is
/// computed the same way whatever the split, so results do not depend on it.
inline std::pair<fedem::Index, fedem::Index> balanced_rows(const fedem::Index* first, fedem::Index n, int t, int nt) {
  const auto row_at = [&](int k) -> fedem::Index {
    if (k <= 0) return 0;
    if (k >= nt) return n;
    const auto target = static_cast<fedem::Index>(static_cast<long long>(first[n]) * k / nt);
    return static_cast<fedem::Index>(std::lower_bound(first, first + n, target) - first);
  };
  return {row_at(t), row_at(t + 1)};
}

inline double sign(double x) { return static_cast<double>((x > 0.0) - (x < 0.0)); }

/// Cundall local damping of one force (or moment) vector, component by component:
/// F_i ← F_i − λ |F_i| sign(v_i), v the mid-step velocity estimate (DESIGN appendix).
inline Vec3 damp(const Vec3& f, const Vec3& v_mid, double lambda) {
  return {f.x() - lambda * std::abs(f.x()) * sign(v_mid.x()), f.y() - lambda * std::abs(f.y()) * sign(v_mid.y()),
          f.z() - lambda * std::abs(f.z()) * sign(v_mid.z())};
}

}  // namespace

Solver::Solver(SolverSettings settings) : settings_(std::move(settings)) {}

Index Solver::add_wall(const Wall& w) {
  if (!(std::abs(w.normal.norm() - 1.0) < 1e-9)) throw InputError("wall '" + w.name + "': normal must be a unit vector");
  walls_.push_back(w);
  needs_rebuild_ = true;
  return static_cast<Index>(walls_.size() - 1);
}

void Solver::initialize() {
  const SolverSettings& s = settings_;
  if (!(s.local_damping >= 0.0 && s.local_damping < 1.0)) throw InputError("local_damping must be in [0, 1)");
  if (!(s.time_step >= 0.0)) throw InputError("time_step must be >= 0 (0 selects the automatic step)");
  if (!(s.time_step_safety > 0.0 && s.time_step_safety <= 1.0)) throw InputError("time_step_safety must be in (0, 1]");
  if (!(s.skin >= 0.0)) throw InputError("skin must be >= 0");
  for (Wall& w : walls_) {
    if (w.finite()) {
      if (!(std::abs(w.axis.norm() - 1.0) < 1e-9 && std::abs(w.axis.dot(w.normal)) < 1e-9 && w.half_u > 0.0 && w.half_v > 0.0))
        throw InputError("wall '" + w.name + "': a finite wall needs a unit axis in its plane and half-widths > 0");
      if (w.area <= 0.0 && std::isfinite(w.half_u) && std::isfinite(w.half_v)) w.area = 4.0 * w.half_u * w.half_v;
    }
    if (w.material < 0 || w.material >= materials_.size()) throw InputError("wall '" + w.name + "': material id out of range");
    if (w.control == WallControl::kServo && !(w.area > 0.0 && w.target_stress >= 0.0 && w.servo_relaxation > 0.0 &&
                                              w.servo_relaxation <= 1.0 && w.max_speed > 0.0))
      throw InputError("wall '" + w.name + "': a servo wall needs area > 0, target_stress >= 0, servo_relaxation in (0, 1] and max_speed > 0");
  }
  finite_walls_ = std::any_of(walls_.begin(), walls_.end(), [](const Wall& w) { return w.finite(); });
  rolling_ = materials_.any_rolling();
  const double r_min = particles_.empty() ? 0.0 : *std::min_element(particles_.radius.begin(), particles_.radius.end());
  skin_ = s.skin > 0.0 ? s.skin : 0.4 * r_min;
  initialized_ = true;
  needs_rebuild_ = true;
  rebuild_neighbors();
  compute_forces();  // contact stiffnesses for the first bound
  update_time_step();
}

void Solver::sort_particles_spatially() {
  const Index n = particles_.size();
  if (n == 0) return;
  Vec3 lo = particles_.position[0], hi = lo;
  double r_max = 0.0;
  for (Index i = 0; i < n; ++i) {
    lo = lo.cwiseMin(particles_.position[static_cast<std::size_t>(i)]);
    hi = hi.cwiseMax(particles_.position[static_cast<std::size_t>(i)]);
    r_max = std::max(r_max, particles_.radius[static_cast<std::size_t>(i)]);
  }
  // Order by (z, y, x) cell of size 2 r_max: neighbours end up close in memory.
  const double h = 2.0 * r_max;
  auto key = [&](Index i) {
    const Vec3 c = ((particles_.position[static_cast<std::size_t>(i)] - lo) / h).array().floor();
    return std::array<long, 3>{static_cast<long>(c.z()), static_cast<long>(c.y()), static_cast<long>(c.x())};
  };
  std::vector<Index> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](Index a, Index b) { return key(a) < key(b); });
  particles_.reorder(order);
  pairs_.clear();
  wall_pairs_.clear();
  needs_rebuild_ = true;
}

void Solver::rebuild_neighbors() {
  const Index n = particles_.size();
  // Pair list with history carried over.
  grid_.find_pairs(particles_.position, particles_.radius, skin_, build_a_, build_b_);
  pairs_.rebuild(std::move(build_a_), std::move(build_b_));
  adjacency_.build(pairs_, n);
  // Wall list: particles within r + skin in front of a wall (and not past it).
  std::vector<Index> wa, wb;
  for (Index i = 0; i < n; ++i) {
    const Vec3& x = particles_.position[static_cast<std::size_t>(i)];
    const double r = particles_.radius[static_cast<std::size_t>(i)];
    for (Index w = 0; w < static_cast<Index>(walls_.size()); ++w) {
      const double d = walls_[static_cast<std::size_t>(w)].distance(x);
      const Wall& wall = walls_[static_cast<std::size_t>(w)];
      // A finite wall: within the skin of its rectangle, and never from behind.
      if (d < r + skin_ && d > (finite_walls_ && wall.finite() ? 0.0 : -r) && (!finite_walls_ || wall.covers(x, r + skin_))) {
        wa.push_back(i);
        wb.push_back(w);
      }
    }
  }
  wall_pairs_.rebuild(std::move(wa), std::move(wb));
  build_rows(wall_pairs_.a, n, wall_first_);
  position_at_build_ = particles_.position;
  wall_point_at_build_.resize(walls_.size());
  for (std::size_t w = 0; w < walls_.size(); ++w) wall_point_at_build_[w] = walls_[w].point;
  max_travel2_ = 0.0;
  needs_rebuild_ = false;
  build_a_ = {};
  build_b_ = {};
  ++rebuilds_;
}

void Solver::update_time_step() {
  dt_report_.bound = critical_time_step(particles_, materials_, pairs_, wall_pairs_);
  dt_report_.safety = settings_.time_step_safety;
  dt_report_.automatic = settings_.time_step <= 0.0;
  if (dt_report_.automatic) {
    dt_ = settings_.time_step_safety * dt_report_.bound;
    if (!std::isfinite(dt_)) throw InputError("automatic time step: no free particle to derive it from; set time_step");
  } else {
    dt_ = settings_.time_step;
  }
  dt_report_.step = dt_;
}

void Solver::set_time_step(double dt) {
  if (!(std::isfinite(dt) && dt > 0.0)) throw InputError("set_time_step: the step must be finite and > 0 s");
  settings_.time_step = dt;
  dt_ = dt;
  dt_report_.step = dt;
  dt_report_.automatic = false;
}

void Solver::begin_step() {
  FEDEM_VERIFY(initialized_, "Solver::initialize() must be called before stepping");
  if (!needs_rebuild_) {
    // A pair's gap shrinks by at most the travel of both particles; a wall contact's by the
    // particle's travel plus the wall's.
    double wall_travel = 0.0;
    for (std::size_t w = 0; w < walls_.size(); ++w)
      wall_travel = std::max(wall_travel, (walls_[w].point - wall_point_at_build_[w]).norm());
    const double travel = std::sqrt(max_travel2_);
    needs_rebuild_ = 2.0 * travel > skin_ || travel + wall_travel > skin_;
  }
  if (needs_rebuild_) {
    rebuild_neighbors();
    if (dt_report_.automatic) update_time_step();
    else dt_report_.bound = critical_time_step(particles_, materials_, pairs_, wall_pairs_);
  }
}

template <Rolling R>
void Solver::compute_pair_forces() {
  // Row by row: particle i's contacts as A are the contiguous range first[i] .. first[i + 1]
  // (the list is sorted by (a, b)), so i's data is loaded once per row. Each contact writes
  // only its own slot: race-free, the same for any thread count.
  const Index n = particles_.size();
  const Index nc = pairs_.size();
  const ParticleSet& p = particles_;
  const MaterialTable& mats = materials_;
  const Index* const first = adjacency_.first.data();
  const Index* const pair_b = pairs_.b.data();
  const Vec3* const position = p.position.data();
  const Vec3* const velocity = p.velocity.data();
  const Vec3* const spin = p.angular_velocity.data();
  const double* const radius = p.radius.data();
  const int* const material = p.material.data();
  ContactHistory* const history = pairs_.history.data();
  Vec3* const force = pairs_.force.data();
  Vec3* const torque_a = pairs_.torque_a.data();
  Vec3* const torque_b = pairs_.torque_b.data();
  double* const stiffness = pairs_.normal_stiffness.data();
  const double dt = dt_;
  double max_ratio = 0.0;
  Index touching = 0;
#pragma omp parallel reduction(max : max_ratio) reduction(+ : touching) if (nc > kParallelMinContacts)
  {
#ifdef _OPENMP
    const auto [lo, hi] = balanced_rows(first, n, omp_get_thread_num(), omp_get_num_threads());
#else
    const auto [lo, hi] = balanced_rows(first, n, 0, 1);
#endif
    for (Index ii = lo; ii < hi; ++ii) {
      const auto i = static_cast<std::size_t>(ii);
      const Vec3 xi = position[i], vi = velocity[i], wa = spin[i];
      const double ri = radius[i];
      const int mi = material[i];
      const double ei = mats[mi].young_modulus;
      for (Index c = first[i]; c < first[i + 1]; ++c) {
        const auto k = static_cast<std::size_t>(c);
        const auto j = static_cast<std::size_t>(pair_b[k]);
        const Vec3 d = xi - position[j];
        const double rj = radius[j];
        const double dist2 = d.squaredNorm();
        const double reach = ri + rj;
        if (dist2 >= reach * reach) {  // not touching: the contact ends and forgets its history
          if (stiffness[k] != 0.0) {   // outputs already zero if it ended earlier
            history[k] = ContactHistory{};
            force[k].setZero();
            torque_a[k].setZero();
            torque_b[k].setZero();
            stiffness[k] = 0.0;
          }
          continue;
        }
        // dist > 0: coincident centres would give overlap = r_i + r_j, far past the instability
        // threshold; guard the division anyway so that case reports instead of making NaNs.
        const double inv_dist = 1.0 / std::max(std::sqrt(dist2), 1e-300);
        const double dist = dist2 * inv_dist;
        const Vec3 nrm = d * inv_dist;  // from B (j) to A (i)
        const double overlap = reach - dist;
        const Vec3 arm_a = -(ri - 0.5 * overlap) * nrm;  // contact point − x_A
        const Vec3 arm_b = (rj - 0.5 * overlap) * nrm;   // contact point − x_B
        const Vec3& wb = spin[j];
        ContactGeometry g;
        g.normal = nrm;
        g.overlap = overlap;
        g.relative_velocity = (vi + wa.cross(arm_a)) - (velocity[j] + wb.cross(arm_b));
        g.relative_spin = wa - wb;
        g.mean_spin_normal = 0.5 * (wa + wb).dot(nrm);
        g.mean_radius = 0.5 * reach;
        const int mj = material[j];
        const PairParameters& pp = mats.pair(mi, mj);
        const ContactParameters cp = make_contact_parameters(ei, ri, mats[mj].young_modulus, rj, pp.stiffness_ratio,
                                                             pp.friction, pp.rolling_stiffness, pp.rolling_limit);
        const ContactResponse out = contact_law<R>(g, cp, history[k], dt);
        force[k] = out.force;
        torque_a[k] = arm_a.cross(out.force) + out.moment;
        torque_b[k] = arm_b.cross(-out.force) - out.moment;
        stiffness[k] = cp.kn;
        max_ratio = std::max(max_ratio, overlap / std::min(ri, rj));
        ++touching;
      }
    }
  }
  stats_.max_overlap_ratio = max_ratio;
  stats_.pair_contacts = touching;
}

template <Rolling R, bool Finite>
void Solver::compute_wall_forces() {
  const Index nc = wall_pairs_.size();
  const ParticleSet& p = particles_;
  const MaterialTable& mats = materials_;
  const double dt = dt_;
  double max_ratio = stats_.max_overlap_ratio;
  Index touching = 0;
#pragma omp parallel for schedule(static) reduction(max : max_ratio) reduction(+ : touching) if (nc > kParallelMinContacts)
  for (Index c = 0; c < nc; ++c) {
    const auto k = static_cast<std::size_t>(c);
    const auto i = static_cast<std::size_t>(wall_pairs_.a[k]);
    const Wall& w = walls_[static_cast<std::size_t>(wall_pairs_.b[k])];
    const double r = p.radius[i];
    const double dw = w.distance(p.position[i]);
    Vec3 n = w.normal;
    double overlap = r - dw;
    if constexpr (Finite) {
      // Finite wall: contact with the nearest point of its rectangle (the face, or its rim when
      // the centre projects outside); a centre behind the plane does not touch (wall.hpp).
      if (w.finite()) {
        const Vec3 g = w.from_nearest_point(p.position[i]);
        const double gn = g.norm();
        overlap = dw > 0.0 ? r - gn : 0.0;
        if (overlap > 0.0) n = g / gn;
      }
    }
    if (overlap <= 0.0) {
      if (wall_pairs_.normal_stiffness[k] != 0.0) {
        wall_pairs_.history[k] = ContactHistory{};
        wall_pairs_.force[k].setZero();
        wall_pairs_.torque_a[k].setZero();
        wall_pairs_.normal_stiffness[k] = 0.0;
      }
      continue;
    }
    const Vec3 arm_a = -(r - 0.5 * overlap) * n;
    const Vec3& wa = p.angular_velocity[i];
    ContactGeometry g;
    g.normal = n;
    g.overlap = overlap;
    g.relative_velocity = p.velocity[i] + wa.cross(arm_a) - w.velocity;
    g.relative_spin = wa;
    g.mean_spin_normal = 0.5 * wa.dot(n);
    g.mean_radius = r;  // the wall takes the particle's radius (see Wall)
    const PairParameters& pp = mats.pair(p.material[i], w.material);
    const ContactParameters cp = make_contact_parameters(mats[p.material[i]].young_modulus, r,
                                                         mats[w.material].young_modulus, r, pp.stiffness_ratio,
                                                         pp.friction, pp.rolling_stiffness, pp.rolling_limit);
    const ContactResponse out = contact_law<R>(g, cp, wall_pairs_.history[k], dt);
    wall_pairs_.force[k] = out.force;
    wall_pairs_.torque_a[k] = arm_a.cross(out.force) + out.moment;
    wall_pairs_.normal_stiffness[k] = cp.kn;
    max_ratio = std::max(max_ratio, overlap / r);
    ++touching;
  }
  stats_.max_overlap_ratio = max_ratio;
  stats_.wall_contacts = touching;

  // Wall totals, serial in contact order: wall contacts are a surface layer, few beside the
  // pairs. (The particles' share is added per particle in gather_forces.)
  for (Wall& w : walls_) {
    w.force.setZero();
    w.contact_stiffness = 0.0;
    w.contact_count = 0;
  }
  for (Index c = 0; c < nc; ++c) {
    const auto k = static_cast<std::size_t>(c);
    if (wall_pairs_.normal_stiffness[k] <= 0.0) continue;
    Wall& w = walls_[static_cast<std::size_t>(wall_pairs_.b[k])];
    w.force -= wall_pairs_.force[k];
    w.contact_stiffness += wall_pairs_.normal_stiffness[k];
    ++w.contact_count;
  }
}

/// Particle i's resultant, its contacts summed in contact order (race-free, deterministic):
/// first those where it is B (they precede its own row in the (a, b)-sorted list), then its
/// row as A, then its wall contacts.
[[gnu::always_inline]] inline void Solver::gather_particle(std::size_t i, Vec3& f, Vec3& t) const {
  f = Vec3::Zero();
  t = Vec3::Zero();
  const Index* const b_entry = adjacency_.b_entry.data();
  for (Index e = adjacency_.b_offset[i]; e < adjacency_.b_offset[i + 1]; ++e) {
    const auto c = static_cast<std::size_t>(b_entry[e]);
    f -= pairs_.force[c];
    t += pairs_.torque_b[c];
  }
  for (Index c = adjacency_.first[i]; c < adjacency_.first[i + 1]; ++c) {
    const auto k = static_cast<std::size_t>(c);
    f += pairs_.force[k];
    t += pairs_.torque_a[k];
  }
  for (Index c = wall_first_[i]; c < wall_first_[i + 1]; ++c) {
    const auto k = static_cast<std::size_t>(c);
    if (wall_pairs_.normal_stiffness[k] <= 0.0) continue;
    f += wall_pairs_.force[k];
    t += wall_pairs_.torque_a[k];
  }
}

void Solver::gather_forces() {
  const Index n = particles_.size();
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (Index ii = 0; ii < n; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    Vec3 f, t;
    gather_particle(i, f, t);
    particles_.force[i] = f;
    particles_.torque[i] = t;
  }
}

void Solver::compute_contact_forces() {
  if (rolling_) {
    compute_pair_forces<Rolling::kOn>();
    if (finite_walls_) compute_wall_forces<Rolling::kOn, true>();
    else compute_wall_forces<Rolling::kOn, false>();
  } else {
    compute_pair_forces<Rolling::kOff>();
    if (finite_walls_) compute_wall_forces<Rolling::kOff, true>();
    else compute_wall_forces<Rolling::kOff, false>();
  }
}

void Solver::compute_forces() {
  compute_contact_forces();
  gather_forces();
}

/// Cundall-damped leapfrog of particle i under the resultant contact force f and moment t
/// (gravity added here); updates the step's reductions.
[[gnu::always_inline]] inline void Solver::integrate_particle(std::size_t i, const Vec3& f_contact, const Vec3& t, StepChecks& checks) {
  ParticleSet& p = particles_;
  const double dt = dt_;
  const double lambda = settings_.local_damping;
  if (p.flags[i] & kFixed) {  // kinematic: moves with its prescribed velocity
    p.position[i] += dt * p.velocity[i];
  } else {
    const double inv_m = 1.0 / p.mass[i];
    const double inv_i = 1.0 / p.inertia[i];
    const Vec3 f = f_contact + p.mass[i] * settings_.gravity;
    const Vec3 v_mid = p.velocity[i] + (0.5 * dt * inv_m) * f;
    p.velocity[i] += (dt * inv_m) * damp(f, v_mid, lambda);
    const Vec3 w_mid = p.angular_velocity[i] + (0.5 * dt * inv_i) * t;
    p.angular_velocity[i] += (dt * inv_i) * damp(t, w_mid, lambda);
    p.position[i] += dt * p.velocity[i];
  }
  const double v2 = p.velocity[i].squaredNorm();
  checks.bad |= !std::isfinite(v2 + p.position[i].squaredNorm() + p.angular_velocity[i].squaredNorm());
  checks.max_step_ratio = std::max(checks.max_step_ratio, std::sqrt(v2) * dt / p.radius[i]);
  checks.max_travel2 = std::max(checks.max_travel2, (p.position[i] - position_at_build_[i]).squaredNorm());
}

void Solver::integrate() {
  const Index n = particles_.size();
  double max_travel2 = max_travel2_, max_step_ratio = 0.0;
  int bad = 0;
#pragma omp parallel for schedule(static) reduction(max : max_travel2, max_step_ratio) reduction(| : bad) if (n > kParallelMin)
  for (Index ii = 0; ii < n; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    StepChecks checks{max_travel2, max_step_ratio, bad};
    integrate_particle(i, particles_.force[i], particles_.torque[i], checks);
    max_travel2 = checks.max_travel2;
    max_step_ratio = checks.max_step_ratio;
    bad = checks.bad;
  }
  finish_step({max_travel2, max_step_ratio, bad});
}

void Solver::gather_and_integrate() {
  const Index n = particles_.size();
  double max_travel2 = max_travel2_, max_step_ratio = 0.0;
  int bad = 0;
#pragma omp parallel for schedule(static) reduction(max : max_travel2, max_step_ratio) reduction(| : bad) if (n > kParallelMin)
  for (Index ii = 0; ii < n; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    Vec3 f, t;
    gather_particle(i, f, t);
    particles_.force[i] = f;
    particles_.torque[i] = t;
    StepChecks checks{max_travel2, max_step_ratio, bad};
    integrate_particle(i, f, t, checks);
    max_travel2 = checks.max_travel2;
    max_step_ratio = checks.max_step_ratio;
    bad = checks.bad;
  }
  finish_step({max_travel2, max_step_ratio, bad});
}

void Solver::finish_step(const StepChecks& checks) {
  max_travel2_ = checks.max_travel2;
  time_ += dt_;
  ++steps_;

  if (checks.bad) fail("a particle position or velocity is not finite");
  if (stats_.max_overlap_ratio > settings_.max_overlap_ratio) {
    std::ostringstream s;
    s << "a contact overlap reached " << 100.0 * stats_.max_overlap_ratio << " % of the smaller radius (limit "
      << 100.0 * settings_.max_overlap_ratio << " %)";
    fail(s.str());
  }
  if (checks.max_step_ratio > settings_.max_step_travel_ratio) {
    std::ostringstream s;
    s << "kinetic energy runaway: a particle moves " << checks.max_step_ratio << " radii per step (limit "
      << settings_.max_step_travel_ratio << ")";
    fail(s.str());
  }
}

void Solver::advance_walls() {
  const double dt = dt_;
  for (Wall& w : walls_) {
    if (w.control == WallControl::kServo) {
      // Move along the inward normal to cancel a fraction γ of the stress error (see Wall).
      const double error = w.target_stress - w.normal_stress();  // > 0: push in
      const double cap = w.max_speed * dt;
      const double step = w.contact_stiffness > 0.0
                              ? std::clamp(w.servo_relaxation * error * w.area / w.contact_stiffness, -cap, cap)
                              : (error > 0.0 ? cap : 0.0);
      w.velocity = (step / dt) * w.normal;
    } else if (w.control == WallControl::kFixed) {
      w.velocity.setZero();
    }
    w.point += dt * w.velocity;
    w.displacement += dt * w.velocity;
  }
}

void Solver::step() {
  // compute_forces() + integrate() with the per-particle gather fused into the integration
  // (one pass over the particles instead of two; the same operations in the same order).
  begin_step();
  compute_contact_forces();
  gather_and_integrate();
  advance_walls();
}

void Solver::run(long steps) {
  for (long s = 0; s < steps; ++s) step();
}

void Solver::fail(const std::string& symptom) const {
  std::ostringstream s;
  s << "DE instability at step " << steps_ << " (t = " << time_ << " s): " << symptom << ". Likely cause: ";
  if (dt_report_.bound > 0.0 && dt_ > dt_report_.bound)
    s << "the time step " << dt_ << " s exceeds the stability bound " << dt_report_.bound << " s (ratio "
      << dt_ / dt_report_.bound << "); lower time_step or use the automatic step";
  else
    s << "a time step too large for the contact stiffness (dt = " << dt_ << " s, bound " << dt_report_.bound
      << " s) or a contact stiffness (E) too low for the applied load";
  throw InstabilityError(s.str());
}

double Solver::unbalanced_force_ratio() const {
  const ParticleSet& p = particles_;
  const Vec3 g = settings_.gravity;
  struct Acc {
    double sum = 0.0;
    long count = 0;
    Acc& operator+=(const Acc& o) { sum += o.sum; count += o.count; return *this; }
  };
  const Acc body = deterministic_sum<Acc>(p.size(), Acc{}, [&](std::ptrdiff_t i) {
    const auto k = static_cast<std::size_t>(i);
    if (p.flags[k] & kFixed) return Acc{};
    return Acc{(p.force[k] + p.mass[k] * g).norm(), 1};
  });
  auto contact_term = [](const ContactList& l) {
    return [&l](std::ptrdiff_t c) {
      const auto k = static_cast<std::size_t>(c);
      return l.normal_stiffness[k] > 0.0 ? Acc{l.force[k].norm(), 1} : Acc{};
    };
  };
  Acc contact = deterministic_sum<Acc>(pairs_.size(), Acc{}, contact_term(pairs_));
  contact += deterministic_sum<Acc>(wall_pairs_.size(), Acc{}, contact_term(wall_pairs_));
  if (contact.count == 0 || body.count == 0 || contact.sum == 0.0) return 0.0;
  return (body.sum / static_cast<double>(body.count)) / (contact.sum / static_cast<double>(contact.count));
}

double Solver::kinetic_energy() const {
  const ParticleSet& p = particles_;
  return deterministic_sum<double>(p.size(), 0.0, [&](std::ptrdiff_t i) {
    const auto k = static_cast<std::size_t>(i);
    return 0.5 * p.mass[k] * p.velocity[k].squaredNorm() + 0.5 * p.inertia[k] * p.angular_velocity[k].squaredNorm();
  });
}

double Solver::coordination_number() const {
  if (particles_.empty()) return 0.0;
  return 2.0 * static_cast<double>(stats_.pair_contacts) / static_cast<double>(particles_.size());
}

std::uint64_t Solver::state_checksum() const {
  std::uint64_t h = 1469598103934665603ULL;  // FNV-1a over the bytes of every coordinate
  for (const Vec3& x : particles_.position)
    for (int d = 0; d < 3; ++d) {
      std::uint64_t bits;
      const double v = x[d];
      std::memcpy(&bits, &v, sizeof bits);
      for (int b = 0; b < 8; ++b) {
        h ^= (bits >> (8 * b)) & 0xffu;
        h *= 1099511628211ULL;
      }
    }
  return h;
}

}  // namespace fedem::de
