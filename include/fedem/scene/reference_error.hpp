#pragma once
/// Error of a recorded curve against a reference curve, on the reference's x points.
#include <string>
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
/// e.g. force vs clamp displacement, is not re-sorted). Reference points that no segment brackets
/// are not counted.
ReferenceError reference_error(const ReferenceSpec& ref, const std::vector<double>& x_model,
                               const std::vector<double>& y_model);

}  // namespace fedem::scene
