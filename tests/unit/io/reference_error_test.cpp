// Error of a recorded curve against a reference curve (fedem/scene/reference_error.hpp) and the
// tolerance check the regression tests rely on; answers computed by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "fedem/scene/reference_error.hpp"

namespace fedem::scene {
namespace {

ReferenceSpec line_reference(std::vector<double> x, std::vector<double> y) {
  ReferenceSpec r;
  r.name = "ref";
  r.x_points = std::move(x);
  r.y_points = std::move(y);
  return r;
}

TEST(ReferenceError, InterpolatesAlongTheRecordingAndSkipsPointsOutsideIt) {
  // Model y = 2x recorded at x = 0.1, 0.2, 0.4; reference y = 2x + 0.1 at 0.15 and 0.3, and one
  // point at 0.5 outside the recording.
  const ReferenceSpec r = line_reference({0.15, 0.3, 0.5}, {0.4, 0.7, 1.1});
  const ReferenceError e = reference_error(r, {0.1, 0.2, 0.4}, {0.2, 0.4, 0.8});
  EXPECT_EQ(e.points, 2);
  EXPECT_NEAR(e.max_abs, 0.1, 1e-12);
  EXPECT_NEAR(e.rms_abs, 0.1, 1e-12);
  EXPECT_NEAR(e.max_rel, 0.1 / 1.1, 1e-12);  // relative to max |y_ref| over all its points
}

TEST(ReferenceError, PointEqualToARecordedEndUpToRoundOffIsCompared) {
  // A stage-end x computed as 0.0025 + 0.0025 + 0.0025 differs from the literal 0.0075 in the
  // last bits; the reference point there must still be compared, with the end value.
  const double x_end = 0.0025 + 0.0025 + 0.0025;
  const double x_above = std::nextafter(std::nextafter(x_end, 1.0), 1.0);  // 2 ulp beyond the record
  const ReferenceSpec r = line_reference({0.0025, x_above}, {1.0, 3.0});
  const ReferenceError e = reference_error(r, {0.0025, 0.005, x_end}, {1.0, 2.0, 3.0});
  EXPECT_EQ(e.points, 2);
  EXPECT_NEAR(e.max_abs, 0.0, 1e-12);
  // A real gap is not bridged: 1e-6 beyond the last record is outside.
  const ReferenceError outside = reference_error(line_reference({0.0075 + 1e-6, 0.0025}, {3.0, 1.0}),
                                                 {0.0025, 0.005, x_end}, {1.0, 2.0, 3.0});
  EXPECT_EQ(outside.points, 1);
}

TEST(ReferenceError, ToleranceCheckUsesTheNamedMeasure) {
  ReferenceSpec r = line_reference({0.15, 0.3}, {0.4, 1.0});
  const ReferenceError e = reference_error(r, {0.1, 0.2, 0.4}, {0.2, 0.4, 0.8});
  // Errors 0.1 and 0.4: max_abs 0.4, rms_abs √((0.01 + 0.16) / 2), max_rel 0.4, rms_rel rms_abs / 1.
  const double rms = std::sqrt(0.17 / 2.0);
  EXPECT_NEAR(measured_error(e, ToleranceMeasure::kMaxAbs), 0.4, 1e-12);
  EXPECT_NEAR(measured_error(e, ToleranceMeasure::kRmsAbs), rms, 1e-12);
  EXPECT_NEAR(measured_error(e, ToleranceMeasure::kMaxRel), 0.4, 1e-12);
  EXPECT_NEAR(measured_error(e, ToleranceMeasure::kRmsRel), rms, 1e-12);
  r.tolerance = 0.35;
  r.tolerance_measure = ToleranceMeasure::kRmsAbs;  // 0.2915 ≤ 0.35
  EXPECT_TRUE(within_tolerance(r, e));
  r.tolerance_measure = ToleranceMeasure::kMaxAbs;  // 0.4 > 0.35
  EXPECT_FALSE(within_tolerance(r, e));
}

TEST(ReferenceError, NothingComparedOrNoToleranceIsNeverWithin) {
  ReferenceSpec r = line_reference({5.0, 6.0}, {1.0, 1.0});
  r.tolerance = 1.0;
  const ReferenceError none = reference_error(r, {0.0, 1.0}, {1.0, 1.0});
  EXPECT_EQ(none.points, 0);
  EXPECT_FALSE(within_tolerance(r, none));  // zero error on zero points is not a pass
  ReferenceSpec untoleranced = line_reference({0.5, 1.0}, {1.0, 1.0});
  const ReferenceError exact = reference_error(untoleranced, {0.0, 1.0}, {1.0, 1.0});
  EXPECT_EQ(exact.points, 2);
  EXPECT_FALSE(within_tolerance(untoleranced, exact));  // nothing was asked to be checked
}

TEST(ReferenceError, MeasureNamesRoundTrip) {
  for (ToleranceMeasure m : {ToleranceMeasure::kMaxRel, ToleranceMeasure::kRmsRel, ToleranceMeasure::kMaxAbs,
                             ToleranceMeasure::kRmsAbs})
    EXPECT_EQ(tolerance_measure(tolerance_measure_name(m)), m);
}

}  // namespace
}  // namespace fedem::scene
