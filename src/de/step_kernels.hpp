#pragma once
/// The DE step's kernels (private to src/de): the particle-pair contacts on packs of contacts
/// (contact_law_lanes.hpp), wall contacts, the per-particle sum of contact forces and the
/// Cundall-damped leapfrog on packs of particles, and a thread's share of a fused step. Every
/// lane performs the scalar operations in the scalar order, so results are bitwise those of
/// the one-at-a-time forms and independent of the lane count and the thread count.
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>
#include <utility>

#include "fedem/core/lanes.hpp"
#include "fedem/core/types.hpp"
#include "fedem/de/contact_law.hpp"
#include "fedem/de/contact_law_lanes.hpp"
#include "fedem/de/particles.hpp"
#include "fedem/de/solver.hpp"
#include "fedem/de/wall.hpp"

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

namespace fedem::de::detail {
/// Lanes of the kernels built with the build's own instructions: 2 (SSE2, the portable x86-64
/// build), 4 when the build targets AVX.
#if defined(__AVX__)
constexpr int kPortableLanes = 4;
#else
constexpr int kPortableLanes = 2;
#endif
}  // namespace fedem::de::detail

namespace fedem::de::detail {

/// Packs of base[idx[l]] (or of its member `field`), one lane per index, built in registers.
template <class D, class T, std::size_t... L>
[[gnu::always_inline]] inline D gather(const T* base, const std::size_t* idx, std::index_sequence<L...>) {
  return D{base[idx[L]]...};
}
template <class D, class S, class T, std::size_t... L>
[[gnu::always_inline]] inline D gather(const S* base, T S::*field, const std::size_t* idx, std::index_sequence<L...>) {
  return D{(base[idx[L]].*field)...};
}
/// The 3-vectors at p[0..W) (three consecutive doubles each, as Vec3 stores them) as a pack
/// of 3-vectors: each (x, y) pair is loaded whole and the pairs are transposed, z is loaded
/// lane by lane. Data movement only: the values are those of the lane-by-lane loads.
template <class D>
[[gnu::always_inline]] inline lanes::V3<D> load3(const double* const* p) {
  constexpr int W = sizeof(D) / sizeof(double);
  using D2 = typename lanes::Pack<2>::D;
  const auto pair = [](const double* q) {
    D2 r;
    std::memcpy(&r, q, sizeof r);
    return r;
  };
  if constexpr (W == 4) {
    const D lo = __builtin_shufflevector(pair(p[0]), pair(p[2]), 0, 1, 2, 3);  // x0 y0 x2 y2
    const D hi = __builtin_shufflevector(pair(p[1]), pair(p[3]), 0, 1, 2, 3);  // x1 y1 x3 y3
    return {__builtin_shufflevector(lo, hi, 0, 4, 2, 6), __builtin_shufflevector(lo, hi, 1, 5, 3, 7),
            D{p[0][2], p[1][2], p[2][2], p[3][2]}};
  } else if constexpr (W == 8) {
    // Two halves of four, joined.
    using D4 = typename lanes::Pack<4>::D;
    const lanes::V3<D4> lo = load3<D4>(p), hi = load3<D4>(p + 4);
    return {__builtin_shufflevector(lo.x, hi.x, 0, 1, 2, 3, 4, 5, 6, 7),
            __builtin_shufflevector(lo.y, hi.y, 0, 1, 2, 3, 4, 5, 6, 7),
            __builtin_shufflevector(lo.z, hi.z, 0, 1, 2, 3, 4, 5, 6, 7)};
  } else if constexpr (W == 2) {
    const D2 a = pair(p[0]), b = pair(p[1]);
    return {__builtin_shufflevector(a, b, 0, 2), __builtin_shufflevector(a, b, 1, 3), D{p[0][2], p[1][2]}};
  } else {
    lanes::V3<D> r;
    for (int l = 0; l < W; ++l) {
      r.x[l] = p[l][0];
      r.y[l] = p[l][1];
      r.z[l] = p[l][2];
    }
    return r;
  }
}

/// Lane l of v into the three doubles at p[l], l = 0..W (the transpose of load3). Lanes that
/// share an address must hold the same vector.
template <class D>
[[gnu::always_inline]] inline void store3(double* const* p, const lanes::V3<D>& v) {
  constexpr int W = sizeof(D) / sizeof(double);
  using D2 = typename lanes::Pack<2>::D;
  const auto put = [](double* q, const D2& r) { std::memcpy(q, &r, sizeof r); };
  if constexpr (W == 8) {
    // Two halves of four.
    using D4 = typename lanes::Pack<4>::D;
    store3<D4>(p, {__builtin_shufflevector(v.x, v.x, 0, 1, 2, 3), __builtin_shufflevector(v.y, v.y, 0, 1, 2, 3),
                   __builtin_shufflevector(v.z, v.z, 0, 1, 2, 3)});
    store3<D4>(p + 4, {__builtin_shufflevector(v.x, v.x, 4, 5, 6, 7), __builtin_shufflevector(v.y, v.y, 4, 5, 6, 7),
                       __builtin_shufflevector(v.z, v.z, 4, 5, 6, 7)});
    return;
  } else if constexpr (W == 4) {
    const D lo = __builtin_shufflevector(v.x, v.y, 0, 4, 2, 6);  // x0 y0 x2 y2
    const D hi = __builtin_shufflevector(v.x, v.y, 1, 5, 3, 7);  // x1 y1 x3 y3
    put(p[0], __builtin_shufflevector(lo, lo, 0, 1));
    put(p[1], __builtin_shufflevector(hi, hi, 0, 1));
    put(p[2], __builtin_shufflevector(lo, lo, 2, 3));
    put(p[3], __builtin_shufflevector(hi, hi, 2, 3));
  } else if constexpr (W == 2) {
    put(p[0], __builtin_shufflevector(v.x, v.y, 0, 2));
    put(p[1], __builtin_shufflevector(v.x, v.y, 1, 3));
  } else {
    for (int l = 0; l < W; ++l) {
      p[l][0] = v.x[l];
      p[l][1] = v.y[l];
    }
  }
  for (int l = 0; l < W; ++l) p[l][2] = v.z[l];
}

/// base[idx[l]] (or its member `field`) for l = 0..W as a pack of 3-vectors, and back.
template <class D, std::size_t... L>
[[gnu::always_inline]] inline lanes::V3<D> gather3(const Vec3* base, const std::size_t* idx, std::index_sequence<L...>) {
  const double* const p[] = {base[idx[L]].data()...};
  return load3<D>(p);
}
template <class D, class S, std::size_t... L>
[[gnu::always_inline]] inline lanes::V3<D> gather3(const S* base, Vec3 S::*field, const std::size_t* idx,
                                                   std::index_sequence<L...>) {
  const double* const p[] = {(base[idx[L]].*field).data()...};
  return load3<D>(p);
}
template <class D, std::size_t... L>
[[gnu::always_inline]] inline void scatter3(Vec3* base, const std::size_t* idx, const lanes::V3<D>& v,
                                            std::index_sequence<L...>) {
  double* const p[] = {base[idx[L]].data()...};
  store3<D>(p, v);
}
template <class D, class S, std::size_t... L>
[[gnu::always_inline]] inline void scatter3(S* base, Vec3 S::*field, const std::size_t* idx, const lanes::V3<D>& v,
                                            std::index_sequence<L...>) {
  double* const p[] = {(base[idx[L]].*field).data()...};
  store3<D>(p, v);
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

/// Contacts per block of the pair kernel's touching screen.
constexpr Index kPairBlock = 256;

/// What the screen of a block found for its touching contacts, slot q for active[q] (a
/// structure of arrays, so that the law loads W slots whole): the branch vector x_A − x_B [m],
/// its squared length, the radii. The slots past the last are copies of it (the short last
/// group of the law repeats its last contact).
struct PairScreen {
  static constexpr int kPad = 8;  // the widest pack
  double dx[kPairBlock + kPad], dy[kPairBlock + kPad], dz[kPairBlock + kPad], dist2[kPairBlock + kPad];
  double ri[kPairBlock + kPad], rj[kPairBlock + kPad];
};

/// The W doubles at p as a pack.
template <class D>
[[gnu::always_inline]] inline D load_pack(const double* p) {
  D r;
  std::memcpy(&r, p, sizeof r);
  return r;
}

/// The pair contacts k[0..W) (touching), one per lane, whose screen results are the slots
/// q .. q + W of `screen`: geometry, law, outputs. Lane for lane the operations of the scalar
/// form (contact point at the middle of the overlap, arms from the centres, moment of the
/// force about each centre), so results are bitwise the scalar ones. All inputs are gathered
/// before any output is written, so a lane may repeat another's contact.
template <Rolling R, int W>
[[gnu::always_inline]] inline void pair_contacts_lanes(const PairArrays& s, const Index* k, const PairScreen& screen,
                                                       Index q, double dt_scalar, typename lanes::Pack<W>::D& max_ratio) {
  using D = typename lanes::Pack<W>::D;
  using lanes::V3;
  constexpr auto lane = std::make_index_sequence<W>{};
  std::size_t c[W], i[W], j[W];
  for (int l = 0; l < W; ++l) {
    c[l] = static_cast<std::size_t>(k[l]);
    i[l] = static_cast<std::size_t>(s.a[c[l]]);
    j[l] = static_cast<std::size_t>(s.b[c[l]]);
  }
  const auto slot = static_cast<std::size_t>(q);
  const V3<D> vi = gather3<D>(s.velocity, i, lane), vj = gather3<D>(s.velocity, j, lane);
  const V3<D> wa = gather3<D>(s.spin, i, lane), wb = gather3<D>(s.spin, j, lane);
  const D ri = load_pack<D>(screen.ri + slot), rj = load_pack<D>(screen.rj + slot);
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
  const V3<D> d{load_pack<D>(screen.dx + slot), load_pack<D>(screen.dy + slot), load_pack<D>(screen.dz + slot)};
  const D dist2 = load_pack<D>(screen.dist2 + slot);  // lanes::squared_norm(d), from the screen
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
  scatter3<D>(s.history, &ContactHistory::shear_force, c, h.shear_force, lane);
  if constexpr (R == Rolling::kOn) scatter3<D>(s.history, &ContactHistory::rolling_angle, c, h.rolling_angle, lane);
  scatter3<D>(s.history, &ContactHistory::normal, c, h.normal, lane);
  scatter3<D>(s.force, c, f, lane);
  scatter3<D>(s.torque_a, c, ta, lane);
  scatter3<D>(s.torque_b, c, tb, lane);
}

/// The touching pair contacts active[0..m), W at a time (a short last group repeats its last
/// contact); max_ratio takes the largest overlap / min(r_A, r_B).
template <Rolling R, int W>
[[gnu::always_inline]] inline void pair_chunk(const PairArrays& s, const Index* active, const PairScreen& screen,
                                              Index m, double dt, double& max_ratio) {
  typename lanes::Pack<W>::D ratio{};
  for (Index q = 0; q < m; q += W) {
    Index k[W];
    for (int l = 0; l < W; ++l) k[l] = active[std::min(q + l, m - 1)];
    pair_contacts_lanes<R, W>(s, k, screen, q, dt, ratio);
  }
  for (int l = 0; l < W; ++l) max_ratio = std::max(max_ratio, ratio[l]);
}

/// What the integration reads and writes (the solver's arrays and settings).
struct IntegrateArrays {
  Vec3* position;
  Vec3* velocity;
  Vec3* spin;
  const Vec3* force;   // resultant contact force [N]
  const Vec3* torque;  // resultant contact moment [N m]
  const double* mass;
  const double* inertia;
  const double* radius;
  const std::uint8_t* flags;
  const Vec3* position_at_build;
  Vec3 gravity;
  double dt, lambda;
};

/// Reductions of the integration, one per lane.
template <int W>
struct StepChecksLanes {
  typename lanes::Pack<W>::D max_travel2, max_step_ratio;
  typename lanes::Pack<W>::M bad;
};

/// sign(x) per lane: 1, −1 or 0, as sign().
template <class D>
[[gnu::always_inline]] inline D sign_lanes(const D& x) {
  return lanes::select(x > 0.0, D{} + 1.0, lanes::select(x < 0.0, D{} - 1.0, D{}));
}

/// Cundall local damping per component, F_i − λ |F_i| sign(v_i) (DESIGN appendix), as damp().
template <class D>
[[gnu::always_inline]] inline lanes::V3<D> damp_lanes(const lanes::V3<D>& f, const lanes::V3<D>& v, double lambda) {
  return {f.x - lambda * lanes::abs(f.x) * sign_lanes(v.x), f.y - lambda * lanes::abs(f.y) * sign_lanes(v.y),
          f.z - lambda * lanes::abs(f.z) * sign_lanes(v.z)};
}

/// 1 in the lanes of fixed particles, 0 in the others.
template <class D, std::size_t... L>
[[gnu::always_inline]] inline D fixed_lanes(const std::uint8_t* flags, const std::size_t* idx, std::index_sequence<L...>) {
  return D{((flags[idx[L]] & kFixed) ? 1.0 : 0.0)...};
}

/// Cundall-damped leapfrog of particles idx[0..W) (one per lane) under their resultant
/// contact force and moment (gravity added here); a fixed particle moves with its prescribed
/// velocity. Lane for lane the scalar update's operations, so results are bitwise the same.
template <int W>
[[gnu::always_inline]] inline void integrate_lanes(const IntegrateArrays& s, const std::size_t* idx,
                                                   StepChecksLanes<W>& checks) {
  using D = typename lanes::Pack<W>::D;
  using lanes::V3;
  constexpr auto lane = std::make_index_sequence<W>{};
  const V3<D> x = gather3<D>(s.position, idx, lane), v = gather3<D>(s.velocity, idx, lane);
  const V3<D> w = gather3<D>(s.spin, idx, lane);
  const V3<D> f_contact = gather3<D>(s.force, idx, lane), t = gather3<D>(s.torque, idx, lane);
  const D m = gather<D>(s.mass, idx, lane), inertia = gather<D>(s.inertia, idx, lane);
  const auto fixed = fixed_lanes<D>(s.flags, idx, lane) != 0.0;
  const double dt = s.dt;
  const D inv_m = 1.0 / m;
  const D inv_i = 1.0 / inertia;
  const V3<D> f = f_contact + V3<D>{m * s.gravity.x(), m * s.gravity.y(), m * s.gravity.z()};
  const V3<D> v_mid = v + ((0.5 * dt) * inv_m) * f;
  const V3<D> v_free = v + (dt * inv_m) * damp_lanes(f, v_mid, s.lambda);
  const V3<D> w_mid = w + ((0.5 * dt) * inv_i) * t;
  const V3<D> w_free = w + (dt * inv_i) * damp_lanes(t, w_mid, s.lambda);
  const V3<D> v_new = lanes::select(fixed, v, v_free);
  const V3<D> w_new = lanes::select(fixed, w, w_free);
  const V3<D> x_new = x + (D{} + dt) * v_new;
  scatter3<D>(s.position, idx, x_new, lane);
  scatter3<D>(s.velocity, idx, v_new, lane);
  scatter3<D>(s.spin, idx, w_new, lane);
  const D v2 = lanes::squared_norm(v_new);
  const D state = (v2 + lanes::squared_norm(x_new)) + lanes::squared_norm(w_new);
  checks.bad |= ~(lanes::abs(state) <= std::numeric_limits<double>::max());  // not finite
  const D ratio = lanes::sqrt(v2) * dt / gather<D>(s.radius, idx, lane);
  checks.max_step_ratio = lanes::select(checks.max_step_ratio < ratio, ratio, checks.max_step_ratio);
  const D travel2 = lanes::squared_norm(x_new - gather3<D>(s.position_at_build, idx, lane));
  checks.max_travel2 = lanes::select(checks.max_travel2 < travel2, travel2, checks.max_travel2);
}

/// What the wall-contact kernel reads and writes.
struct WallArrays {
  const Index* a;  // particle
  const Index* b;  // wall
  const Wall* walls;
  const Vec3* position;
  const Vec3* velocity;
  const Vec3* spin;
  const double* radius;
  const ContactParameters* params;
  ContactHistory* history;
  Vec3* force;
  Vec3* torque_a;
  double* stiffness;
};

/// Wall contact k: geometry, law, outputs (cleared when it does not touch). Returns 1 if it
/// touches; max_ratio takes its overlap / r.
template <Rolling R, bool Finite>
[[gnu::always_inline]] inline int wall_contact(const WallArrays& s, std::size_t k, double dt, double& max_ratio) {
  const auto i = static_cast<std::size_t>(s.a[k]);
  const Wall& w = s.walls[static_cast<std::size_t>(s.b[k])];
  const double r = s.radius[i];
  const double dw = w.distance(s.position[i]);
  Vec3 n = w.normal;
  double overlap = r - dw;
  if constexpr (Finite) {
    // Finite wall: contact with the nearest point of its rectangle (the face, or its rim when
    // the centre projects outside) or of its block; a centre behind a plate does not touch
    // (wall.hpp).
    if (w.finite()) {
      const Vec3 g = w.from_nearest_point(s.position[i]);
      const double gn = g.norm();
      overlap = w.reachable(dw, gn) ? r - gn : 0.0;
      if (overlap > 0.0) n = g / gn;
    }
  }
  if (overlap <= 0.0) {
    if (s.stiffness[k] != 0.0) {
      s.history[k] = ContactHistory{};
      s.force[k].setZero();
      s.torque_a[k].setZero();
      s.stiffness[k] = 0.0;
    }
    return 0;
  }
  const Vec3 arm_a = -(r - 0.5 * overlap) * n;
  const Vec3& wa = s.spin[i];
  ContactGeometry g;
  g.normal = n;
  g.overlap = overlap;
  g.relative_velocity = s.velocity[i] + wa.cross(arm_a) - w.velocity;
  g.relative_spin = wa;
  g.mean_spin_normal = 0.5 * wa.dot(n);
  g.mean_radius = r;  // the wall takes the particle's radius (see Wall)
  const ContactParameters& cp = s.params[k];
  const ContactResponse out = contact_law<R>(g, cp, s.history[k], dt);
  s.force[k] = out.force;
  s.torque_a[k] = arm_a.cross(out.force) + out.moment;
  s.stiffness[k] = cp.kn;
  max_ratio = std::max(max_ratio, overlap / r);
  return 1;
}

/// The touching contacts of particles with infinite walls k[0..W), one per lane: the
/// operations of wall_contact<R, false> lane for lane, so results are bitwise the same. All
/// inputs are gathered before any output is written, so a lane may repeat another's contact.
template <Rolling R, int W>
[[gnu::always_inline]] inline void wall_contacts_lanes(const WallArrays& s, const Index* k, double dt_scalar,
                                                       typename lanes::Pack<W>::D& max_ratio) {
  using D = typename lanes::Pack<W>::D;
  using lanes::V3;
  constexpr auto lane = std::make_index_sequence<W>{};
  std::size_t c[W], i[W], w[W];
  for (int l = 0; l < W; ++l) {
    c[l] = static_cast<std::size_t>(k[l]);
    i[l] = static_cast<std::size_t>(s.a[c[l]]);
    w[l] = static_cast<std::size_t>(s.b[c[l]]);
  }
  const V3<D> x = gather3<D>(s.position, i, lane), v = gather3<D>(s.velocity, i, lane);
  const V3<D> wa = gather3<D>(s.spin, i, lane);
  const D r = gather<D>(s.radius, i, lane);
  const V3<D> n = gather3<D>(s.walls, &Wall::normal, w, lane);
  const V3<D> point = gather3<D>(s.walls, &Wall::point, w, lane);
  const V3<D> wall_velocity = gather3<D>(s.walls, &Wall::velocity, w, lane);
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
  ContactGeometryLanes<D> g;
  g.normal = n;
  g.overlap = r - lanes::dot(x - point, n);  // r − Wall::distance(x)
  const V3<D> arm_a = (-(r - 0.5 * g.overlap)) * n;  // contact point − x
  g.relative_velocity = (v + lanes::cross(wa, arm_a)) - wall_velocity;
  g.relative_spin = wa;
  g.mean_spin_normal = 0.5 * lanes::dot(wa, n);
  V3<D> f, m;
  contact_law_lanes<R>(g, cp, h, dt, f, m);
  const V3<D> ta = lanes::cross(arm_a, f) + m;
  const D ratio = g.overlap / r;
  max_ratio = lanes::select(max_ratio < ratio, ratio, max_ratio);  // std::max(max_ratio, ratio)
  scatter3<D>(s.history, &ContactHistory::shear_force, c, h.shear_force, lane);
  if constexpr (R == Rolling::kOn) scatter3<D>(s.history, &ContactHistory::rolling_angle, c, h.rolling_angle, lane);
  scatter3<D>(s.history, &ContactHistory::normal, c, h.normal, lane);
  scatter3<D>(s.force, c, f, lane);
  scatter3<D>(s.torque_a, c, ta, lane);
  for (int l = 0; l < W; ++l) s.stiffness[c[l]] = cp.kn[l];
}

/// Contacts [c0, c1) of the wall list, all with infinite walls: screened for touching as
/// wall_contact does, the ones that stopped touching cleared, the touching ones run W at a
/// time. Returns how many touch.
template <Rolling R, int W>
[[gnu::always_inline]] inline Index wall_entries(const WallArrays& s, Index c0, Index c1, double dt, double& max_ratio) {
  constexpr Index kBlock = 256;
  Index active[kBlock], ended[kBlock];
  Index touching = 0;
  typename lanes::Pack<W>::D ratio{};
  for (Index b0 = c0; b0 < c1; b0 += kBlock) {
    const Index b1 = std::min(b0 + kBlock, c1);
    Index m = 0, e = 0;
    for (Index c = b0; c < b1; ++c) {
      const auto k = static_cast<std::size_t>(c);
      const auto i = static_cast<std::size_t>(s.a[k]);
      const double overlap = s.radius[i] - s.walls[static_cast<std::size_t>(s.b[k])].distance(s.position[i]);
      const int touch = !(overlap <= 0.0);
      active[m] = c;
      m += touch;
      ended[e] = c;
      e += (1 - touch) & static_cast<int>(s.stiffness[k] != 0.0);
    }
    for (Index q = 0; q < e; ++q) {
      const auto k = static_cast<std::size_t>(ended[q]);
      s.history[k] = ContactHistory{};
      s.force[k].setZero();
      s.torque_a[k].setZero();
      s.stiffness[k] = 0.0;
    }
    touching += m;
    for (Index q = 0; q < m; q += W) {
      Index k[W];
      for (int l = 0; l < W; ++l) k[l] = active[std::min(q + l, m - 1)];
      wall_contacts_lanes<R, W>(s, k, dt, ratio);
    }
  }
  for (int l = 0; l < W; ++l) max_ratio = std::max(max_ratio, ratio[l]);
  return touching;
}

/// What the per-particle sum of contact forces reads and writes.
struct GatherArrays {
  const Index* b_offset;  // contacts where i is B: b_entry[b_offset[i] .. b_offset[i + 1])
  const Index* b_entry;
  const Index* first;       // i's row as A
  const Index* wall_first;  // i's wall contacts
  const Vec3* pair_force;
  const Vec3* torque_a;
  const Vec3* torque_b;
  const Vec3* wall_force;
  const Vec3* wall_torque;
  const double* wall_stiffness;
  // A step with external loads (Loads = true below): per particle, added after the contacts.
  const Vec3* load_force;   // [N]
  const Vec3* load_moment;  // [N m]
  Vec3* force;   // out: resultant contact force [N] (with the load, if any)
  Vec3* torque;  // out: resultant contact moment [N m]
};

/// Adds particle i's touching wall contacts, in contact order, to f and t.
[[gnu::always_inline]] inline void add_wall_contacts(const GatherArrays& s, std::size_t i, Vec3& f, Vec3& t) {
  for (Index c = s.wall_first[i]; c < s.wall_first[i + 1]; ++c) {
    const auto k = static_cast<std::size_t>(c);
    if (s.wall_stiffness[k] <= 0.0) continue;
    f += s.wall_force[k];
    t += s.wall_torque[k];
  }
}

/// Adds particle i's external load to f and t (after its contacts: (pairs + walls) + load, as a
/// caller adding it to the resultant between compute_forces() and integrate() does).
[[gnu::always_inline]] inline void add_load(const GatherArrays& s, std::size_t i, Vec3& f, Vec3& t) {
  f += s.load_force[i];
  t += s.load_moment[i];
}

/// Particle i's resultant, its contacts summed in contact order (race-free, deterministic):
/// first those where it is B (they precede its own row in the (a, b)-sorted list), then its
/// row as A, then its wall contacts; with Loads, then its external load.
template <bool Loads = false>
[[gnu::always_inline]] inline void gather_particle(const GatherArrays& s, std::size_t i) {
  Vec3 f = Vec3::Zero(), t = Vec3::Zero();
  for (Index e = s.b_offset[i]; e < s.b_offset[i + 1]; ++e) {
    const auto c = static_cast<std::size_t>(s.b_entry[e]);
    f -= s.pair_force[c];
    t += s.torque_b[c];
  }
  for (Index c = s.first[i]; c < s.first[i + 1]; ++c) {
    const auto k = static_cast<std::size_t>(c);
    f += s.pair_force[k];
    t += s.torque_a[k];
  }
  add_wall_contacts(s, i, f, t);
  if constexpr (Loads) add_load(s, i, f, t);
  s.force[i] = f;
  s.torque[i] = t;
}

/// The screen of contacts [b0, b1) of the pair list (b1 − b0 ≤ kPairBlock), branch-free: the
/// touching ones go to active[0..m) in contact order (returns m) with their geometry in
/// `screen`; a contact that begins takes its K_N, one that stopped touching is cleared.
/// With Prefetch (the fused step; `sums` are its running sums), what the law and the sums read
/// of each touching contact a block later is prefetched as the contact is screened: its
/// history and parameters (first reads: the list is longer than the caches), B's velocity,
/// spin and running sum (B sits up to a layer of the bed ahead of A). Cache hints only: results
/// are unchanged. Not inlined: a scalar loop, with registers of its own rather than those left
/// over by the law it would be inlined beside (which spilled its counters to the stack).
template <bool Prefetch>
[[gnu::noinline]] Index screen_block(const PairArrays& s, Index b0, Index b1, const PairSum* sums, Index* active,
                                     PairScreen& screen) {
  Index ended[kPairBlock], began[kPairBlock];
  Index m = 0, e = 0, g = 0;
  for (Index c = b0; c < b1; ++c) {
    const auto k = static_cast<std::size_t>(c);
    const auto i = static_cast<std::size_t>(s.a[k]), j = static_cast<std::size_t>(s.b[k]);
    if constexpr (Prefetch) {
      __builtin_prefetch(sums + j, 1);
      __builtin_prefetch(s.history + k, 1);
      __builtin_prefetch(s.params + k, 0);
      __builtin_prefetch(s.velocity + j, 0);
      __builtin_prefetch(s.spin + j, 0);
    }
    const Vec3& xi = s.position[i];
    const Vec3& xj = s.position[j];
    const double ri = s.radius[i], rj = s.radius[j];
    const double dx = xi.x() - xj.x(), dy = xi.y() - xj.y(), dz = xi.z() - xj.z();
    const double dist2 = (dx * dx + dy * dy) + dz * dz;  // as lanes::squared_norm
    const double reach = ri + rj;
    const int touch = !(dist2 >= reach * reach);
    const bool was = s.stiffness[k] != 0.0;
    const auto q = static_cast<std::size_t>(m);
    active[q] = c;
    screen.dx[q] = dx;
    screen.dy[q] = dy;
    screen.dz[q] = dz;
    screen.dist2[q] = dist2;
    screen.ri[q] = ri;
    screen.rj[q] = rj;
    m += touch;
    ended[e] = c;
    e += (1 - touch) & static_cast<int>(was);
    began[g] = c;
    g += touch & static_cast<int>(!was);
  }
  // The law's short last group repeats the last contact: so do the slots after it.
  if (m > 0) {
    const auto last = static_cast<std::size_t>(m - 1);
    for (std::size_t q = last + 1; q < last + PairScreen::kPad; ++q) {
      screen.dx[q] = screen.dx[last];
      screen.dy[q] = screen.dy[last];
      screen.dz[q] = screen.dz[last];
      screen.dist2[q] = screen.dist2[last];
      screen.ri[q] = screen.ri[last];
      screen.rj[q] = screen.rj[last];
    }
  }
  // A contact's K_N is its parameters' while it touches (the time-step bound and the
  // measurements read it): set as it begins (update_contact_parameters keeps it current).
  for (Index q = 0; q < g; ++q) {
    const auto k = static_cast<std::size_t>(began[q]);
    s.stiffness[k] = s.params[k].kn;
  }
  // Not touching any more: the contact ends and forgets its history (the outputs of one
  // that ended earlier are already zero).
  for (Index q = 0; q < e; ++q) {
    const auto k = static_cast<std::size_t>(ended[q]);
    s.history[k] = ContactHistory{};
    s.force[k].setZero();
    s.torque_a[k].setZero();
    s.torque_b[k].setZero();
    s.stiffness[k] = 0.0;
  }
  return m;
}

/// Contacts [b0, b1) of the pair list (b1 − b0 ≤ kPairBlock): screened (screen_block), the
/// touching ones run through the law W at a time. Returns how many touch; they are
/// active[0..m), in contact order.
template <Rolling R, int W, bool Prefetch = false>
[[gnu::always_inline]] inline Index pair_block(const PairArrays& s, Index b0, Index b1, double dt, double& max_ratio,
                                               Index* active, const PairSum* sums = nullptr) {
  PairScreen screen;
  const Index m = screen_block<Prefetch>(s, b0, b1, sums, active, screen);
  if (m > 0) pair_chunk<R, W>(s, active, screen, m, dt, max_ratio);
  return m;
}

/// Contacts of the pair list [c0, c1), block by block.
template <Rolling R, int W>
[[gnu::always_inline]] inline void pair_entries(const PairArrays& s, Index c0, Index c1, double dt, double& max_ratio,
                                                Index& touching) {
  Index active[kPairBlock];
  for (Index b0 = c0; b0 < c1; b0 += kPairBlock)
    touching += pair_block<R, W>(s, b0, std::min(b0 + kPairBlock, c1), dt, max_ratio, active);
}

/// Everything one step of a thread's share reads and writes.
struct StepArrays {
  PairArrays pair;
  WallArrays wall;
  GatherArrays gather;
  IntegrateArrays integrate;
  // The fused step's running sums of each particle's pair contacts (zero between steps).
  PairSum* sums;
  double dt;
};

/// What a thread's share of a pass reduces.
struct StepTotals {
  double max_ratio = 0.0;  // overlap / smaller radius, pair and wall contacts
  Index pair_touching = 0, wall_touching = 0;
  double max_travel2 = 0.0, max_step_ratio = 0.0;
  int bad = 0;
};

/// Particles waiting for the leapfrog, W at a time. They come in increasing order, one after
/// another, so a full queue holds idx[0], idx[0] + 1, ... (contiguous loads and stores).
template <int W>
struct IntegrateQueue {
  std::size_t idx[W];
  int size = 0;
  StepChecksLanes<W> wide;
  StepChecksLanes<1> one;

  explicit IntegrateQueue(const StepTotals& t)
      : wide{typename lanes::Pack<W>::D{} + t.max_travel2, typename lanes::Pack<W>::D{} + t.max_step_ratio, {}},
        one{typename lanes::Pack<1>::D{} + t.max_travel2, typename lanes::Pack<1>::D{} + t.max_step_ratio, {}} {}
  [[gnu::always_inline]] void push(const IntegrateArrays& s, std::size_t i) {
    idx[size++] = i;
    if (size == W) {
      std::size_t run[W];
      for (int l = 0; l < W; ++l) run[l] = idx[0] + static_cast<std::size_t>(l);
      integrate_lanes<W>(s, run, wide);
      size = 0;
    }
  }
  /// Integrates what is left and folds the lanes' reductions into t.
  [[gnu::always_inline]] void finish(const IntegrateArrays& s, StepTotals& t) {
    for (int q = 0; q < size; ++q) integrate_lanes<1>(s, &idx[q], one);
    size = 0;
    for (int l = 0; l < W; ++l) {
      t.max_travel2 = std::max({t.max_travel2, wide.max_travel2[l], one.max_travel2[0]});
      t.max_step_ratio = std::max({t.max_step_ratio, wide.max_step_ratio[l], one.max_step_ratio[0]});
      t.bad |= static_cast<int>(wide.bad[l] != 0 || one.bad[0] != 0);
    }
  }
};

/// The leapfrog of particles [lo, hi), W at a time; with Gather, each particle's contacts (and
/// with Loads its external load) are summed into its resultant first (one pass over the
/// particles instead of two).
template <int W, bool Gather, bool Loads = false>
[[gnu::always_inline]] inline void integrate_range(const StepArrays& s, std::size_t lo, std::size_t hi, StepTotals& t) {
  static_assert(Gather || !Loads, "the external loads are added as the contacts are summed");
  IntegrateQueue<W> queue(t);
  for (std::size_t i = lo; i < hi; ++i) {
    if constexpr (Gather) gather_particle<Loads>(s.gather, i);
    queue.push(s.integrate, i);
  }
  queue.finish(s.integrate, t);
}

/// Particle i's wall contacts.
template <Rolling R, bool Finite>
[[gnu::always_inline]] inline void particle_walls(const StepArrays& s, std::size_t i, StepTotals& t) {
  for (Index c = s.gather.wall_first[i]; c < s.gather.wall_first[i + 1]; ++c)
    t.wall_touching += wall_contact<R, Finite>(s.wall, static_cast<std::size_t>(c), s.dt, t.max_ratio);
}

/// Adds the touching pair contacts active[0..m) (in contact order) to the running sums of
/// their particles in [own_from, hi): F and the moment on A to A's, −F and the moment on B to
/// B's. Contacts are met in increasing order, so a particle's sum takes its contacts in the
/// order gather_particle does (as B, then its row as A): the same sum, bitwise. (It skips
/// the non-touching contacts, whose zero outputs leave a sum from +0 unchanged.)
[[gnu::always_inline]] inline void sum_pairs(const StepArrays& s, const Index* active, Index m, std::size_t own_from,
                                             std::size_t hi) {
  const PairArrays& p = s.pair;
  for (Index q = 0; q < m; ++q) {
    const auto c = static_cast<std::size_t>(active[q]);
    const auto i = static_cast<std::size_t>(p.a[c]), j = static_cast<std::size_t>(p.b[c]);
    if (i >= own_from) {
      s.sums[i].force += p.force[c];
      s.sums[i].torque += p.torque_a[c];
    }
    if (j >= own_from && j < hi) {
      s.sums[j].force -= p.force[c];
      s.sums[j].torque += p.torque_b[c];
    }
  }
}

/// Particle i's resultant from its running sum (which restarts at zero) and its walls, then
/// with Loads its external load (the order of gather_particle<Loads>).
template <bool Loads>
[[gnu::always_inline]] inline void finish_sum(const StepArrays& s, std::size_t i) {
  Vec3 f = s.sums[i].force, t = s.sums[i].torque;
  s.sums[i] = PairSum{};
  add_wall_contacts(s.gather, i, f, t);
  if constexpr (Loads) add_load(s.gather, i, f, t);
  s.gather.force[i] = f;
  s.gather.torque[i] = t;
}

/// A thread's rows [lo, hi) of a fused step: the pair contacts block by block and, as soon as
/// particle i's row is complete, its wall contacts and (for i ≥ own_from) its resultant and
/// leapfrog. Since every pair has a < b, the contacts of i are in rows ≤ i, and rows after i
/// never read i: its update can follow its row at once, while its data are still in cache.
/// Particles [lo, own_from) are B of some contact of an earlier thread's rows; their update
/// waits for the step's barrier (an earlier thread still reads their state and writes their
/// contacts) and sums their contacts with gather_particle. With Loads, each resultant takes
/// the particle's external load after its contacts (finish_sum, gather_particle).
/// W lanes for the walls and the leapfrog, WP for the pair law.
template <Rolling R, bool Finite, bool Loads, int W, int WP = W>
[[gnu::always_inline]] inline void fused_rows(const StepArrays& s, std::size_t lo, std::size_t hi, std::size_t own_from,
                                              StepTotals& t) {
  const Index* const first = s.gather.first;
  Index active[kPairBlock];
  IntegrateQueue<W> queue(t);
  std::size_t next = lo;  // first particle whose row is not yet known complete
  for (Index b0 = first[lo];; b0 += kPairBlock) {
    const Index b1 = std::min(b0 + kPairBlock, first[hi]);
    if (b0 < b1) {
      const Index m = pair_block<R, WP, true>(s.pair, b0, b1, s.dt, t.max_ratio, active, s.sums);
      t.pair_touching += m;
      sum_pairs(s, active, m, own_from, hi);
    }
    // The rows that end in the blocks done so far (all of them after the last block): their
    // wall contacts, then their resultants and leapfrog.
    std::size_t end = next;
    while (end < hi && first[end + 1] <= b1) ++end;
    if constexpr (Finite) {
      for (std::size_t i = next; i < end; ++i) particle_walls<R, Finite>(s, i, t);
    } else {
      const Index* const wall_first = s.gather.wall_first;
      t.wall_touching += wall_entries<R, W>(s.wall, wall_first[next], wall_first[end], s.dt, t.max_ratio);
    }
    for (; next < end; ++next) {
      if (next >= own_from) {
        finish_sum<Loads>(s, next);
        queue.push(s.integrate, next);
      }
    }
    if (b1 == first[hi]) break;
  }
  queue.finish(s.integrate, t);
}

// The kernels compiled with the build's instructions, and (x86-64) in two wide forms for CPUs
// that have them: AVX2, four lanes; AVX-512 (F and VL), eight lanes for the pair law and four
// for the rest (measured on the benchmark bed: the walls and the leapfrog gain nothing from
// eight), with 32 vector registers, so the law's long expressions spill less. Bitwise the same
// results: the same IEEE operations lane by lane, and no FMA (the target "avx2" alone does not
// enable it; with "avx512f" it is available, and this file's translation unit is compiled with
// -ffp-contract=off so that none is formed: src/de/CMakeLists.txt).
template <Rolling R>
void pair_entries_portable(const PairArrays& s, Index c0, Index c1, double dt, double& max_ratio, Index& touching) {
  pair_entries<R, kPortableLanes>(s, c0, c1, dt, max_ratio, touching);
}
template <bool Gather, bool Loads>
void integrate_range_portable(const StepArrays& s, std::size_t lo, std::size_t hi, StepTotals& t) {
  integrate_range<kPortableLanes, Gather, Loads>(s, lo, hi, t);
}
template <Rolling R, bool Finite, bool Loads>
void fused_rows_portable(const StepArrays& s, std::size_t lo, std::size_t hi, std::size_t own_from, StepTotals& t) {
  fused_rows<R, Finite, Loads, kPortableLanes>(s, lo, hi, own_from, t);
}
#if FEDEM_PAIR_AVX2
#define FEDEM_WIDE_KERNELS(SUFFIX, TARGET, W, WP)                                                                      \
  template <Rolling R>                                                                                          \
  __attribute__((target(TARGET))) void pair_entries_##SUFFIX(const PairArrays& s, Index c0, Index c1, double dt, \
                                                             double& max_ratio, Index& touching) {              \
    pair_entries<R, WP>(s, c0, c1, dt, max_ratio, touching);                                                    \
  }                                                                                                             \
  template <bool Gather, bool Loads>                                                                            \
  __attribute__((target(TARGET))) void integrate_range_##SUFFIX(const StepArrays& s, std::size_t lo,            \
                                                                std::size_t hi, StepTotals& t) {                \
    integrate_range<W, Gather, Loads>(s, lo, hi, t);                                                            \
  }                                                                                                             \
  template <Rolling R, bool Finite, bool Loads>                                                                 \
  __attribute__((target(TARGET))) void fused_rows_##SUFFIX(const StepArrays& s, std::size_t lo, std::size_t hi, \
                                                           std::size_t own_from, StepTotals& t) {               \
    fused_rows<R, Finite, Loads, W, WP>(s, lo, hi, own_from, t);                                                \
  }
FEDEM_WIDE_KERNELS(avx2, "avx2", 4, 4)
FEDEM_WIDE_KERNELS(avx512, "avx2,avx512f,avx512vl", 4, 8)
#undef FEDEM_WIDE_KERNELS
#endif

/// Which form of the kernels the CPU runs (chosen once by the solver).
enum class KernelIsa { kPortable, kAvx2, kAvx512 };

inline KernelIsa best_kernel_isa() {
#if FEDEM_PAIR_AVX2
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl")) return KernelIsa::kAvx512;
  if (__builtin_cpu_supports("avx2")) return KernelIsa::kAvx2;
#endif
  return KernelIsa::kPortable;
}

/// The kernels in the form `isa` names.
template <Rolling R>
void pair_entries_for(KernelIsa isa, const PairArrays& s, Index c0, Index c1, double dt, double& max_ratio,
                      Index& touching) {
#if FEDEM_PAIR_AVX2
  if (isa == KernelIsa::kAvx512) return pair_entries_avx512<R>(s, c0, c1, dt, max_ratio, touching);
  if (isa == KernelIsa::kAvx2) return pair_entries_avx2<R>(s, c0, c1, dt, max_ratio, touching);
#endif
  (void)isa;
  pair_entries_portable<R>(s, c0, c1, dt, max_ratio, touching);
}
template <bool Gather, bool Loads = false>
void integrate_range_for(KernelIsa isa, const StepArrays& s, std::size_t lo, std::size_t hi, StepTotals& t) {
#if FEDEM_PAIR_AVX2
  if (isa == KernelIsa::kAvx512) return integrate_range_avx512<Gather, Loads>(s, lo, hi, t);
  if (isa == KernelIsa::kAvx2) return integrate_range_avx2<Gather, Loads>(s, lo, hi, t);
#endif
  (void)isa;
  integrate_range_portable<Gather, Loads>(s, lo, hi, t);
}
template <Rolling R, bool Finite, bool Loads>
void fused_rows_for(KernelIsa isa, const StepArrays& s, std::size_t lo, std::size_t hi, std::size_t own_from,
                    StepTotals& t) {
#if FEDEM_PAIR_AVX2
  if (isa == KernelIsa::kAvx512) return fused_rows_avx512<R, Finite, Loads>(s, lo, hi, own_from, t);
  if (isa == KernelIsa::kAvx2) return fused_rows_avx2<R, Finite, Loads>(s, lo, hi, own_from, t);
#endif
  (void)isa;
  fused_rows_portable<R, Finite, Loads>(s, lo, hi, own_from, t);
}

/// Particles [lo, hi) of thread t of nt: contiguous, equal shares.
inline std::pair<std::size_t, std::size_t> particle_share(Index n, int t, int nt) {
  const auto at = [&](int k) { return static_cast<std::size_t>(static_cast<long long>(n) * k / nt); };
  return {at(t), at(t + 1)};
}

}  // namespace fedem::de::detail
