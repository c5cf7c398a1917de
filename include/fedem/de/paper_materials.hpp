#pragma once
/// The paper's particle materials (Tables 1 and 2), in one place for demos, benchmarks and
/// tests. η_r is not given in the paper: 0.1 is the project's choice.
#include "fedem/de/material.hpp"

namespace fedem::de {

/// Table 1: Silica Sand No. 5 at 15× D50 (pullout problem).
inline Material pullout_sand() {
  return {.name = "pullout sand", .density = 2640.0, .young_modulus = 100e6, .stiffness_ratio = 0.1,
          .friction = 0.54, .rolling_stiffness = 0.05, .rolling_limit = 0.1};
}

/// Table 2: medium silica sand at 20× D50 (strip footing problem).
inline Material footing_sand() {
  return {.name = "footing sand", .density = 2650.0, .young_modulus = 38e6, .stiffness_ratio = 0.25,
          .friction = 0.68, .rolling_stiffness = 0.01, .rolling_limit = 0.1};
}

/// A smooth rigid wall for `sand`: same stiffness, no friction and no rolling resistance.
inline Material smooth_wall(const Material& sand) {
  Material w = sand;
  w.name = "smooth wall";
  w.friction = 0.0;
  w.rolling_stiffness = 0.0;
  w.rolling_limit = 0.0;
  return w;
}

}  // namespace fedem::de
