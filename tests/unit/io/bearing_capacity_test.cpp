// Ultimate bearing capacity criteria (fedem/scene/bearing_capacity.hpp) on synthetic
// pressure-settlement curves whose answer is known in closed form.
#include "fedem/scene/bearing_capacity.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using fedem::scene::BearingCapacity;
using fedem::scene::FootingRecord;
using fedem::scene::PressureIncrement;

/// q(s) = q_p (s/s_p) exp(1 − s/s_p): rises to its single maximum q_p at s = s_p, then falls
/// (to 0.74 q_p at 2 s_p). Sampled every ds from 0 to s_end, s_p on a sample point.
std::vector<FootingRecord> peaked_curve(double q_p, double s_p, double s_end, double ds, int stage = 1) {
  std::vector<FootingRecord> c;
  for (int k = 0; k * ds <= s_end * (1.0 + 1e-12); ++k) {
    const double s = k * ds;
    c.push_back({stage, s, q_p * (s / s_p) * std::exp(1.0 - s / s_p)});
  }
  return c;
}

TEST(BearingCapacity, PeakFollowedByADropIsTheUltimateCapacity) {
  const auto curve = peaked_curve(120e3, 6e-3, 12e-3, 0.5e-3);
  const auto b = fedem::scene::peak_bearing_capacity(curve, 0.05);
  ASSERT_TRUE(b.has_value());
  EXPECT_EQ(b->criterion, BearingCapacity::Criterion::kPeak);
  EXPECT_NEAR(b->pressure, 120e3, 1e-9 * 120e3);
  EXPECT_NEAR(b->settlement, 6e-3, 1e-15);
  EXPECT_EQ(b->stage, 1);
}

TEST(BearingCapacity, PeakNeedsTheStatedDrop) {
  // Past the peak q(s)/q_p = x e^(1−x), x = s/s_p: at x = 1.5 it is 0.9098. A curve that ends
  // there has fallen 9 %: a failure for a 5 % drop, not for a 10 % drop.
  const auto curve = peaked_curve(100e3, 4e-3, 6e-3, 0.25e-3);
  EXPECT_NEAR(curve.back().pressure / 100e3, 1.5 * std::exp(-0.5), 1e-12);
  EXPECT_TRUE(fedem::scene::peak_bearing_capacity(curve, 0.05).has_value());
  EXPECT_FALSE(fedem::scene::peak_bearing_capacity(curve, 0.10).has_value());
}

TEST(BearingCapacity, RisingOrLevellingCurveShowsNoFailure) {
  // Hyperbolic (Kondner) curve q = s / (a + b s): rises towards 1/b without a peak.
  std::vector<FootingRecord> rising;
  for (int k = 0; k <= 100; ++k) {
    const double s = k * 0.2e-3;
    rising.push_back({1, s, s / (1e-7 + s / 150e3)});
  }
  EXPECT_FALSE(fedem::scene::peak_bearing_capacity(rising, 0.05).has_value());
  // A plateau with ±2 % scatter after its highest point stays within a 5 % drop.
  std::vector<FootingRecord> plateau = rising;
  const double top = rising.back().pressure;
  for (int k = 1; k <= 40; ++k) plateau.push_back({2, 20e-3 + k * 0.2e-3, top * (k % 2 ? 0.98 : 1.0)});
  EXPECT_FALSE(fedem::scene::peak_bearing_capacity(plateau, 0.05).has_value());
  EXPECT_FALSE(fedem::scene::peak_bearing_capacity({}, 0.05).has_value());
}

TEST(BearingCapacity, ScatterBeforeThePeakDoesNotCount) {
  // Falls of 20 % before the highest point, then a rise to the peak and a 6 % fall after it.
  const std::vector<FootingRecord> c = {{1, 1e-3, 50e3}, {1, 2e-3, 40e3}, {1, 3e-3, 80e3}, {1, 4e-3, 64e3},
                                        {2, 5e-3, 100e3}, {2, 6e-3, 97e3}, {2, 7e-3, 94e3}};
  const auto b = fedem::scene::peak_bearing_capacity(c, 0.05);
  ASSERT_TRUE(b.has_value());
  EXPECT_DOUBLE_EQ(b->pressure, 100e3);
  EXPECT_DOUBLE_EQ(b->settlement, 5e-3);
  EXPECT_EQ(b->stage, 2);
}

TEST(BearingCapacity, PressureControlledMonotoneCurveShowsNoFailure) {
  // Every increment held within its servo tolerance, settlements growing: no failure.
  std::vector<PressureIncrement> inc;
  for (int k = 1; k <= 6; ++k) {
    const double q = 15e3 * k;
    inc.push_back({k, q, q * (1.0 - 0.01), 2e-3 * k * k, 0.02});
  }
  EXPECT_FALSE(fedem::scene::runaway_bearing_capacity(inc).has_value());
}

TEST(BearingCapacity, PressureControlledRunawayIsBracketedByTheIncrements) {
  // 15, 30, 45 kPa held; 60 kPa ends at 41 kPa (the footing plunging at its speed cap).
  const std::vector<PressureIncrement> inc = {{1, 15e3, 15e3, 5e-3, 0.02},
                                              {2, 30e3, 29.9e3, 7e-3, 0.02},
                                              {3, 45e3, 45.1e3, 10e-3, 0.02},
                                              {4, 60e3, 41e3, 37e-3, 0.02},
                                              {5, 75e3, 40e3, 60e-3, 0.02}};
  const auto b = fedem::scene::runaway_bearing_capacity(inc);
  ASSERT_TRUE(b.has_value());
  EXPECT_EQ(b->criterion, BearingCapacity::Criterion::kRunaway);
  EXPECT_DOUBLE_EQ(b->pressure, 45.1e3);
  EXPECT_DOUBLE_EQ(b->settlement, 10e-3);
  EXPECT_EQ(b->stage, 3);
  EXPECT_EQ(b->failed_stage, 4);
  EXPECT_DOUBLE_EQ(b->failed_pressure, 60e3);
  // The servo tolerance is the line: 2.5 % short of 60 kPa is a failure at 2 %, held at 3 %.
  std::vector<PressureIncrement> near = {{1, 60e3, 58.5e3, 9e-3, 0.02}};
  EXPECT_TRUE(fedem::scene::runaway_bearing_capacity(near).has_value());
  near[0].tolerance = 0.03;
  EXPECT_FALSE(fedem::scene::runaway_bearing_capacity(near).has_value());
  // A first increment not carried: nothing held, q_u < its target.
  const auto first = fedem::scene::runaway_bearing_capacity({{2, 15e3, 3e3, 30e-3, 0.02}});
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(first->stage, -1);
  EXPECT_DOUBLE_EQ(first->pressure, 0.0);
  EXPECT_EQ(first->failed_stage, 2);
}

/// A footing case of `stages` (names only matter for the actions).
fedem::scene::CaseDescription footing_case(const std::vector<fedem::scene::FootingAction>& actions) {
  fedem::scene::CaseDescription c;
  c.footing = fedem::scene::FootingSpec{};
  c.stages.push_back({});  // stage 0: settle, no footing action
  for (const auto& a : actions) {
    fedem::scene::StageSpec s;
    s.footing = a;
    c.stages.push_back(s);
  }
  return c;
}

TEST(BearingCapacity, RunPicksTheCriterionByTheStagesControl) {
  // Displacement control: stage 0 (settle, ignored even with a higher reading), stage 1 pushed.
  const auto curve = peaked_curve(80e3, 3e-3, 8e-3, 0.5e-3);
  std::vector<double> stage = {0, 0}, s = {0, 0}, q = {0, 500e3};
  for (const FootingRecord& r : curve) {
    stage.push_back(1);
    s.push_back(r.settlement);
    q.push_back(r.pressure);
  }
  fedem::scene::FootingAction push;
  push.velocity = 0.01;
  const auto by_peak = fedem::scene::ultimate_bearing_capacity(footing_case({push}), stage, s, q);
  ASSERT_TRUE(by_peak.has_value());
  EXPECT_EQ(by_peak->criterion, BearingCapacity::Criterion::kPeak);
  EXPECT_NEAR(by_peak->pressure, 80e3, 1e-9 * 80e3);
  EXPECT_NEAR(by_peak->settlement, 3e-3, 1e-15);

  // Pressure control: only the stage-end records count (the ramp up to each target does not).
  fedem::scene::FootingAction p1, p2;
  p1.pressure = 20e3;
  p2.pressure = 40e3;
  const std::vector<double> st = {0, 1, 1, 1, 2, 2, 2}, se = {0, 1e-3, 2e-3, 2.1e-3, 3e-3, 9e-3, 20e-3},
                            qe = {0, 5e3, 19e3, 20e3, 30e3, 35e3, 33e3};
  const auto by_runaway = fedem::scene::ultimate_bearing_capacity(footing_case({p1, p2}), st, se, qe);
  ASSERT_TRUE(by_runaway.has_value());
  EXPECT_EQ(by_runaway->criterion, BearingCapacity::Criterion::kRunaway);
  EXPECT_DOUBLE_EQ(by_runaway->pressure, 20e3);
  EXPECT_EQ(by_runaway->stage, 1);
  EXPECT_EQ(by_runaway->failed_stage, 2);
  // The same records with both increments carried: none.
  std::vector<double> qh = qe;
  qh.back() = 40e3;
  EXPECT_FALSE(fedem::scene::ultimate_bearing_capacity(footing_case({p1, p2}), st, se, qh).has_value());
  // Without a footing there is no bearing capacity.
  fedem::scene::CaseDescription no_footing = footing_case({p1, p2});
  no_footing.footing.reset();
  EXPECT_FALSE(fedem::scene::ultimate_bearing_capacity(no_footing, st, se, qe).has_value());
}

}  // namespace
