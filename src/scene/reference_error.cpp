#include "fedem/scene/reference_error.hpp"

#include <algorithm>
#include <cmath>

namespace fedem::scene {

ReferenceError reference_error(const ReferenceSpec& ref, const std::vector<double>& xm, const std::vector<double>& ym) {
  ReferenceError e;
  e.name = ref.name;
  double sum2 = 0.0, scale = 0.0, x_scale = 0.0;
  for (double y : ref.y_points) scale = std::max(scale, std::abs(y));
  const std::size_t n = std::min(xm.size(), ym.size());
  for (std::size_t k = 0; k < n; ++k) x_scale = std::max(x_scale, std::abs(xm[k]));
  const double slack = 1e-9 * x_scale;  // round-off allowance of the bracket test
  for (std::size_t p = 0; p < ref.x_points.size(); ++p) {
    const double x = ref.x_points[p];
    for (std::size_t k = 0; k + 1 < n; ++k) {
      const double lo = std::min(xm[k], xm[k + 1]), hi = std::max(xm[k], xm[k + 1]);
      if (!(lo - slack <= x && x <= hi + slack)) continue;
      const double a = xm[k], b = xm[k + 1];
      const double t = b != a ? std::clamp((x - a) / (b - a), 0.0, 1.0) : 0.0;
      const double y = ym[k] + t * (ym[k + 1] - ym[k]);
      const double d = std::abs(y - ref.y_points[p]);
      sum2 += d * d;
      e.max_abs = std::max(e.max_abs, d);
      ++e.points;
      break;
    }
  }
  if (e.points > 0) e.rms_abs = std::sqrt(sum2 / static_cast<double>(e.points));
  if (scale > 0.0) {
    e.rms_rel = e.rms_abs / scale;
    e.max_rel = e.max_abs / scale;
  }
  return e;
}

ToleranceMeasure tolerance_measure(std::string_view name) {
  if (name == "rms_rel") return ToleranceMeasure::kRmsRel;
  if (name == "max_abs") return ToleranceMeasure::kMaxAbs;
  if (name == "rms_abs") return ToleranceMeasure::kRmsAbs;
  return ToleranceMeasure::kMaxRel;  // the schema admits only these four names
}

const char* tolerance_measure_name(ToleranceMeasure m) {
  switch (m) {
    case ToleranceMeasure::kRmsRel: return "rms_rel";
    case ToleranceMeasure::kMaxAbs: return "max_abs";
    case ToleranceMeasure::kRmsAbs: return "rms_abs";
    case ToleranceMeasure::kMaxRel: break;
  }
  return "max_rel";
}

double measured_error(const ReferenceError& e, ToleranceMeasure m) {
  switch (m) {
    case ToleranceMeasure::kRmsRel: return e.rms_rel;
    case ToleranceMeasure::kMaxAbs: return e.max_abs;
    case ToleranceMeasure::kRmsAbs: return e.rms_abs;
    case ToleranceMeasure::kMaxRel: break;
  }
  return e.max_rel;
}

bool within_tolerance(const ReferenceSpec& ref, const ReferenceError& e) {
  return ref.tolerance > 0.0 && e.points > 0 && measured_error(e, ref.tolerance_measure) <= ref.tolerance;
}

}  // namespace fedem::scene
