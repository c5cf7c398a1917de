#include "fedem/scene/reference_error.hpp"

#include <algorithm>
#include <cmath>

namespace fedem::scene {

ReferenceError reference_error(const ReferenceSpec& ref, const std::vector<double>& xm, const std::vector<double>& ym) {
  ReferenceError e;
  e.name = ref.name;
  double sum2 = 0.0, scale = 0.0;
  for (double y : ref.y_points) scale = std::max(scale, std::abs(y));
  const std::size_t n = std::min(xm.size(), ym.size());
  for (std::size_t p = 0; p < ref.x_points.size(); ++p) {
    const double x = ref.x_points[p];
    for (std::size_t k = 0; k + 1 < n; ++k) {
      const double a = xm[k], b = xm[k + 1];
      if (!((a <= x && x <= b) || (b <= x && x <= a))) continue;
      const double t = b != a ? (x - a) / (b - a) : 0.0;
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

}  // namespace fedem::scene
