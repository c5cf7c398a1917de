// sample.generate.method pack | deposit and distribution sieve: keys read into the description,
// bad combinations named by file, key path and line.
#include <gtest/gtest.h>

#include <cmath>

#include <string>

#include "fedem/core/error.hpp"
#include "fedem/io/case_loader.hpp"
#include "fedem/scene/sample_preparation.hpp"

namespace {

using fedem::InputError;
using fedem::io::load_case_text;

// Line numbers below refer to this text.
const std::string kCase =
    "materials:\n"                                                       // 1
    "  particle: {young_modulus: 1.0e8, friction_angle: 30}\n"           // 2
    "sample:\n"                                                          // 3
    "  source: generate\n"                                               // 4
    "  generate:\n"                                                      // 5
    "    method: pack\n"                                                 // 6
    "    box_min: [0, 0, 0]\n"                                           // 7
    "    box_max: [0.05, 0.05, 0.05]\n"                                  // 8
    "    distribution: normal\n"                                         // 9
    "    mean_radius: 2.55e-3\n"                                         // 10
    "    radius_spread: 0.5e-3\n"                                        // 11
    "    pack: {target_porosity: 0.39, initial_friction_factor: 0.5}\n"  // 12
    "stages:\n"                                                          // 13
    "  - name: hold\n";                                                  // 14

std::string error_of(const std::string& text) {
  try {
    load_case_text(text, "case.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto p = text.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  return text.replace(p, from.size(), to);
}

}  // namespace

TEST(SampleGenerationKeys, PackKeysAndTheParticleEstimate) {
  const auto c = load_case_text(kCase, "case.yaml");
  const auto& g = *c.sample->generate;
  EXPECT_EQ(g.method, fedem::scene::PackingMethod::kPack);
  EXPECT_DOUBLE_EQ(g.pack.target_porosity, 0.39);
  EXPECT_DOUBLE_EQ(g.pack.initial_friction_factor, 0.5);
  EXPECT_DOUBLE_EQ(g.pack.jamming_stress, 5e3);  // schema default
  // Estimate: (1 − n) V over the mean sphere volume of diameters N(5.1 mm, 1.0 mm) truncated
  // at ±2σ: E[d³] = μ³ + 3 μ v (symmetric), v = σ² (1 − 2·2 φ(2) / (2 Φ(2) − 1)) = 0.77367 σ².
  const double v = 1e-6 * (1.0 - 4.0 * 0.05399097 / 0.95449974);
  const double mean_volume = 3.14159265358979 / 6.0 * (5.1e-3 * 5.1e-3 * 5.1e-3 + 3.0 * 5.1e-3 * v);
  const double expected = 0.61 * 1.25e-4 / mean_volume;
  EXPECT_NEAR(static_cast<double>(c.sample->particle_count_hint), expected, 1.0);  // rounded up
}

TEST(SampleGenerationKeys, DepositKeys) {
  const auto c = load_case_text(replace(replace(kCase, "method: pack", "method: deposit"),
                                        "    pack: {target_porosity: 0.39, initial_friction_factor: 0.5}\n",
                                        "    deposit: {layers: 3, layer_thickness: 0.01}\n"),
                                "case.yaml");
  const auto& g = *c.sample->generate;
  EXPECT_EQ(g.method, fedem::scene::PackingMethod::kDeposit);
  EXPECT_EQ(g.deposit.layers, 3);
  EXPECT_DOUBLE_EQ(g.deposit.layer_thickness, 0.01);
  EXPECT_TRUE(std::isnan(g.deposit.friction));  // absent: rained with the particle material's friction
}

TEST(SampleGenerationKeys, DepositFrictionAngleIsReadAsTangent) {
  const auto deposit = [&](const std::string& keys) {
    return replace(replace(kCase, "method: pack", "method: deposit"),
                   "    pack: {target_porosity: 0.39, initial_friction_factor: 0.5}\n", "    deposit: {" + keys + "}\n");
  };
  const auto c = load_case_text(deposit("layers: 3, layer_thickness: 0.01, friction_angle: 5"), "case.yaml");
  EXPECT_NEAR(c.sample->generate->deposit.friction, 0.0874886635, 1e-9);  // tan 5°
  EXPECT_DOUBLE_EQ(load_case_text(deposit("layers: 1, friction_angle: 0"), "case.yaml").sample->generate->deposit.friction,
                   0.0);
  // 90° would be a friction without bound: refused with the key's path and line.
  const std::string msg = error_of(deposit("layers: 1, friction_angle: 90"));
  EXPECT_NE(msg.find("sample.generate.deposit.friction_angle"), std::string::npos) << msg;
  EXPECT_NE(msg.find("case.yaml:"), std::string::npos) << msg;
}

TEST(SampleGenerationKeys, SieveCurveIsScaledByTheUpscalingFactor) {
  const auto c = load_case_text(
      replace(kCase, "    distribution: normal\n",
              "    distribution: sieve\n    upscaling: 15\n"
              "    sieve: [{size: 0.2e-3, passing: 0}, {size: 0.34e-3, passing: 50}, {size: 0.5e-3, passing: 100}]\n"),
      "case.yaml");
  const auto sizes = fedem::scene::diameter_distribution(*c.sample->generate);
  EXPECT_DOUBLE_EQ(sizes.min_diameter(), 15 * 0.2e-3);
  EXPECT_DOUBLE_EQ(sizes.max_diameter(), 15 * 0.5e-3);
}

TEST(SampleGenerationKeys, PackWithUniformRadiiNamesPathAndLine) {
  const std::string msg = error_of(replace(kCase, "distribution: normal", "distribution: uniform"));
  EXPECT_NE(msg.find("case.yaml:9: sample.generate.distribution: method pack needs distribution normal or sieve"),
            std::string::npos)
      << msg;
}

TEST(SampleGenerationKeys, BadSieveCurveNamesPathAndLine) {
  const std::string few = error_of(replace(kCase, "    distribution: normal\n",
                                           "    distribution: sieve\n    sieve: [{size: 1.0e-3, passing: 100}]\n"));
  EXPECT_NE(few.find("sample.generate.sieve: distribution: sieve needs a sieve curve of at least two points"),
            std::string::npos)
      << few;
  const std::string order = error_of(replace(
      kCase, "    distribution: normal\n",
      "    distribution: sieve\n    sieve: [{size: 1.0e-3, passing: 0}, {size: 0.5e-3, passing: 100}]\n"));
  EXPECT_NE(order.find("case.yaml:10: sample.generate.sieve: "), std::string::npos) << order;
}
