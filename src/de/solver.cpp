#include "fedem/de/solver.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numeric>
#include <sstream>
#include <utility>

#include "fedem/core/error.hpp"
#include "fedem/core/lanes.hpp"
#include "fedem/core/parallel.hpp"
#include "fedem/de/contact_law_lanes.hpp"
#include "step_kernels.hpp"


namespace fedem::de {
using namespace detail;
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

/// Row k of nt − 1 boundaries of the fused step's split (k = 0 and nt: 0 and n). A row costs
/// its contacts plus one for its particle's sum and leapfrog (about a contact's work, perf on
/// the benchmark bed): K(i) = first[i] + i. Thread k ≥ 1 leaves its first particles, those
/// up to reach[lo] (B of earlier threads' contacts), D_k of them, for after the barrier,
/// where all threads share them; its boundary moves back by (nt − k)/nt × D_k of cost, so
/// that the threads reach the barrier together. Results do not depend on the split.
inline fedem::Index shifted_boundary(const fedem::Index* first, const fedem::Index* reach, fedem::Index n, int k, int nt) {
  using fedem::Index;
  if (k <= 0) return 0;
  if (k >= nt) return n;
  const auto row_of_cost = [&](long long target) {  // smallest i with K(i) >= target
    Index lo = 0, hi = n;
    while (lo < hi) {
      const Index mid = lo + (hi - lo) / 2;
      if (static_cast<long long>(first[mid]) + mid < target) lo = mid + 1;
      else hi = mid;
    }
    return lo;
  };
  const long long total = static_cast<long long>(first[n]) + n;
  const long long even = total * k / nt;
  const Index b = row_of_cost(even);
  const long long deferred = std::max<long long>(0, std::min<long long>(reach[b] + 1, n) - b);
  return row_of_cost(even - deferred * (nt - k) / nt);
}

/// The boundaries made non-decreasing (on a small scene the shifts could cross).
inline fedem::Index fused_boundary(const fedem::Index* first, const fedem::Index* reach, fedem::Index n, int k, int nt) {
  fedem::Index b = 0;
  for (int j = 1; j <= std::min(k, nt); ++j) b = std::max(b, shifted_boundary(first, reach, n, j, nt));
  return b;
}

/// Where the largest overlap is (the cold path of the overlap check): the pair or wall contact
/// of largest overlap / smaller radius at the positions after the step, described with its
/// particle indices, centre [m] and, for a wall, its name and whether the sphere is at the rim
/// of a finite wall, so that a user can tell a geometric trap from a stiffness problem.
std::string largest_overlap_site(const ParticleSet& p, const std::vector<Wall>& walls, const ContactList& pairs,
                                 const ContactList& wall_pairs) {
  double worst = -1.0;
  std::ostringstream where;
  for (Index c = 0; c < pairs.size(); ++c) {
    const auto i = static_cast<std::size_t>(pairs.a[static_cast<std::size_t>(c)]);
    const auto j = static_cast<std::size_t>(pairs.b[static_cast<std::size_t>(c)]);
    const double ratio =
        (p.radius[i] + p.radius[j] - (p.position[i] - p.position[j]).norm()) / std::min(p.radius[i], p.radius[j]);
    if (ratio > worst) {
      worst = ratio;
      where.str("");
      where << "between particles " << i << " at (" << p.position[i].transpose() << ") m and " << j;
    }
  }
  for (Index c = 0; c < wall_pairs.size(); ++c) {
    const auto i = static_cast<std::size_t>(wall_pairs.a[static_cast<std::size_t>(c)]);
    const Wall& w = walls[static_cast<std::size_t>(wall_pairs.b[static_cast<std::size_t>(c)])];
    const Vec3& x = p.position[i];
    const bool rim = w.finite() && !w.covers(x);
    const double d = w.finite() ? w.from_nearest_point(x).norm() : w.distance(x);
    const double ratio = (p.radius[i] - d) / p.radius[i];
    if (ratio > worst) {
      worst = ratio;
      where.str("");
      where << "between particle " << i << " at (" << x.transpose() << ") m and " << (rim ? "the rim of " : "")
            << "wall '" << w.name << "'";
    }
  }
  if (worst < 0.0) return "";
  std::ostringstream s;
  s << "; the deepest contact after the step is " << where.str();
  return s.str();
}

}  // namespace

Solver::Solver(SolverSettings settings) : settings_(std::move(settings)) {
  kernel_isa_ = static_cast<int>(best_kernel_isa());
}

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
      // A finite wall: within the skin of its rectangle, and never from behind a plate; a block
      // (a wall with a thickness) also from beside it.
      const bool near = finite_walls_ && wall.finite() && wall.thickness > 0.0
                            ? wall.from_nearest_point(x).norm() < r + skin_
                            : d < r + skin_ && d > (finite_walls_ && wall.finite() ? 0.0 : -r) &&
                                  (!finite_walls_ || wall.covers(x, r + skin_));
      if (near) {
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
  update_contact_parameters();
}

void Solver::update_contact_parameters() {
  const ParticleSet& p = particles_;
  const MaterialTable& mats = materials_;
  pair_params_.resize(static_cast<std::size_t>(pairs_.size()));
  for (std::size_t k = 0; k < pair_params_.size(); ++k) {
    const auto i = static_cast<std::size_t>(pairs_.a[k]), j = static_cast<std::size_t>(pairs_.b[k]);
    const PairParameters& pp = mats.pair(p.material[i], p.material[j]);
    pair_params_[k] = make_contact_parameters(mats[p.material[i]].young_modulus, p.radius[i], mats[p.material[j]].young_modulus,
                                              p.radius[j], pp.stiffness_ratio, pp.friction, pp.rolling_stiffness, pp.rolling_limit);
  }
  wall_params_.resize(static_cast<std::size_t>(wall_pairs_.size()));
  for (std::size_t k = 0; k < wall_params_.size(); ++k) {
    const auto i = static_cast<std::size_t>(wall_pairs_.a[k]);
    const int wm = walls_[static_cast<std::size_t>(wall_pairs_.b[k])].material;
    const double r = p.radius[i];
    const PairParameters& pp = mats.pair(p.material[i], wm);
    wall_params_[k] = make_contact_parameters(mats[p.material[i]].young_modulus, r, mats[wm].young_modulus, r,
                                              pp.stiffness_ratio, pp.friction, pp.rolling_stiffness, pp.rolling_limit);
  }
  // A touching contact's K_N is its parameters' (the pair kernel sets it as the contact begins).
  for (std::size_t k = 0; k < pair_params_.size(); ++k)
    if (pairs_.normal_stiffness[k] != 0.0) pairs_.normal_stiffness[k] = pair_params_[k].kn;
  params_revision_ = mats.revision();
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

StepArrays Solver::step_arrays() {
  ParticleSet& p = particles_;
  StepArrays s{};
  s.pair = {pairs_.a.data(), pairs_.b.data(), p.position.data(), p.velocity.data(), p.angular_velocity.data(),
            p.radius.data(), pair_params_.data(), pairs_.history.data(), pairs_.force.data(), pairs_.torque_a.data(),
            pairs_.torque_b.data(), pairs_.normal_stiffness.data()};
  s.wall = {wall_pairs_.a.data(), wall_pairs_.b.data(), walls_.data(), p.position.data(), p.velocity.data(),
            p.angular_velocity.data(), p.radius.data(), wall_params_.data(), wall_pairs_.history.data(),
            wall_pairs_.force.data(), wall_pairs_.torque_a.data(), wall_pairs_.normal_stiffness.data()};
  s.gather = {adjacency_.b_offset.data(), adjacency_.b_entry.data(), adjacency_.first.data(), wall_first_.data(),
              pairs_.force.data(), pairs_.torque_a.data(), pairs_.torque_b.data(), wall_pairs_.force.data(),
              wall_pairs_.torque_a.data(), wall_pairs_.normal_stiffness.data(), nullptr, nullptr, p.force.data(),
              p.torque.data()};
  s.integrate = {p.position.data(), p.velocity.data(), p.angular_velocity.data(), p.force.data(), p.torque.data(),
                 p.mass.data(), p.inertia.data(), p.radius.data(), p.flags.data(), position_at_build_.data(),
                 settings_.gravity, dt_, settings_.local_damping};
  s.sums = pair_sums_.data();
  s.dt = dt_;
  return s;
}

template <Rolling R>
void Solver::compute_pair_forces() {
  // The contacts of a thread's rows [lo, hi) are the contiguous range first[lo] .. first[hi]
  // (the list is sorted by (a, b)); pair_entries screens them for touching and runs the law
  // on the touching ones, W at a time. Each contact writes only its own slot: race-free, the
  // same for any thread count.
  const Index n = particles_.size();
  const Index nc = pairs_.size();
  const Index* const first = adjacency_.first.data();
  const StepArrays s = step_arrays();
  double max_ratio = 0.0;
  Index touching = 0;
#pragma omp parallel reduction(max : max_ratio) reduction(+ : touching) if (nc > kParallelMinContacts)
  {
#ifdef _OPENMP
    const auto [lo, hi] = balanced_rows(first, n, omp_get_thread_num(), omp_get_num_threads());
#else
    const auto [lo, hi] = balanced_rows(first, n, 0, 1);
#endif
    pair_entries_for<R>(KernelIsa(kernel_isa_), s.pair, first[lo], first[hi], s.dt, max_ratio, touching);
  }
  stats_.max_overlap_ratio = max_ratio;
  stats_.pair_contacts = touching;
}

template <Rolling R, bool Finite>
void Solver::compute_wall_forces() {
  const Index nc = wall_pairs_.size();
  const StepArrays s = step_arrays();
  double max_ratio = stats_.max_overlap_ratio;
  Index touching = 0;
#pragma omp parallel for schedule(static) reduction(max : max_ratio) reduction(+ : touching) if (nc > kParallelMinContacts)
  for (Index c = 0; c < nc; ++c) touching += wall_contact<R, Finite>(s.wall, static_cast<std::size_t>(c), s.dt, max_ratio);
  stats_.max_overlap_ratio = max_ratio;
  stats_.wall_contacts = touching;
  wall_totals();
}

void Solver::wall_totals() {
  // Wall totals, serial in contact order: wall contacts are a surface layer, few beside the
  // pairs. (The particles' share is added per particle when their contacts are summed.)
  for (Wall& w : walls_) {
    w.force.setZero();
    w.contact_stiffness = 0.0;
    w.contact_count = 0;
  }
  for (Index c = 0; c < wall_pairs_.size(); ++c) {
    const auto k = static_cast<std::size_t>(c);
    if (wall_pairs_.normal_stiffness[k] <= 0.0) continue;
    Wall& w = walls_[static_cast<std::size_t>(wall_pairs_.b[k])];
    w.force -= wall_pairs_.force[k];
    w.contact_stiffness += wall_pairs_.normal_stiffness[k];
    ++w.contact_count;
  }
}

void Solver::gather_forces() {
  const Index n = particles_.size();
  const StepArrays s = step_arrays();
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (Index ii = 0; ii < n; ++ii) gather_particle(s.gather, static_cast<std::size_t>(ii));
}

void Solver::compute_contact_forces() {
  if (materials_.revision() != params_revision_) update_contact_parameters();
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

template <bool Gather>
void Solver::integrate_all() {
  const Index n = particles_.size();
  const StepArrays s = step_arrays();
  double max_travel2 = max_travel2_, max_step_ratio = 0.0;
  int bad = 0;
#pragma omp parallel reduction(max : max_travel2, max_step_ratio) reduction(| : bad) if (n > kParallelMin)
  {
#ifdef _OPENMP
    const auto [lo, hi] = particle_share(n, omp_get_thread_num(), omp_get_num_threads());
#else
    const auto [lo, hi] = particle_share(n, 0, 1);
#endif
    StepTotals t;
    t.max_travel2 = max_travel2;
    t.max_step_ratio = max_step_ratio;
    integrate_range_for<Gather>(KernelIsa(kernel_isa_), s, lo, hi, t);
    max_travel2 = t.max_travel2;
    max_step_ratio = t.max_step_ratio;
    bad = t.bad;
  }
  finish_step({max_travel2, max_step_ratio, bad});
}

// The leapfrog of every particle under particles().force / torque (the caller may have added
// forces of its own since compute_forces()).
void Solver::integrate() { integrate_all<false>(); }

void Solver::finish_step(const StepChecks& checks) {
  max_travel2_ = checks.max_travel2;
  time_ += dt_;
  ++steps_;

  if (checks.bad) fail("a particle position or velocity is not finite");
  if (stats_.max_overlap_ratio > settings_.max_overlap_ratio) {
    std::ostringstream s;
    s << "a contact overlap reached " << 100.0 * stats_.max_overlap_ratio << " % of the smaller radius (limit "
      << 100.0 * settings_.max_overlap_ratio << " %)" << largest_overlap_site(particles_, walls_, pairs_, wall_pairs_);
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

template <Rolling R, bool Finite, bool Loads>
void Solver::fused_step(const Vec3* load_force, const Vec3* load_moment) {
  // compute_forces() + integrate() in one pass over the rows (fused_rows): each particle is
  // summed and moved right after its last contact is computed. The same operations in the
  // same order as the separate passes, so the same results for any thread count. With Loads,
  // each resultant takes the particle's load after its contacts, as a caller adding it between
  // the separate passes does.
  if (materials_.revision() != params_revision_) update_contact_parameters();
  const Index n = particles_.size();
  if (pair_sums_.size() != static_cast<std::size_t>(n)) pair_sums_.assign(static_cast<std::size_t>(n), PairSum{});
  const Index* const first = adjacency_.first.data();
  const Index* const reach = adjacency_.b_reach.data();
  StepArrays s = step_arrays();
  s.gather.load_force = load_force;
  s.gather.load_moment = load_moment;
  // Thread u's rows [lo, hi) and the particles [lo, own_from) it leaves for after the barrier.
  const auto share = [&](int u, int nt) {
    const Index lo = fused_boundary(first, reach, n, u, nt), hi = fused_boundary(first, reach, n, u + 1, nt);
    const Index own_from = std::clamp(reach[lo] + 1, lo, hi);
    return std::array<std::size_t, 3>{static_cast<std::size_t>(lo), static_cast<std::size_t>(hi),
                                      static_cast<std::size_t>(own_from)};
  };
  double max_ratio = 0.0, max_travel2 = max_travel2_, max_step_ratio = 0.0;
  Index pair_touching = 0, wall_touching = 0;
  int bad = 0;
#pragma omp parallel reduction(max : max_ratio, max_travel2, max_step_ratio) reduction(+ : pair_touching, wall_touching) \
    reduction(| : bad) if (pairs_.size() > kParallelMinContacts)
  {
#ifdef _OPENMP
    const int t = omp_get_thread_num(), nt = omp_get_num_threads();
#else
    const int t = 0, nt = 1;
#endif
    StepTotals mine;
    const auto [lo, hi, own_from] = share(t, nt);
    fused_rows_for<R, Finite, Loads>(KernelIsa(kernel_isa_), s, lo, hi, own_from, mine);
    if (nt > 1) {
      // The particles every thread left, [lo_u, own_from_u) for u = 1 .. nt − 1 one after the
      // other, shared out evenly: all contacts are computed now.
#pragma omp barrier
      std::size_t total = 0;
      for (int u = 1; u < nt; ++u) {
        const auto r = share(u, nt);
        total += r[2] - r[0];
      }
      const std::size_t from = total * static_cast<std::size_t>(t) / static_cast<std::size_t>(nt);
      const std::size_t to = total * static_cast<std::size_t>(t + 1) / static_cast<std::size_t>(nt);
      std::size_t offset = 0;
      for (int u = 1; u < nt; ++u) {
        const auto r = share(u, nt);
        const std::size_t a = std::max(from, offset), b = std::min(to, offset + (r[2] - r[0]));
        if (a < b)
          integrate_range_for<true, Loads>(KernelIsa(kernel_isa_), s, r[0] + (a - offset), r[0] + (b - offset), mine);
        offset += r[2] - r[0];
      }
    }
    max_ratio = mine.max_ratio;
    pair_touching = mine.pair_touching;
    wall_touching = mine.wall_touching;
    max_travel2 = mine.max_travel2;
    max_step_ratio = mine.max_step_ratio;
    bad = mine.bad;
  }
  stats_.max_overlap_ratio = max_ratio;
  stats_.pair_contacts = pair_touching;
  stats_.wall_contacts = wall_touching;
  wall_totals();
  finish_step({max_travel2, max_step_ratio, bad});
}

template <bool Loads>
void Solver::fused_step_for(const Vec3* load_force, const Vec3* load_moment) {
  if (rolling_) {
    if (finite_walls_) fused_step<Rolling::kOn, true, Loads>(load_force, load_moment);
    else fused_step<Rolling::kOn, false, Loads>(load_force, load_moment);
  } else {
    if (finite_walls_) fused_step<Rolling::kOff, true, Loads>(load_force, load_moment);
    else fused_step<Rolling::kOff, false, Loads>(load_force, load_moment);
  }
}

void Solver::compute_and_integrate() { fused_step_for<false>(nullptr, nullptr); }

void Solver::compute_and_integrate(const ExternalLoads& loads) {
  const auto n = static_cast<std::size_t>(particles_.size());
  FEDEM_VERIFY(loads.force.size() == n && loads.moment.size() == n,
               "Solver::compute_and_integrate: the loads must have one force and one moment per particle");
  fused_step_for<true>(loads.force.data(), loads.moment.data());
}

void Solver::step() {
  begin_step();
  compute_and_integrate();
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
      << " s) or a contact stiffness (E) too low for the applied load; with the step well inside its bound, "
         "also a sphere trapped by the geometry (a moving wall or a wall's rim pressing it into locked neighbours)";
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
