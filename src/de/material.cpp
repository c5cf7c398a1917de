#include "fedem/de/material.hpp"

#include <algorithm>
#include <cmath>

#include "fedem/core/error.hpp"

namespace fedem::de {
namespace {

void require(bool ok, const Material& m, const std::string& what) {
  if (!ok) throw InputError("material '" + m.name + "': " + what);
}

}  // namespace

int MaterialTable::add(const Material& m) {
  require(std::isfinite(m.density) && m.density > 0.0, m, "density must be > 0 kg/m^3");
  require(std::isfinite(m.young_modulus) && m.young_modulus > 0.0, m, "young_modulus must be > 0 Pa");
  require(m.stiffness_ratio >= 0.0 && m.stiffness_ratio <= 1.0, m, "stiffness_ratio K_T/K_N must be in [0, 1]");
  require(m.friction >= 0.0 && std::isfinite(m.friction), m, "friction (tan phi) must be >= 0");
  require(m.rolling_stiffness >= 0.0 && std::isfinite(m.rolling_stiffness), m, "rolling_stiffness beta_r must be >= 0");
  require(m.rolling_limit >= 0.0 && std::isfinite(m.rolling_limit), m, "rolling_limit eta_r must be >= 0");
  const int n_old = size();
  std::vector<PairParameters> pairs(static_cast<std::size_t>((n_old + 1) * (n_old + 1)));
  materials_.push_back(m);
  const int n = size();
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b)
      pairs[static_cast<std::size_t>(a * n + b)] =
          (a < n_old && b < n_old) ? pairs_[static_cast<std::size_t>(a * n_old + b)] : mix(materials_[static_cast<std::size_t>(a)], materials_[static_cast<std::size_t>(b)]);
  pairs_ = std::move(pairs);
  ++revision_;
  return n - 1;
}

void MaterialTable::set_pair(int a, int b, const PairParameters& p) {
  if (a < 0 || b < 0 || a >= size() || b >= size()) throw InputError("set_pair: material id out of range");
  if (p.stiffness_ratio < 0.0 || p.friction < 0.0 || p.rolling_stiffness < 0.0 || p.rolling_limit < 0.0)
    throw InputError("set_pair: pair parameters must be >= 0");
  pairs_[static_cast<std::size_t>(a * size() + b)] = p;
  pairs_[static_cast<std::size_t>(b * size() + a)] = p;
  ++revision_;
}

bool MaterialTable::any_rolling() const {
  return std::any_of(pairs_.begin(), pairs_.end(), [](const PairParameters& p) { return p.rolling_stiffness > 0.0; });
}

int MaterialTable::find(const std::string& name) const {
  for (int i = 0; i < size(); ++i)
    if (materials_[static_cast<std::size_t>(i)].name == name) return i;
  return -1;
}

PairParameters MaterialTable::mix(const Material& a, const Material& b) {
  PairParameters p;
  p.stiffness_ratio = 0.5 * (a.stiffness_ratio + b.stiffness_ratio);
  p.friction = std::min(a.friction, b.friction);
  p.rolling_stiffness = std::min(a.rolling_stiffness, b.rolling_stiffness);
  p.rolling_limit = std::min(a.rolling_limit, b.rolling_limit);
  return p;
}

}  // namespace fedem::de
