#pragma once
/// Ultimate bearing capacity q_u of a footing from its pressure–settlement curve (paper §4.2,
/// Fig. 11; the definition and its sources: docs/bearing_capacity.md). The criterion follows how
/// the stages load the footing:
///
///  - displacement control (stages[].footing.velocity): q_u is the peak of the curve, reported
///    only if the pressure later falls to (1 − drop) q_peak or below (general shear failure: a
///    peak, then softening). A curve that still rises at its end, or levels off within the drop,
///    shows no failure.
///  - pressure control (stages[].footing.pressure): every increment is held, so the curve cannot
///    fall; failure is the first increment the footing cannot carry: at the end of its stage the
///    base pressure is below the target by more than the stage's servo tolerance (the servo wall
///    advancing as fast as the sand gives way: the settlement runs away instead of coming to
///    rest). q_u is the largest pressure carried before it (the largest measured end pressure of
///    the held increments; 0 if the first increment fails), below the failed increment's target.
///
/// No criterion reports a value for a curve that shows no failure (std::nullopt).
#include <optional>
#include <vector>

#include "fedem/scene/case_description.hpp"

namespace fedem::scene {

struct BearingCapacity {
  enum class Criterion { kPeak, kRunaway };
  Criterion criterion = Criterion::kPeak;
  double pressure = 0.0;    ///< q_u [Pa]
  double settlement = 0.0;  ///< settlement at q_u [m]
  int stage = -1;           ///< stage of q_u (the peak's, or the last held increment's; −1: none held)
  int failed_stage = -1;    ///< kRunaway: the first increment not carried
  double failed_pressure = 0.0;  ///< kRunaway: its target, an upper bound of q_u [Pa]
};

/// "peak" or "runaway".
const char* criterion_name(BearingCapacity::Criterion c);

/// One record of a displacement-controlled curve.
struct FootingRecord {
  int stage = 0;
  double settlement = 0.0;  ///< [m]
  double pressure = 0.0;    ///< [Pa]
};

/// Peak criterion on records in recording order; `drop` in (0, 1) is the fall after the peak,
/// as a fraction of it, that makes the peak a failure.
std::optional<BearingCapacity> peak_bearing_capacity(const std::vector<FootingRecord>& curve, double drop);

/// The end of one pressure-controlled stage.
struct PressureIncrement {
  int stage = 0;
  double target = 0.0;      ///< the stage's footing pressure [Pa]
  double pressure = 0.0;    ///< measured at its end [Pa]
  double settlement = 0.0;  ///< at its end [m]
  double tolerance = 0.0;   ///< the stage's relative servo stress tolerance [-]
};

/// Run-away criterion on the increments in stage order.
std::optional<BearingCapacity> runaway_bearing_capacity(const std::vector<PressureIncrement>& increments);

/// q_u of a run of `c` from its recorded stage index, footing settlement and footing pressure
/// (equal lengths, every stage end recorded): the peak criterion on the records of the velocity
/// stages, the run-away criterion on the ends of the pressure stages; if both find a failure,
/// the one reached first (by stage). Nullopt without a footing or without failure.
std::optional<BearingCapacity> ultimate_bearing_capacity(const CaseDescription& c, const std::vector<double>& stage,
                                                         const std::vector<double>& settlement,
                                                         const std::vector<double>& pressure);

}  // namespace fedem::scene
