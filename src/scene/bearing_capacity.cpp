#include "fedem/scene/bearing_capacity.hpp"

#include <algorithm>
#include <cstddef>

namespace fedem::scene {

const char* criterion_name(BearingCapacity::Criterion c) {
  return c == BearingCapacity::Criterion::kPeak ? "peak" : "runaway";
}

std::optional<BearingCapacity> peak_bearing_capacity(const std::vector<FootingRecord>& curve, double drop) {
  if (curve.empty()) return std::nullopt;
  std::size_t peak = 0;
  for (std::size_t k = 1; k < curve.size(); ++k)
    if (curve[k].pressure > curve[peak].pressure) peak = k;  // the first of equal maxima
  const double q_peak = curve[peak].pressure;
  if (!(q_peak > 0.0)) return std::nullopt;
  for (std::size_t k = peak + 1; k < curve.size(); ++k)
    if (curve[k].pressure <= (1.0 - drop) * q_peak) {
      BearingCapacity b;
      b.criterion = BearingCapacity::Criterion::kPeak;
      b.pressure = q_peak;
      b.settlement = curve[peak].settlement;
      b.stage = curve[peak].stage;
      return b;
    }
  return std::nullopt;  // still rising, or levelled off within the drop
}

std::optional<BearingCapacity> runaway_bearing_capacity(const std::vector<PressureIncrement>& increments) {
  BearingCapacity b;
  b.criterion = BearingCapacity::Criterion::kRunaway;
  for (const PressureIncrement& inc : increments) {
    if (inc.pressure < (1.0 - inc.tolerance) * inc.target) {
      b.failed_stage = inc.stage;
      b.failed_pressure = inc.target;
      return b;
    }
    if (inc.pressure >= b.pressure) {  // held: the largest carried so far
      b.pressure = inc.pressure;
      b.settlement = inc.settlement;
      b.stage = inc.stage;
    }
  }
  return std::nullopt;  // every increment carried
}

std::optional<BearingCapacity> ultimate_bearing_capacity(const CaseDescription& c, const std::vector<double>& stage,
                                                         const std::vector<double>& settlement,
                                                         const std::vector<double>& pressure) {
  if (!c.footing) return std::nullopt;
  const std::size_t n = std::min({stage.size(), settlement.size(), pressure.size()});
  auto action = [&](int k) -> const FootingAction* {
    if (k < 0 || k >= static_cast<int>(c.stages.size())) return nullptr;
    const auto& f = c.stages[static_cast<std::size_t>(k)].footing;
    return f ? &*f : nullptr;
  };
  std::vector<FootingRecord> curve;
  std::vector<PressureIncrement> increments;
  for (std::size_t row = 0; row < n; ++row) {
    const int k = static_cast<int>(stage[row]);
    const FootingAction* a = action(k);
    if (a == nullptr) continue;
    if (a->velocity) curve.push_back({k, settlement[row], pressure[row]});
    const bool stage_end = row + 1 == n || static_cast<int>(stage[row + 1]) != k;
    if (a->pressure && stage_end)
      increments.push_back({k, *a->pressure, pressure[row], settlement[row],
                            c.stages[static_cast<std::size_t>(k)].tolerances.servo_stress});
  }
  const std::optional<BearingCapacity> peak = peak_bearing_capacity(curve, c.footing->peak_drop);
  const std::optional<BearingCapacity> runaway = runaway_bearing_capacity(increments);
  if (peak && runaway) return peak->stage <= runaway->failed_stage ? peak : runaway;
  return peak ? peak : runaway;
}

}  // namespace fedem::scene
