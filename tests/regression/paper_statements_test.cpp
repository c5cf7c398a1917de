/// The paper's qualitative findings (§3.3, §4.2), checked on the outputs of the regression runs
/// of cases/ci (tests/regression/CMakeLists.txt runs them first as CTest fixtures and points
/// FEDEM_REGRESSION_DIR at their folders, <dir>/<case>/out.h5). These are statements about
/// fedem's own results, independent of the reference curves: where one stopped holding, the
/// figures printed by the failure say by how much.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "fedem/io/output_reader.hpp"

namespace {

using fedem::io::OutputFile;

/// Output of the regression run of cases/ci/<name>.yaml.
std::string run_output(const std::string& name) {
  const char* dir = std::getenv("FEDEM_REGRESSION_DIR");
  if (dir == nullptr) throw std::runtime_error("FEDEM_REGRESSION_DIR is not set (run this test through ctest)");
  return (std::filesystem::path(dir) / name / "out.h5").string();
}

/// Values of `series` at the stage ends of a run, with the stage index of each.
struct StageEnds {
  std::vector<long> stage;
  std::vector<double> value;
};

StageEnds stage_ends(const OutputFile& f, const std::string& series) {
  const std::vector<double> stage = f.series("stage").values;
  const std::vector<double> v = f.series(series).values;
  StageEnds e;
  for (std::size_t row : fedem::io::stage_end_rows(stage)) {
    e.stage.push_back(static_cast<long>(stage[row]));
    e.value.push_back(v[row]);
  }
  return e;
}

/// Stage-end rows of a pullout run where the clamp has moved (the pull stages; the
/// consolidation ends at zero displacement and zero force).
std::vector<std::size_t> pull_stage_ends(const OutputFile& f) {
  const StageEnds d = stage_ends(f, "clamp_displacement");
  std::vector<std::size_t> rows;
  for (std::size_t k = 0; k < d.value.size(); ++k)
    if (d.value[k] > 1e-4) rows.push_back(k);
  return rows;
}

// §3.3, Fig. 5: the pullout resistance at 93 kPa exceeds that at 49 kPa at every frontal
// displacement. The two CI cases pull in the same increments, so their stage ends pair up.
TEST(PulloutStatements, HigherNormalStressGivesHigherPulloutForce) {
  const OutputFile low(run_output("pullout_49kPa")), high(run_output("pullout_93kPa"));
  const StageEnds d_low = stage_ends(low, "clamp_displacement"), d_high = stage_ends(high, "clamp_displacement");
  const StageEnds f_low = stage_ends(low, "clamp_force_per_width"), f_high = stage_ends(high, "clamp_force_per_width");
  const std::vector<std::size_t> pulls = pull_stage_ends(low);
  ASSERT_GE(pulls.size(), 2u) << "the 49 kPa run has fewer than two pull stages";
  ASSERT_EQ(d_low.value.size(), d_high.value.size()) << "the two runs have different stages";
  for (std::size_t k : pulls) {
    ASSERT_NEAR(d_low.value[k], d_high.value[k], 1e-6) << "stage " << k << " ends at different clamp displacements";
    EXPECT_GT(f_high.value[k], f_low.value[k])
        << "at " << d_low.value[k] * 1e3 << " mm: 93 kPa " << f_high.value[k] << " N/m, 49 kPa " << f_low.value[k] << " N/m";
  }
}

// §3.3, Fig. 8: friction on the grid surface carries more of the pullout force than bearing on
// the transverse members, at every stage (Eq. 13 split, both normal stresses).
TEST(PulloutStatements, FrictionExceedsBearingAtEveryPullStage) {
  for (const std::string name : {"pullout_49kPa", "pullout_93kPa"}) {
    const OutputFile f(run_output(name));
    const StageEnds ff = stage_ends(f, "friction_resistance"), fb = stage_ends(f, "bearing_resistance");
    const std::vector<std::size_t> pulls = pull_stage_ends(f);
    ASSERT_GE(pulls.size(), 2u) << name;
    for (std::size_t k : pulls) {
      EXPECT_GT(ff.value[k], 0.0) << name << " stage " << k << ": no friction resistance";
      EXPECT_GT(ff.value[k], fb.value[k]) << name << " stage " << k << ": F_f " << ff.value[k] << " N, F_bt " << fb.value[k] << " N";
    }
  }
}

// §3.3, Figs. 6 and 7: the grid's horizontal displacement and the members' tensile force P are
// largest at the front (the clamped end) and decrease towards the rear; past the middle of the
// grid P is small. "Small" is read here as below half of the front value (the paper gives no
// number); the CI grid is 6 transverse members (0.16 m) long, so its rear still moves (the
// paper's 0.5 m grid barely does), and only P is held to the "small" reading.
TEST(PulloutStatements, DisplacementAndTensionLargestAtTheFront) {
  for (const std::string name : {"pullout_49kPa", "pullout_93kPa"}) {
    const OutputFile f(run_output(name));
    const long last = f.stage_count() - 1;
    ASSERT_GE(last, 1) << name;
    const fedem::io::OutputProfile p = f.profile("member0", last);
    ASSERT_FALSE(p.s.empty()) << name;
    ASSERT_EQ(p.tension.size(), p.s.size()) << name << ": the profile records no tension";
    const double length = *std::max_element(p.s.begin(), p.s.end());
    // Pull along -x: the displacement towards the pull is -u_x.
    double front_u = 0.0, front_p = 0.0;
    for (std::size_t k = 0; k < p.s.size(); ++k)
      if (p.s[k] == 0.0) {
        front_u = std::max(front_u, -p.u(k, 0));
        if (std::isfinite(p.tension[k])) front_p = std::max(front_p, p.tension[k]);
      }
    ASSERT_GT(front_u, 0.0) << name << ": the front did not move towards the pull";
    ASSERT_GT(front_p, 0.0) << name << ": no tension at the front";
    for (std::size_t k = 0; k < p.s.size(); ++k) {
      EXPECT_LE(-p.u(k, 0), front_u + 1e-12) << name << " at s = " << p.s[k] << " m";
      if (!std::isfinite(p.tension[k])) continue;
      // Round-off allowance: node planes that cut the same elements give P equal to the last bits.
      EXPECT_LE(p.tension[k], front_p * (1.0 + 1e-9)) << name << " at s = " << p.s[k] << " m";
      if (p.s[k] > 0.5 * length) {
        EXPECT_LT(p.tension[k], 0.5 * front_p)
            << name << " at s = " << p.s[k] << " m: P " << p.tension[k] << " N against " << front_p << " N at the front";
      }
    }
  }
}

/// Stage ends of a footing run where the footing presses on the sand (the loading stages; the
/// settle stage ends with the footing clear of it, at zero pressure).
std::vector<std::size_t> loading_stage_ends(const OutputFile& f) {
  const StageEnds q = stage_ends(f, "footing_pressure");
  std::vector<std::size_t> rows;
  for (std::size_t k = 0; k < q.value.size(); ++k)
    if (q.value[k] > 0.0) rows.push_back(k);
  return rows;
}

// §4.2, Figs. 12-13: with two grid layers under the footing, the upper one deflects and
// stretches more than the lower, at every pressure. Holds since session 13's rain_through
// placement (the sand above each grid rained through it): upper 8.34 / 10.41 mm and 3.10 / 4.54
// MPa against lower 5.23 / 6.79 mm and 1.68 / 2.94 MPa at 15 / 30 kPa. A known miss from session
// 8 to 12 with the split placement (sand rained onto a smooth plane at each grid's face, a loose
// band at each grid): the upper grid deflected more (12.62 / 14.29 mm against 6.73 / 7.29 mm) but
// was stretched less (0.22 / 0.41 MPa against 1.70 / 2.41), sinking with the loose slab it lay in.
TEST(FootingStatements, UpperLayerDeflectsAndStretchesMore) {
  const OutputFile f(run_output("footing_N2"));
  const std::vector<std::size_t> loads = loading_stage_ends(f);
  ASSERT_GE(loads.size(), 2u) << "footing_N2 has fewer than two loading stages";
  const StageEnds d_up = stage_ends(f, "layer0_max_deflection"), d_low = stage_ends(f, "layer1_max_deflection");
  const StageEnds t_up = stage_ends(f, "layer0_max_tension"), t_low = stage_ends(f, "layer1_max_tension");
  for (std::size_t k : loads) {
    EXPECT_GT(d_up.value[k], d_low.value[k])
        << "stage " << k << ": deflection upper " << d_up.value[k] << " m, lower " << d_low.value[k] << " m";
    EXPECT_GT(t_up.value[k], t_low.value[k])
        << "stage " << k << ": σ_xx upper " << t_up.value[k] << " Pa, lower " << t_low.value[k] << " Pa";
  }
}

/// The three footing runs. The paper compares them "at the same pressure": the loading stages
/// compared are those every run of the comparison ended holding N = 1's pressure (within 5 %:
/// the servo holds its target to 2 %). A run that failed in a stage (its pressure fell: the
/// paper-scale N = 0 ended its 75 kPa increment at 57.7 kPa, 36 mm) or ended before it
/// (footing.max_settlement) stops that comparison there; the dropped stages are printed.
struct FootingRuns {
  OutputFile n0{run_output("footing_N0")}, n1{run_output("footing_N1")}, n2{run_output("footing_N2")};

  std::vector<std::size_t> held_loads(const std::vector<const OutputFile*>& runs) const {
    const StageEnds q1 = stage_ends(n1, "footing_pressure");
    std::vector<StageEnds> q;
    for (const OutputFile* r : runs) q.push_back(stage_ends(*r, "footing_pressure"));
    std::vector<std::size_t> out;
    for (std::size_t k : loading_stage_ends(n1)) {
      const bool held = std::all_of(q.begin(), q.end(), [&](const StageEnds& e) {
        return k < e.value.size() && std::abs(e.value[k] - q1.value[k]) <= 0.05 * q1.value[k];
      });
      if (!held) {
        std::cout << "stages from " << k << " on not compared: a run did not hold " << q1.value[k] << " Pa there\n";
        break;
      }
      out.push_back(k);
    }
    return out;
  }
};

// §4.2, Fig. 11: "N = 2 settles less than N = 1, which settles less than N = 0, at the same
// pressure". KNOWN MISS, registered WILL_FAIL in CMakeLists.txt. The CI runs (n = 1, seed 6,
// 30× D50, rain_through since session 13) settle 2.12 / 4.25 mm (N = 0), 3.36 / 6.47 (N = 1) and
// 9.04 / 11.15 (N = 2) at 15 / 30 kPa: the order is reversed. With split (sessions 8-12) it was
// 3.52 / 4.92 and 12.25 / 14.12 for N = 1 and 2. Most of the reversal came from the split
// placement's loose band at each grid; at the paper's 20× in the CI box, rain_through brings the
// three-seed means at 30 kPa within 10 % of each other (N0 4.61, N1 4.73, N2 5.05 mm;
// docs/regression.md, "the sand at the grids"). At 30× the 15 mm spheres fill the apertures
// poorly, and the CI box's end walls hold N = 0's failure wedges in (session 9). Not tuned to
// pass; drop WILL_FAIL once it holds.
TEST(FootingSettlementOrder, MoreGridLayersSettleLess) {
  const FootingRuns r;
  const std::vector<std::size_t> loads = r.held_loads({&r.n0, &r.n1, &r.n2});
  ASSERT_GE(loads.size(), 2u) << "the three footing runs held the same pressure in fewer than two stages";
  const StageEnds s0 = stage_ends(r.n0, "footing_settlement"), s1 = stage_ends(r.n1, "footing_settlement"),
                  s2 = stage_ends(r.n2, "footing_settlement");
  for (std::size_t k : loads) {
    EXPECT_LT(s1.value[k], s0.value[k]) << "stage " << k << ": N = 1 " << s1.value[k] << " m, N = 0 " << s0.value[k] << " m";
    EXPECT_LT(s2.value[k], s1.value[k]) << "stage " << k << ": N = 2 " << s2.value[k] << " m, N = 1 " << s1.value[k] << " m";
  }
}

// §4.2, Fig. 13: the grid of N = 1 deflects and stretches more than the (upper) grid of N = 2.
// KNOWN MISS, registered WILL_FAIL. In the CI runs (rain_through, session 13) the N = 2 upper
// grid deflects and stretches more: 8.34 / 10.41 mm against 5.43 / 9.73 mm, and 3.10 / 4.54 MPa
// against 0.50 / 2.46 MPa at 15 / 30 kPa. With split (session 8) it deflected more (12.62 /
// 14.29 mm against 4.71 / 6.36) and the N = 1 grid was stretched more (1.31 / 2.45 MPa against
// 0.22 / 0.41). At 20× in the CI box with rain_through, seed 6, the N = 1 grid deflects more
// (4.57 / 5.53 against 3.97 / 5.35 mm) and is stretched more at 15 kPa, less at 30 (1.23 / 2.23
// against 0.76 / 2.37 MPa). Drop WILL_FAIL once it holds.
TEST(FootingGridOrder, OneGridDeflectsAndStretchesMoreThanTwo) {
  const FootingRuns r;
  const std::vector<std::size_t> loads = r.held_loads({&r.n1, &r.n2});
  ASSERT_GE(loads.size(), 2u) << "the N = 1 and 2 runs held the same pressure in fewer than two stages";
  const StageEnds d1 = stage_ends(r.n1, "layer0_max_deflection"), d2 = stage_ends(r.n2, "layer0_max_deflection");
  const StageEnds t1 = stage_ends(r.n1, "layer0_max_tension"), t2 = stage_ends(r.n2, "layer0_max_tension");
  for (std::size_t k : loads) {
    EXPECT_GT(d1.value[k], d2.value[k]) << "stage " << k << ": deflection N = 1 " << d1.value[k] << " m, N = 2 " << d2.value[k] << " m";
    EXPECT_GT(t1.value[k], t2.value[k]) << "stage " << k << ": σ_xx N = 1 " << t1.value[k] << " Pa, N = 2 " << t2.value[k] << " Pa";
  }
}

// §3.1: the particle parameters of Table 1 were chosen so that a numerical drained triaxial test
// of the pullout sand gives the laboratory peak friction angle, 29.9°; η_r, which the paper does
// not give, was calibrated the same way (cases/triaxial_pullout_sand.yaml). Checked on that full
// calibration cell (100 × 100 × 200 mm, 16,191 spheres at 15× D50, σ3 = 49 kPa; about 5 CPU
// minutes), not on the CI cube: the cube (10 diameters a side) peaks about 2° lower than the
// full cell with the same parameters (2.0° at η_r = 0.1, 1.8° at 0.05, seed 1), a size effect of the
// smooth-walled cube. Tolerance 1°: two samples of the full cell peak at 29.7° and 29.5° (seeds
// 1 and 2), and another build's round-off gives another equivalent sample.
TEST(TriaxialStatements, PeakFrictionAngleMatchesThePapersCalibration) {
  const OutputFile f(run_output("full_triaxial_pullout_sand"));
  const std::vector<double> phi = f.series("friction_angle").values;
  ASSERT_FALSE(phi.empty());
  const double peak = *std::max_element(phi.begin(), phi.end());
  EXPECT_NEAR(peak, 29.9, 1.0) << "peak mobilised friction angle " << peak << "°";
}

// §4.1: the particle parameters of Table 2 were chosen so that a numerical direct shear test of
// the footing sand gives the laboratory peak friction angle, 41° (D_r 70 %). fedem's CI direct
// shear (cases/ci/direct_shear_footing_sand.yaml: a 150 mm box of 2238 deposited spheres at
// 20× D50, σ_n = 50 kPa, η_r = 0.1) must reproduce it within 2° (twice the accuracy asked of the
// triaxial calibration above, for a cell half its size). The parameter calibrated is the
// raining friction (tan 5° while the sand is rained and settles, then Table 2's 0.68): chosen by a
// sweep on this CI box, confirmed on the full 300 mm box (40.7°; cases/direct_shear_footing_sand.yaml).
// Measured here 41.4° (seed 1) and 41.5° (seed 2). Until session 8 the sand was rained with its
// full friction and this was a known miss (37.7°; the full box 33.2°).
TEST(DirectShearStatements, PeakFrictionAngleMatchesThePapersCalibration) {
  const OutputFile f(run_output("direct_shear_footing_sand"));
  const std::vector<double> phi = f.series("shear_friction_angle").values;
  ASSERT_FALSE(phi.empty());
  const double peak = *std::max_element(phi.begin(), phi.end());
  EXPECT_NEAR(peak, 41.0, 2.0) << "peak mobilised friction angle " << peak << "°";
}

}  // namespace
