#include "fedem/fe/elastic_material.hpp"

#include <gtest/gtest.h>

#include "fedem/core/error.hpp"

using namespace fedem::fe;

TEST(ElasticMaterial, UniaxialStressStateGivesHookesLaw) {
  const double e = 2.8e9, nu = 0.3, sigma = 1.0e6;
  const ElasticMaterial m(e, nu);
  // Uniaxial stress σ_xx: ε_xx = σ/E, ε_yy = ε_zz = −ν σ/E (independent textbook answer).
  Voigt6 strain;
  strain << sigma / e, -nu * sigma / e, -nu * sigma / e, 0, 0, 0;
  const Voigt6 stress = m.elasticity_matrix() * strain;
  EXPECT_NEAR(stress(0), sigma, 1e-9 * sigma);
  for (int i = 1; i < 6; ++i) EXPECT_NEAR(stress(i), 0.0, 1e-9 * sigma);
}

TEST(ElasticMaterial, ShearUsesEngineeringStrain) {
  const ElasticMaterial m(210e9, 0.25);
  const double g = 210e9 / 2.5;
  for (int i = 3; i < 6; ++i) {
    Voigt6 gamma = Voigt6::Zero();
    gamma(i) = 1e-4;  // engineering shear γ: τ = G γ
    EXPECT_NEAR((m.elasticity_matrix() * gamma)(i), g * 1e-4, 1e-6 * g * 1e-4);
  }
  EXPECT_DOUBLE_EQ(m.shear_modulus(), g);
}

TEST(ElasticMaterial, RejectsOutOfRangeParameters) {
  EXPECT_THROW(ElasticMaterial(0.0, 0.3), fedem::InputError);
  EXPECT_THROW(ElasticMaterial(-1.0, 0.3), fedem::InputError);
  EXPECT_THROW(ElasticMaterial(1e9, 0.5), fedem::InputError);
  EXPECT_THROW(ElasticMaterial(1e9, -0.1), fedem::InputError);
  EXPECT_THROW(ElasticMaterial(1e9, 0.3, -1.0), fedem::InputError);
  EXPECT_NO_THROW(ElasticMaterial(1e9, 0.0, 0.0));
  EXPECT_NO_THROW(ElasticMaterial(1e9, 0.499, 900.0));
}
