#include "fedem/fe/elastic_material.hpp"

#include <cmath>
#include <string>

#include "fedem/core/error.hpp"

namespace fedem::fe {

ElasticMaterial::ElasticMaterial(double young_modulus, double poisson_ratio, double density)
    : young_modulus_(young_modulus), poisson_ratio_(poisson_ratio), density_(density) {
  if (!(std::isfinite(young_modulus) && young_modulus > 0.0))
    throw InputError("elastic material: Young's modulus E = " + std::to_string(young_modulus) +
                     " Pa must be finite and > 0");
  if (!(poisson_ratio >= 0.0 && poisson_ratio < 0.5))
    throw InputError("elastic material: Poisson's ratio nu = " + std::to_string(poisson_ratio) +
                     " must satisfy 0 <= nu < 0.5");
  if (!(std::isfinite(density) && density >= 0.0))
    throw InputError("elastic material: density = " + std::to_string(density) + " kg/m^3 must be finite and >= 0");
  const double e = young_modulus, nu = poisson_ratio;
  const double lambda = e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
  const double mu = e / (2.0 * (1.0 + nu));
  d_.setZero();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) d_(i, j) = lambda;
    d_(i, i) = lambda + 2.0 * mu;
    d_(i + 3, i + 3) = mu;
  }
}

}  // namespace fedem::fe
