#pragma once
/// Rigid plane walls: fixed, moving at a prescribed velocity, or servo-controlled to hold a
/// target normal stress over an area (the pullout box's air bags, a triaxial cell).
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "fedem/core/saved_fields.hpp"
#include "fedem/core/types.hpp"

namespace fedem::de {

enum class WallControl {
  kFixed,     ///< does not move
  kVelocity,  ///< moves at `velocity`
  kServo,     ///< moves along its normal to hold `target_stress`
};

/// A plane, infinite by default. Particles live on the side its normal points to.
///
/// Finite extent (optional): the rectangle |u| ≤ half_u, |v| ≤ half_v centred on `point`, with
/// u along the in-plane unit `axis` and v along normal × axis (a strip footing, the halves of a
/// split shear box): a plate of no thickness. A particle touches the rectangle's nearest point
/// to its centre: its face when the centre projects inside (normal = the wall's), its rim when it
/// projects outside (normal from the rim point to the centre, so a sphere slides off an edge
/// instead of meeting it face-on with a sudden overlap). A plate (thickness 0) is touched from
/// the front only: a centre behind the plane does not touch. A finite wall with a thickness is
/// a block reaching that far behind its face (a footing): a sphere beside it touches its side
/// faces, so a sphere whose centre crosses the face's plane next to the rim keeps a continuous
/// contact instead of meeting a plate's rim with an overlap it had no contact to build up. A
/// centre inside the block does not touch. A servo wall with both half-widths finite and area 0
/// takes the rectangle's area 4 half_u half_v.
///
/// Contact stiffness: a wall takes the particle's radius as its own in Eq. 5 (as YADE's
/// wall-sphere geometry does), so with equal moduli K_N = E r.
struct Wall {
  std::string name;
  Vec3 point = Vec3::Zero();        ///< a point of the plane [m]
  Vec3 normal = Vec3::UnitZ();      ///< unit normal pointing into the sample
  int material = 0;                 ///< id in the MaterialTable (friction 0: frictionless)
  WallControl control = WallControl::kFixed;
  Vec3 velocity = Vec3::Zero();     ///< prescribed velocity (kVelocity), current velocity otherwise [m/s]

  // Finite extent (see above); infinite half-widths = unbounded in that direction.
  Vec3 axis = Vec3::UnitX();        ///< in-plane unit vector u (used only by a finite wall)
  double half_u = std::numeric_limits<double>::infinity();  ///< half-width along axis [m]
  double half_v = std::numeric_limits<double>::infinity();  ///< half-width along normal × axis [m]
  double thickness = 0.0;           ///< depth of a finite wall's block behind its face [m]; 0 = a plate

  // Servo control (kServo). Each step the wall moves along its normal by
  //   Δ = γ (σ_target − σ) A / K_wall,  |Δ| ≤ v_max Δt,
  // K_wall the summed normal stiffness of its contacts: γ = 1 would cancel the stress error
  // in one step if the sample were a set of parallel springs (YADE's stress controller rule).
  double target_stress = 0.0;       ///< compressive normal stress to hold [Pa]
  double area = 0.0;                ///< area the stress acts on [m²]
  double servo_relaxation = 0.3;    ///< γ in (0, 1]
  double max_speed = 0.05;          ///< v_max [m/s]

  // Measured each step (read-only for users).
  Vec3 force = Vec3::Zero();        ///< total force the particles exert on the wall [N]
  double contact_stiffness = 0.0;   ///< Σ K_N over its contacts [N/m]
  int contact_count = 0;
  Vec3 displacement = Vec3::Zero(); ///< since the wall was created [m]

  /// Compressive normal stress on the wall over `area` [Pa] (0 if no area is set).
  [[nodiscard]] double normal_stress() const { return area > 0.0 ? -force.dot(normal) / area : 0.0; }
  /// Relative stress error |σ − σ_target| / σ_target of a servo wall.
  [[nodiscard]] double stress_error() const {
    return target_stress > 0.0 ? std::abs(normal_stress() - target_stress) / target_stress : 0.0;
  }
  /// Signed distance of a point from the plane, positive on the sample side [m].
  [[nodiscard]] double distance(const Vec3& x) const { return (x - point).dot(normal); }
  /// Whether either half-width is finite.
  [[nodiscard]] bool finite() const { return std::isfinite(half_u) || std::isfinite(half_v); }
  /// x minus its nearest point on the rectangle, or on the block of a wall with a thickness
  /// [m] (= distance(x) normal when x lies in front and projects inside; 0 inside the block).
  [[nodiscard]] Vec3 from_nearest_point(const Vec3& x) const {
    const Vec3 d = x - point;
    const Vec3 v = normal.cross(axis);
    const double du = d.dot(axis), dv = d.dot(v);
    const Vec3 g = d - std::clamp(du, -half_u, half_u) * axis - std::clamp(dv, -half_v, half_v) * v;
    if (!(thickness > 0.0)) return g;
    return g - std::clamp(d.dot(normal), -thickness, 0.0) * normal;
  }
  /// Whether a sphere can touch this finite wall, its centre at signed distance `d` from the
  /// plane and `gap` = |from_nearest_point| from the wall: from the front, or beside a block.
  [[nodiscard]] bool reachable(double d, double gap) const { return d > 0.0 || (thickness > 0.0 && gap > 0.0); }
  /// Whether the point projects into the rectangle grown by `margin` [m] on every side.
  [[nodiscard]] bool covers(const Vec3& x, double margin = 0.0) const {
    const Vec3 d = x - point;
    return std::abs(d.dot(axis)) <= half_u + margin && std::abs(d.dot(normal.cross(axis))) <= half_v + margin;
  }

  template <class F>
  static constexpr void saved_fields(F&& f) {
    f(kNotSaved, &Wall::name);  // the case's: a saved wall takes the name of the case's wall at its place
    f("point", &Wall::point);
    f("normal", &Wall::normal);
    f("material", &Wall::material);
    f("control", &Wall::control);
    f("velocity", &Wall::velocity);
    f("axis", &Wall::axis);
    f("half_u", &Wall::half_u);
    f("half_v", &Wall::half_v);
    f("thickness", &Wall::thickness);
    f("target_stress", &Wall::target_stress);
    f("area", &Wall::area);
    f("servo_relaxation", &Wall::servo_relaxation);
    f("max_speed", &Wall::max_speed);
    f("force", &Wall::force);
    f("contact_stiffness", &Wall::contact_stiffness);
    f("contact_count", &Wall::contact_count);
    f("displacement", &Wall::displacement);
  }
};
static_assert(lists_every_member<Wall>());

}  // namespace fedem::de
