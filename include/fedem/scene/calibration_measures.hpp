#pragma once
/// Measurements of the DE-only calibration tests the paper used (§3.1: drained triaxial of the
/// pullout sand, φ_peak = 29.9°; §4.1: direct shear of the footing sand, φ_peak = 41°), from the
/// walls' forces alone.
#include <vector>

#include "fedem/de/wall.hpp"
#include "fedem/scene/case_description.hpp"

namespace fedem::scene {

/// Stresses and strains of a cuboid triaxial cell (compression positive).
struct TriaxialState {
  double axial_strain = 0.0;       ///< (H0 − H) / H0 [-]
  double volumetric_strain = 0.0;  ///< (V0 − V) / V0 [-]
  double sigma1 = 0.0;             ///< mean of the two axial walls' stresses [Pa]
  double sigma3 = 0.0;             ///< mean of the four lateral walls' stresses [Pa]
  [[nodiscard]] double deviator() const { return sigma1 - sigma3; }
  /// Mobilised friction angle, sin φ = (σ1 − σ3) / (σ1 + σ3) [deg] (0 without stress).
  [[nodiscard]] double friction_angle_deg() const;
};

/// The six box walls as a triaxial cell: z axial, x and y lateral.
class TriaxialCell {
 public:
  explicit TriaxialCell(const TriaxialSpec& spec);
  /// Set every wall's area to the current face of the cuboid the six walls bound [m²].
  void update_areas(std::vector<de::Wall>& walls) const;
  /// Take the current cell as the reference of the strains.
  void set_reference(const std::vector<de::Wall>& walls);
  [[nodiscard]] TriaxialState measure(const std::vector<de::Wall>& walls) const;
  /// The strain reference (checkpoints): H0 [m], V0 [m³].
  struct Reference {
    double height = 0.0, volume = 0.0;
  };
  [[nodiscard]] Reference reference() const { return {h0_, v0_}; }
  void restore_reference(const Reference& r) {
    h0_ = r.height;
    v0_ = r.volume;
  }

 private:
  [[nodiscard]] Vec3 extent(const std::vector<de::Wall>& walls) const;  // Lx, Ly, Lz [m]
  int w_[6];
  double h0_ = 0.0, v0_ = 0.0;
};

/// Shear box state.
struct ShearState {
  double displacement = 0.0;  ///< upper half along the shear direction since the reference [m]
  double shear_stress = 0.0;  ///< τ [Pa]
  double normal_stress = 0.0; ///< σ_n [Pa]
  /// atan(τ / σ_n) [deg] (0 without normal stress).
  [[nodiscard]] double friction_angle_deg() const;
};

/// A split shear box: τ = −Σ_upper (F_wall · d) / A, the force the sample resists the upper
/// half's motion with over the nominal shear-plane area.
class ShearBox {
 public:
  explicit ShearBox(const DirectShearSpec& spec) : spec_(spec) {}
  void set_reference(const std::vector<de::Wall>& walls);
  [[nodiscard]] ShearState measure(const std::vector<de::Wall>& walls) const;
  /// The displacement reference (checkpoints): the upper half's position along d at the start [m].
  [[nodiscard]] double reference() const { return reference_; }
  void restore_reference(double r) { reference_ = r; }

 private:
  DirectShearSpec spec_;
  double reference_ = 0.0;
};

}  // namespace fedem::scene
