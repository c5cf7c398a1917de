#include "fedem/de/solver.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <sstream>
#include <utility>

#include "fedem/core/error.hpp"
#include "fedem/core/lanes.hpp"
#include "fedem/core/parallel.hpp"
#include "fedem/de/contact_law_lanes.hpp"

// x86-64 with GCC or Clang: the pair kernel also has an AVX2 form, picked at run time.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__AVX2__)
#define FEDEM_PAIR_AVX2 1
#else
#define FEDEM_PAIR_AVX2 0
#endif
// The kernels' packs are passed only to always-inlined functions (lanes.hpp): none crosses a
// call boundary, so GCC's note that 32-byte packs change the calling convention without AVX
// does not apply (it is raised where templates are instantiated, at the end of the file).
#pragma GCC diagnostic ignored "-Wpsabi"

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

/// Contacts the particle-pair kernel runs side by side (lanes of contact_law_lanes).
#ifndef FEDEM_PAIR_LANES
#define FEDEM_PAIR_LANES 2
#endif
constexpr int kPairLanes = FEDEM_PAIR_LANES;

/// Packs of base[idx[l]] (or of its member `field`), one lane per index, built in registers.
template <class D, class T, std::size_t... L>
[[gnu::always_inline]] inline D gather(const T* base, const std::size_t* idx, std::index_sequence<L...>) {
  return D{base[idx[L]]...};
}
template <class D, class S, class T, std::size_t... L>
[[gnu::always_inline]] inline D gather(const S* base, T S::*field, const std::size_t* idx, std::index_sequence<L...>) {
  return D{(base[idx[L]].*field)...};
}
template <class D, std::size_t... L>
[[gnu::always_inline]] inline lanes::V3<D> gather3(const Vec3* base, const std::size_t* idx, std::index_sequence<L...>) {
  return {D{base[idx[L]].x()...}, D{base[idx[L]].y()...}, D{base[idx[L]].z()...}};
}
template <class D, class S, std::size_t... L>
[[gnu::always_inline]] inline lanes::V3<D> gather3(const S* base, Vec3 S::*field, const std::size_t* idx,
                                                   std::index_sequence<L...>) {
  return {D{(base[idx[L]].*field).x()...}, D{(base[idx[L]].*field).y()...}, D{(base[idx[L]].*field).z()...}};
}

/// What the pair kernel reads and writes (the solver's arrays).
struct PairArrays {
  const Index* a;
  const Index* b;
  const Vec3* position;
  const Vec3* velocity;
  const Vec3* spin;
  const double* radius;
  const ContactParameters* params;
  ContactHistory* history;
  Vec3* force;
  Vec3* torque_a;
  Vec3* torque_b;
  double* stiffness;
};

/// The pair contacts k[0..W) (touching), one per lane: geometry, law, outputs. Lane for lane the
/// operations of the scalar form (contact point at the middle of the overlap, arms from the
/// centres, moment of the force about each centre), so results are bitwise the scalar ones.
/// All inputs are gathered before any output is written, so a lane may repeat another's contact.
template <Rolling R, int W>
[[gnu::always_inline]] inline void pair_contacts_lanes(const PairArrays& s, const Index* k, double dt_scalar,
                                                       typename lanes::Pack<W>::D& max_ratio) {
  using D = typename lanes::Pack<W>::D;
  using lanes::V3;
  constexpr auto lane = std::make_index_sequence<W>{};
  std::size_t c[W], i[W], j[W];
  for (int l = 0; l < W; ++l) {
    c[l] = static_cast<std::size_t>(k[l]);
    i[l] = static_cast<std::size_t>(s.a[c[l]]);
    j[l] = static_cast<std::size_t>(s.b[c[l]]);
  }
  const V3<D> xi = gather3<D>(s.position, i, lane), xj = gather3<D>(s.position, j, lane);
  const V3<D> vi = gather3<D>(s.velocity, i, lane), vj = gather3<D>(s.velocity, j, lane);
  const V3<D> wa = gather3<D>(s.spin, i, lane), wb = gather3<D>(s.spin, j, lane);
  const D ri = gather<D>(s.radius, i, lane), rj = gather<D>(s.radius, j, lane);
  const ContactParametersLanes<D> cp{gather<D>(s.params, &ContactParameters::kn, c, lane),
                                     gather<D>(s.params, &ContactParameters::kt, c, lane),
                                     gather<D>(s.params, &ContactParameters::friction, c, lane),
                                     gather<D>(s.params, &ContactParameters::kr, c, lane),
                                     gather<D>(s.params, &ContactParameters::rolling_limit, c, lane)};
  ContactHistoryLanes<D> h;
  h.shear_force = gather3<D>(s.history, &ContactHistory::shear_force, c, lane);
  if constexpr (R == Rolling::kOn) h.rolling_angle = gather3<D>(s.history, &ContactHistory::rolling_angle, c, lane);
  h.normal = gather3<D>(s.history, &ContactHistory::normal, c, lane);
  const D dt = D{} + dt_scalar;
  const V3<D> d = xi - xj;
  const D dist2 = lanes::squared_norm(d);
  const D reach = ri + rj;
  // dist > 0: coincident centres would give overlap = r_i + r_j, far past the instability
  // threshold; the guard keeps that case finite so it reports instead of making NaNs.
  const D root = lanes::sqrt(dist2);
  const D inv_dist = 1.0 / lanes::select(root < 1e-300, D{} + 1e-300, root);  // std::max(root, 1e-300)
  const D dist = dist2 * inv_dist;
  ContactGeometryLanes<D> g;
  g.normal = inv_dist * d;  // from B (j) to A (i)
  g.overlap = reach - dist;
  const V3<D> arm_a = (-(ri - 0.5 * g.overlap)) * g.normal;  // contact point − x_A
  const V3<D> arm_b = (rj - 0.5 * g.overlap) * g.normal;     // contact point − x_B
  g.relative_velocity = (vi + lanes::cross(wa, arm_a)) - (vj + lanes::cross(wb, arm_b));
  g.relative_spin = wa - wb;
  g.mean_spin_normal = 0.5 * lanes::dot(wa + wb, g.normal);
  V3<D> f, m;
  contact_law_lanes<R>(g, cp, h, dt, f, m);
  const V3<D> ta = lanes::cross(arm_a, f) + m;
  const V3<D> tb = lanes::cross(arm_b, -f) - m;
  const D ratio = g.overlap / lanes::select(rj < ri, rj, ri);  // overlap / std::min(ri, rj)
  max_ratio = lanes::select(max_ratio < ratio, ratio, max_ratio);  // std::max(max_ratio, ratio)
  const auto store = [](Vec3& x, int l, const V3<D>& v) { x = Vec3(v.x[l], v.y[l], v.z[l]); };
  for (int l = 0; l < W; ++l) {
    ContactHistory& hc = s.history[c[l]];
    store(hc.shear_force, l, h.shear_force);
    if constexpr (R == Rolling::kOn) store(hc.rolling_angle, l, h.rolling_angle);
    store(hc.normal, l, h.normal);
    store(s.force[c[l]], l, f);
    store(s.torque_a[c[l]], l, ta);
    store(s.torque_b[c[l]], l, tb);
    s.stiffness[c[l]] = cp.kn[l];
  }
}

/// The touching pair contacts active[0..m), W at a time (a short last group repeats its last
/// contact); max_ratio takes the largest overlap / min(r_A, r_B).
template <Rolling R, int W>
[[gnu::always_inline]] inline void pair_chunk(const PairArrays& s, const Index* active, Index m, double dt,
                                              double& max_ratio) {
  typename lanes::Pack<W>::D ratio{};
  for (Index q = 0; q < m; q += W) {
    Index k[W];
    for (int l = 0; l < W; ++l) k[l] = active[std::min(q + l, m - 1)];
    pair_contacts_lanes<R, W>(s, k, dt, ratio);
  }
  for (int l = 0; l < W; ++l) max_ratio = std::max(max_ratio, ratio[l]);
}

/// The chunk with the build's instructions: two lanes (SSE2, the portable x86-64 build), four
/// when the build targets AVX.
template <Rolling R>
void pair_chunk_portable(const PairArrays& s, const Index* active, Index m, double dt, double& max_ratio) {
#if defined(__AVX__)
  pair_chunk<R, 4>(s, active, m, dt, max_ratio);
#else
  pair_chunk<R, 2>(s, active, m, dt, max_ratio);
#endif
}

#if FEDEM_PAIR_AVX2
/// The same chunk with AVX2 instructions, four lanes, chosen at run time on CPUs that have them.
/// Bitwise the portable result: the same IEEE operations lane by lane, and no FMA (the target
/// is "avx2" alone, which does not enable FMA contraction).
template <Rolling R>
__attribute__((target("avx2"))) void pair_chunk_avx2(const PairArrays& s, const Index* active, Index m, double dt,
                                                     double& max_ratio) {
  pair_chunk<R, 4>(s, active, m, dt, max_ratio);
}
#endif

}  // namespace

Solver::Solver(SolverSettings settings) : settings_(std::move(settings)) {
#if FEDEM_PAIR_AVX2
  wide_lanes_ = __builtin_cpu_supports("avx2");
#endif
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

template <Rolling R>
void Solver::compute_pair_forces() {
  // The contacts of a thread's rows [lo, hi) are the contiguous range first[lo] .. first[hi]
  // (the list is sorted by (a, b)). They are taken in chunks: a first pass finds the touching
  // ones (and clears the history of those that stopped touching), a second runs the law on
  // those only, so the law's loop has no data-dependent branch on contact state. Each contact
  // writes only its own slot: race-free, the same for any thread count.
  const Index n = particles_.size();
  const Index nc = pairs_.size();
  const ParticleSet& p = particles_;
  const Index* const first = adjacency_.first.data();
  const Index* const pair_a = pairs_.a.data();
  const Index* const pair_b = pairs_.b.data();
  const Vec3* const position = p.position.data();
  const double* const radius = p.radius.data();
  ContactHistory* const history = pairs_.history.data();
  Vec3* const force = pairs_.force.data();
  Vec3* const torque_a = pairs_.torque_a.data();
  Vec3* const torque_b = pairs_.torque_b.data();
  double* const stiffness = pairs_.normal_stiffness.data();
  const PairArrays arrays{pair_a, pair_b, position, p.velocity.data(), p.angular_velocity.data(), radius,
                          pair_params_.data(), history, force, torque_a, torque_b, stiffness};
  const double dt = dt_;
#if FEDEM_PAIR_AVX2
  const auto chunk = wide_lanes_ ? &pair_chunk_avx2<R> : &pair_chunk_portable<R>;
#else
  const auto chunk = &pair_chunk_portable<R>;
#endif
  double max_ratio = 0.0;
  Index touching = 0;
#pragma omp parallel reduction(max : max_ratio) reduction(+ : touching) if (nc > kParallelMinContacts)
  {
#ifdef _OPENMP
    const auto [lo, hi] = balanced_rows(first, n, omp_get_thread_num(), omp_get_num_threads());
#else
    const auto [lo, hi] = balanced_rows(first, n, 0, 1);
#endif
    constexpr Index kChunk = 256;
    Index active[kChunk], ended[kChunk];
    for (Index c0 = first[lo]; c0 < first[hi]; c0 += kChunk) {
      const Index c1 = std::min(c0 + kChunk, first[hi]);
      Index m = 0, e = 0;
      for (Index c = c0; c < c1; ++c) {
        const auto k = static_cast<std::size_t>(c);
        const auto i = static_cast<std::size_t>(pair_a[k]), j = static_cast<std::size_t>(pair_b[k]);
        const double reach = radius[i] + radius[j];
        const int touch = !((position[i] - position[j]).squaredNorm() >= reach * reach);
        active[m] = c;
        m += touch;
        ended[e] = c;
        e += (1 - touch) & static_cast<int>(stiffness[k] != 0.0);
      }
      // Not touching any more: the contact ends and forgets its history (the outputs of one
      // that ended earlier are already zero).
      for (Index q = 0; q < e; ++q) {
        const auto k = static_cast<std::size_t>(ended[q]);
        history[k] = ContactHistory{};
        force[k].setZero();
        torque_a[k].setZero();
        torque_b[k].setZero();
        stiffness[k] = 0.0;
      }
      touching += m;
      if (m > 0) chunk(arrays, active, m, dt, max_ratio);
    }
  }
  stats_.max_overlap_ratio = max_ratio;
  stats_.pair_contacts = touching;
}

template <Rolling R, bool Finite>
void Solver::compute_wall_forces() {
  const Index nc = wall_pairs_.size();
  const ParticleSet& p = particles_;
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
    const ContactParameters& cp = wall_params_[k];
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
