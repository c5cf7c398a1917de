#pragma once
/// contact_law (contact_law.hpp, Eqs. 4-10) for W contacts at once, one per lane of a pack
/// (fedem/core/lanes.hpp). Each lane performs the scalar law's operations in the same order,
/// its branches as selects, so every lane's force, moment and history are bitwise those of
/// contact_law<R> on that lane's inputs (a unit test holds them to it). The scalar law stays
/// the reference and serves every contact kind; this form serves the particle-pair hot loop,
/// where W independent contacts side by side hide the law's long chain of dependent divisions
/// and square roots.
#include "fedem/core/lanes.hpp"
#include "fedem/de/contact_law.hpp"

// Packs are passed only to always-inlined functions, so no pack crosses a call boundary and
// GCC's note that 32-byte packs change the calling convention without AVX does not apply.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"

namespace fedem::de {

/// ContactGeometry of W contacts (mean_radius is not needed: the parameters carry it).
template <class D>
struct ContactGeometryLanes {
  lanes::V3<D> normal;
  D overlap;
  lanes::V3<D> relative_velocity;
  lanes::V3<D> relative_spin;
  D mean_spin_normal;
};

template <class D>
struct ContactParametersLanes {
  D kn, kt, friction, kr, rolling_limit;
};

template <class D>
struct ContactHistoryLanes {
  lanes::V3<D> shear_force, rolling_angle, normal;
};

/// rotate_tangent of contact_law.hpp, lane-wise.
template <class D>
[[gnu::always_inline]] inline lanes::V3<D> rotate_tangent_lanes(const lanes::V3<D>& t, const lanes::V3<D>& axis,
                                                               const lanes::V3<D>& n) {
  using namespace lanes;
  V3<D> r = t + cross(axis, t);
  r = r - dot(r, n) * n;
  const D r2 = squared_norm(r);
  const D s = squared_norm(t) / r2;  // lanes with r2 = 0 are replaced by zero below
  const D one = D{} + 1.0;
  const auto large = ~(abs(s - one) < 1e-6);
  D scale = 0.5 * (one + s);
  if (any(large)) scale = select(large, lanes::sqrt(s), scale);  // rare: a new contact, a fast turn
  return select(r2 == 0.0, V3<D>{D{}, D{}, D{}}, scale * r);
}

/// Eqs. 4-10 for W contacts; updates `h` and returns the force and moment on A per lane.
template <Rolling R, class D>
[[gnu::always_inline]] inline void contact_law_lanes(const ContactGeometryLanes<D>& g, const ContactParametersLanes<D>& p,
                                                     ContactHistoryLanes<D>& h, const D& dt, lanes::V3<D>& force,
                                                     lanes::V3<D>& moment) {
  using namespace lanes;
  const V3<D>& n = g.normal;
  const D one = D{} + 1.0;
  const V3<D> axis = cross(h.normal, n) + (g.mean_spin_normal * dt) * n;
  const D fn = p.kn * g.overlap;
  const V3<D> vt = g.relative_velocity - dot(g.relative_velocity, n) * n;
  V3<D> ft = rotate_tangent_lanes(h.shear_force, axis, n) - (p.kt * dt) * vt;
  const D ft_max = p.friction * fn;
  const D ft2 = squared_norm(ft);
  // Lanes that do not slide keep ft (the skipped × 1 would be exact); most groups have none.
  const auto sliding = ft2 > ft_max * ft_max;
  if (any(sliding)) ft = select(sliding, ft_max / lanes::sqrt(ft2), one) * ft;
  h.shear_force = ft;
  h.normal = n;
  force = fn * n + ft;
  moment = V3<D>{D{}, D{}, D{}};
  if constexpr (R == Rolling::kOn) {
    const V3<D> wr = g.relative_spin - dot(g.relative_spin, n) * n;
    V3<D> theta = rotate_tangent_lanes(h.rolling_angle, axis, n) + dt * wr;
    V3<D> m = (-p.kr) * theta;
    const D m_max = p.rolling_limit * fn;
    const D m2 = squared_norm(m);
    const auto capped = m2 > m_max * m_max;
    if (any(capped)) {
      m = select(capped, m_max / lanes::sqrt(m2), one) * m;
      theta = select(capped, select(p.kr > 0.0, (-m) / p.kr, V3<D>{D{}, D{}, D{}}), theta);
    }
    h.rolling_angle = theta;
    moment = m;
  }
}

}  // namespace fedem::de

#pragma GCC diagnostic pop
