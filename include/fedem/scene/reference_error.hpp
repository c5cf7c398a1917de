#pragma once
/// Error of a recorded curve against a reference curve, on the reference's x points, and the
/// check of a reference's tolerance (references[].tolerance, docs/case_reference.md).
#include <string>
#include <string_view>
#include <vector>

#include "fedem/scene/case_description.hpp"

namespace fedem::scene {

struct ReferenceError {
  std::string name;
  long points = 0;        ///< reference points inside the recorded x range (others are skipped)
  double rms_abs = 0.0;   ///< √(mean (y − y_ref)²), in the unit of y
  double max_abs = 0.0;   ///< max |y − y_ref|
  double rms_rel = 0.0;   ///< rms_abs / max |y_ref| (0 if the reference is all zero)
  double max_rel = 0.0;   ///< max_abs / max |y_ref|
};

/// The model's y at each reference x is linearly interpolated along the recorded sequence
/// (x_model, y_model), taking the first segment that brackets x (a curve recorded in time order,
/// e.g. force vs clamp displacement, is not re-sorted). A segment brackets x also when x lies
/// outside it by at most 1e-9 × max |x_model| (round-off of a recorded x meant to equal the
/// reference's, e.g. the clamp position at a stage end); y is then the segment's end value.
/// Reference points that no segment brackets are not counted.
ReferenceError reference_error(const ReferenceSpec& ref, const std::vector<double>& x_model,
                               const std::vector<double>& y_model);

/// "max_rel", "rms_rel", "max_abs", "rms_abs" (the schema's choices) to the enum and back.
ToleranceMeasure tolerance_measure(std::string_view name);
const char* tolerance_measure_name(ToleranceMeasure m);
/// The value of measure `m` of `e`.
double measured_error(const ReferenceError& e, ToleranceMeasure m);
/// The reference states a tolerance, at least one point was compared and the measure is within
/// it. A reference without tolerance (0) is never "within" (nothing was checked).
bool within_tolerance(const ReferenceSpec& ref, const ReferenceError& e);

}  // namespace fedem::scene
