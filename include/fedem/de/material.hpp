#pragma once
/// Particle, wall and interface materials for the DE contact law (paper Eqs. 4-10,
/// Tables 1 and 2) and the per-pair parameters a contact uses.
#include <string>
#include <vector>

#include "fedem/core/types.hpp"

namespace fedem::de {

/// One material of the contact law. Checked by MaterialTable::add.
struct Material {
  std::string name;
  double density = 2650.0;        ///< grain density [kg/m³]
  double young_modulus = 1e8;     ///< material modulus E of Eq. 5 [Pa]
  double stiffness_ratio = 0.1;   ///< α = K_T/K_N of Eq. 6 [-]
  double friction = 0.5;          ///< tan φ_micro of Eq. 7 [-]
  double rolling_stiffness = 0.0; ///< β_r of Eq. 10 [-]; 0 disables rolling resistance
  double rolling_limit = 0.0;     ///< η_r of Eq. 9 [-]
};

/// Parameters a contact between two materials uses (all dimensionless).
struct PairParameters {
  double stiffness_ratio = 0.0;   ///< α = K_T/K_N
  double friction = 0.0;          ///< tan φ of the pair
  double rolling_stiffness = 0.0; ///< β_r
  double rolling_limit = 0.0;     ///< η_r
};

/// The materials of a scene and the pair table built from them.
///
/// Mixing rule for two materials A and B (overridable per pair with set_pair):
/// friction, β_r and η_r take the smaller of the two (a smooth partner caps the resistance,
/// the paper's "smaller friction" rule extended to rolling), α takes the mean.
class MaterialTable {
 public:
  /// Add a material after checking its ranges; returns its id. Throws InputError.
  int add(const Material& m);
  /// Replace the mixed parameters of the pair (a, b) (and (b, a)), e.g. an interface friction.
  void set_pair(int a, int b, const PairParameters& p);

  [[nodiscard]] int size() const { return static_cast<int>(materials_.size()); }
  [[nodiscard]] const Material& operator[](int id) const { return materials_[static_cast<std::size_t>(id)]; }
  [[nodiscard]] const PairParameters& pair(int a, int b) const {
    return pairs_[static_cast<std::size_t>(a * size() + b)];
  }
  /// True if some pair has β_r > 0 (the scene then runs the law with the rolling branch).
  [[nodiscard]] bool any_rolling() const;
  /// Find a material by name; -1 if absent.
  [[nodiscard]] int find(const std::string& name) const;
  /// Counts the changes (add, set_pair): a solver caching per-contact parameters refreshes them
  /// when it moves.
  [[nodiscard]] unsigned long revision() const { return revision_; }

  /// The mixing rule described above.
  static PairParameters mix(const Material& a, const Material& b);

 private:
  std::vector<Material> materials_;
  std::vector<PairParameters> pairs_;  // size()×size(), row-major
  unsigned long revision_ = 0;
};

}  // namespace fedem::de
