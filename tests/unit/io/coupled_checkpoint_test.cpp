// Checkpoints of coupled scenes through the library's API: a run stopped between two FE steps,
// saved to a checkpoint file, read back and restored into a freshly built scene continues bit
// for bit as the uninterrupted run (particles, FE nodes, facet contacts with their histories,
// every recorded series value). The saved facet contact histories are shown to matter: a
// restore with them zeroed ends elsewhere. Every field of the three solver states survives the
// file bit for bit, a file of another layout is refused, and the field lists' guard sees a
// member missing from a list.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "fedem/core/error.hpp"
#include "fedem/core/saved_fields.hpp"
#include "fedem/io/case_loader.hpp"
#include "fedem/io/checkpoint.hpp"
#include "fedem/scene/scene.hpp"
#include "fedem/scene/stage_runner.hpp"
#include "unit/io/small_coupled_case.hpp"

namespace {

namespace scene = fedem::scene;
using fedem::Vec3;

struct MemoryRecorder : scene::Recorder {
  std::vector<std::vector<double>> rows;
  std::vector<scene::StageResult> stages;
  void record(const std::vector<double>& row) override { rows.push_back(row); }
  void stage_end(int, const scene::StageResult& r, const scene::Scene&, bool) override { stages.push_back(r); }
};

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool same_bits(const Vec3& a, const Vec3& b) { return std::memcmp(a.data(), b.data(), 3 * sizeof(double)) == 0; }

/// A case file and its sample in a fresh folder, loaded with its sample data.
class CoupledCase {
 public:
  explicit CoupledCase(long press_steps = 800, long pull_steps = 1600) {
    dir_ = std::filesystem::temp_directory_path() / ("fedem_coupled_checkpoint_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    std::ofstream(dir_ / "sample.txt") << fedem::test::small_coupled_sample();
    std::ofstream(dir_ / "case.yaml") << fedem::test::small_coupled_case("sample.txt", press_steps, pull_steps);
    description = fedem::io::load_case((dir_ / "case.yaml").string());
    fedem::io::read_sample_data(description);
  }
  ~CoupledCase() { std::filesystem::remove_all(dir_); }
  [[nodiscard]] std::string file(const std::string& name) const { return (dir_ / name).string(); }
  scene::CaseDescription description;

 private:
  std::filesystem::path dir_;
};

/// Final state of a run: its recorded rows and stage results, particles, FE nodes, contacts.
struct RunEnd {
  std::vector<std::vector<double>> rows;
  std::vector<scene::StageResult> stages;
  std::vector<Vec3> position, velocity, spin;
  std::vector<Vec3> node_position, node_velocity;
  std::vector<fedem::coupling::FacetContactRecord> contacts;
  long de_steps = 0, fe_steps = 0;
  long searches = 0, narrow_passes = 0;  // broad-phase searches: the same search state was restored
};

RunEnd end_of(const scene::Scene& s, MemoryRecorder&& rec) {
  RunEnd e;
  e.rows = std::move(rec.rows);
  e.stages = std::move(rec.stages);
  const auto& p = s.de().particles();
  e.position = p.position;
  e.velocity = p.velocity;
  e.spin = p.angular_velocity;
  e.node_position = s.coupled().node_positions();
  e.node_velocity = s.coupled().node_velocities();
  const auto r = s.coupled().facet_contacts().records();
  e.contacts.assign(r.begin(), r.end());
  e.de_steps = s.de().step_count();
  e.fe_steps = s.fe().step_count();
  e.searches = s.coupled().facet_searches();
  e.narrow_passes = s.coupled().narrow_phase_passes();
  return e;
}

/// Runs the case from a checkpoint (written to and read back from `path`) to its end.
/// `edit` may change the checkpoint before it is restored.
template <class Edit>
RunEnd resume(const CoupledCase& c, const std::string& path, const MemoryRecorder& before, Edit edit) {
  fedem::io::Checkpoint ck = fedem::io::read_checkpoint(path, c.description);
  edit(ck);
  scene::Scene s(c.description);
  fedem::io::restore_checkpoint(s, ck);
  MemoryRecorder rec = before;  // what the interrupted run had recorded
  scene::StageRunner runner(s, rec, ck.runner);
  EXPECT_EQ(runner.run(nullptr), scene::StageRunner::Outcome::kFinished);
  return end_of(s, std::move(rec));
}

void expect_identical(const RunEnd& a, const RunEnd& b) {
  EXPECT_EQ(a.de_steps, b.de_steps);
  EXPECT_EQ(a.fe_steps, b.fe_steps);
  // Candidate lists only filter (a complete list finds the same contacts), so the physics
  // would not show a lost search state; the search count does.
  EXPECT_EQ(a.searches, b.searches);
  EXPECT_EQ(a.narrow_passes, b.narrow_passes);
  ASSERT_EQ(a.rows.size(), b.rows.size());
  for (std::size_t k = 0; k < a.rows.size(); ++k) {
    ASSERT_EQ(a.rows[k].size(), b.rows[k].size());
    for (std::size_t j = 0; j < a.rows[k].size(); ++j)
      ASSERT_TRUE(same_bits(a.rows[k][j], b.rows[k][j])) << "record " << k << " column " << j << ": " << a.rows[k][j]
                                                         << " vs " << b.rows[k][j];
  }
  ASSERT_EQ(a.position.size(), b.position.size());
  for (std::size_t i = 0; i < a.position.size(); ++i) {
    ASSERT_TRUE(same_bits(a.position[i], b.position[i])) << "particle " << i;
    ASSERT_TRUE(same_bits(a.velocity[i], b.velocity[i])) << "particle " << i;
    ASSERT_TRUE(same_bits(a.spin[i], b.spin[i])) << "particle " << i;
  }
  ASSERT_EQ(a.node_position.size(), b.node_position.size());
  for (std::size_t i = 0; i < a.node_position.size(); ++i) {
    ASSERT_TRUE(same_bits(a.node_position[i], b.node_position[i])) << "node " << i;
    ASSERT_TRUE(same_bits(a.node_velocity[i], b.node_velocity[i])) << "node " << i;
  }
  ASSERT_EQ(a.contacts.size(), b.contacts.size());
  for (std::size_t k = 0; k < a.contacts.size(); ++k) {
    EXPECT_EQ(a.contacts[k].sphere, b.contacts[k].sphere);
    EXPECT_EQ(a.contacts[k].patch, b.contacts[k].patch);
    EXPECT_TRUE(same_bits(a.contacts[k].force, b.contacts[k].force)) << "contact " << k;
    EXPECT_TRUE(same_bits(a.contacts[k].history.shear_force, b.contacts[k].history.shear_force)) << "contact " << k;
  }
  ASSERT_EQ(a.stages.size(), b.stages.size());
  for (std::size_t k = 0; k < a.stages.size(); ++k) EXPECT_EQ(a.stages[k].steps, b.stages[k].steps);
}

class CoupledCheckpoint : public ::testing::TestWithParam<long> {};

TEST_P(CoupledCheckpoint, ResumedRunIsBitwiseTheUninterruptedOne) {
  CoupledCase c;
  RunEnd straight;
  {
    scene::Scene s(c.description);
    MemoryRecorder rec;
    scene::StageRunner runner(s, rec);
    ASSERT_EQ(runner.run(nullptr), scene::StageRunner::Outcome::kFinished);
    straight = end_of(s, std::move(rec));
  }
  // The run does what the test needs: facet contacts that slide with the grid.
  ASSERT_GT(straight.contacts.size(), 0u);
  ASSERT_EQ(straight.stages.size(), 2u);

  const long cut = GetParam();
  const std::string path = c.file("cut.h5.checkpoint");
  MemoryRecorder before;
  {
    scene::Scene s(c.description);
    MemoryRecorder rec;
    scene::StageRunner runner(s, rec);
    ASSERT_EQ(runner.run(nullptr, {}, cut), scene::StageRunner::Outcome::kInterrupted);
    // Stopped between two FE steps with facet contacts that carry tangential history, between
    // two records, and with the broad phase's candidates in use.
    const auto records = s.coupled().facet_contacts().records();
    ASSERT_GT(records.size(), 0u);
    bool sheared = false;
    for (const auto& r : records) sheared |= r.history.shear_force.norm() > 0.0;
    EXPECT_TRUE(sheared);
    EXPECT_GT(runner.state().steps_since_record, 0);
    EXPECT_GT(s.coupled().facet_searches(), 0);
    fedem::io::write_checkpoint(path, fedem::io::make_checkpoint(s, runner.state()));
    before = rec;
    std::printf("cut at %ld: %zu facet contacts, %ld searches; straight run: %ld searches, %zu contacts at the end\n",
                cut, records.size(), s.coupled().facet_searches(), straight.searches, straight.contacts.size());
  }
  const RunEnd resumed = resume(c, path, before, [](fedem::io::Checkpoint&) {});
  expect_identical(straight, resumed);

  // Without the tangential histories the continued run differs: the test can see them.
  const RunEnd forgetful = resume(c, path, before, [](fedem::io::Checkpoint& ck) {
    for (auto& r : ck.coupled->contacts) r.history.shear_force = Vec3::Zero();
  });
  bool differs = false;
  for (std::size_t i = 0; i < straight.position.size() && !differs; ++i)
    differs = !same_bits(straight.position[i], forgetful.position[i]);
  EXPECT_TRUE(differs) << "zeroing the saved shear histories changed nothing";
}

// Inside the press stage (contacts forming under the lid, the first candidate search still in
// use), and inside the pull (800 DE steps on): at 1600 after the grid was re-binned (the clamp
// end moved more than the 0.1 mm margin at about 1400) and searched again, at 2292 after
// several more searches, with one more to come before the end (2400).
INSTANTIATE_TEST_SUITE_P(Cuts, CoupledCheckpoint, ::testing::Values(500L, 1600L, 2292L));

TEST(CoupledCheckpointFile, RefusesAStateThatDoesNotFitTheScene) {
  CoupledCase c;
  scene::Scene s(c.description);
  MemoryRecorder rec;
  scene::StageRunner runner(s, rec);
  ASSERT_EQ(runner.run(nullptr, {}, 400), scene::StageRunner::Outcome::kInterrupted);
  fedem::io::Checkpoint ck = fedem::io::make_checkpoint(s, runner.state());
  ASSERT_TRUE(ck.coupled.has_value());
  // The facet state is part of a coupled checkpoint: without it the solvers do not match.
  {
    fedem::io::Checkpoint missing = ck;
    missing.coupled.reset();
    scene::Scene fresh(c.description);
    EXPECT_THROW(fedem::io::restore_checkpoint(fresh, missing), fedem::InputError);
  }
  // A contact of a sphere the broad phase did not list cannot have been saved by this scene.
  {
    fedem::io::Checkpoint bad = ck;
    ASSERT_FALSE(bad.coupled->contacts.empty());
    bad.coupled->position_at_search.assign(bad.coupled->position_at_search.size(), Vec3::Constant(1.0));
    scene::Scene fresh(c.description);
    EXPECT_THROW(fedem::io::restore_checkpoint(fresh, bad), fedem::InputError);
  }
}

// The checkpoint carries the sample set-up (initial positions: the snapshots' displacement
// reference), so that a resumed scene is built from it without preparing its sample; one
// without it (written before it was kept) still restores into a built scene, but
// io::resume_scene refuses it rather than guess the reference.
TEST(CoupledCheckpoint, SampleSetupBuildsTheResumedSceneAndIsRequiredByIt) {
  CoupledCase cc;
  scene::Scene s(cc.description);
  MemoryRecorder rec;
  scene::StageRunner runner(s, rec);
  ASSERT_EQ(runner.run(nullptr, {}, 300), scene::StageRunner::Outcome::kInterrupted);
  fedem::io::Checkpoint cp = fedem::io::make_checkpoint(s, runner.state());
  ASSERT_TRUE(cp.sample.has_value());
  fedem::io::write_checkpoint(cc.file("with.h5"), cp);
  const auto resumed = fedem::io::resume_scene(cc.description, fedem::io::read_checkpoint(cc.file("with.h5"), cc.description));
  EXPECT_TRUE(resumed->sample_restored());
  ASSERT_EQ(resumed->initial_positions().size(), s.initial_positions().size());
  for (std::size_t i = 0; i < s.initial_positions().size(); ++i)
    EXPECT_TRUE(same_bits(resumed->initial_positions()[i], s.initial_positions()[i])) << "sphere " << i;
  for (std::size_t i = 0; i < s.de().particles().position.size(); ++i)
    EXPECT_TRUE(same_bits(resumed->de().particles().position[i], s.de().particles().position[i])) << "sphere " << i;

  cp.sample.reset();
  fedem::io::write_checkpoint(cc.file("without.h5"), cp);
  const fedem::io::Checkpoint old = fedem::io::read_checkpoint(cc.file("without.h5"), cc.description);
  EXPECT_FALSE(old.sample.has_value());
  scene::Scene built(cc.description);
  EXPECT_NO_THROW(fedem::io::restore_checkpoint(built, old));
  EXPECT_THROW((void)fedem::io::resume_scene(cc.description, old), fedem::InputError);
}

// ---- Field lists ----------------------------------------------------------------------------

/// A record whose list forgets a member.
struct ThreeMembers {
  int count = 0;
  double value = 0.0;
  std::vector<Vec3> points;

  template <class F>
  static constexpr void saved_fields(F&& f) {
    f("count", &ThreeMembers::count);
    f("value", &ThreeMembers::value);
  }
};

TEST(SavedFields, TheGuardSeesAMemberMissingFromAList) {
  EXPECT_EQ(fedem::member_count<ThreeMembers>(), 3u);
  EXPECT_EQ(fedem::listed_count<ThreeMembers>(), 2u);
  EXPECT_FALSE(fedem::lists_every_member<ThreeMembers>());
  EXPECT_EQ(fedem::member_count<fedem::de::ParticleSet>(), 11u);  // its eleven arrays
  EXPECT_TRUE(fedem::lists_every_member<fedem::de::Wall>());      // its name listed as not saved
}

/// Where two saved values first differ in their bits ("" when identical), walking the lists.
template <class T>
std::string first_difference(const std::string& path, const T& a, const T& b);

template <class T>
std::string record_difference(const std::string& path, const T& a, const T& b) {
  std::string d;
  T::saved_fields([&](auto name, auto m) {
    if constexpr (fedem::is_saved<decltype(name)>)
      if (d.empty()) d = first_difference(path + "/" + name, a.*m, b.*m);
  });
  return d;
}

template <class T>
std::string first_difference(const std::string& path, const T& a, const T& b) {
  if constexpr (std::is_arithmetic_v<T> || std::is_enum_v<T>) {
    return std::memcmp(&a, &b, sizeof a) == 0 ? "" : path;
  } else if constexpr (std::is_same_v<T, Vec3>) {
    return same_bits(a, b) ? "" : path;
  } else if constexpr (std::is_same_v<T, Eigen::VectorXd>) {
    if (a.size() != b.size()) return path + " (size)";
    return std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0 ? "" : path;
  } else if constexpr (requires { T::saved_fields([](auto, auto) {}); }) {
    return record_difference(path, a, b);
  } else {
    if (a.size() != b.size()) return path + " (size)";
    for (std::size_t i = 0; i < a.size(); ++i) {
      const std::string d = first_difference(path + "[" + std::to_string(i) + "]", a[i], b[i]);
      if (!d.empty()) return d;
    }
    return "";
  }
}

template <class Solver, class State>
std::string state_difference(const std::string& name, const State& a, const State& b) {
  std::string d;
  Solver::state_fields([&](const char* field, auto m, const auto&) {
    if (d.empty()) d = first_difference(name + "/" + field, a.*m, b.*m);
  });
  return d;
}

TEST(CoupledCheckpointFile, KeepsEveryFieldOfTheThreeSolverStatesBitwise) {
  CoupledCase c;
  scene::Scene s(c.description);
  MemoryRecorder rec;
  scene::StageRunner runner(s, rec);
  ASSERT_EQ(runner.run(nullptr, {}, 1600), scene::StageRunner::Outcome::kInterrupted);
  const fedem::io::Checkpoint saved = fedem::io::make_checkpoint(s, runner.state());
  ASSERT_TRUE(saved.de && saved.fe && saved.coupled);
  ASSERT_FALSE(saved.coupled->contacts.empty());
  ASSERT_FALSE(saved.de->walls.empty());
  fedem::io::write_checkpoint(c.file("all.h5.checkpoint"), saved);
  const fedem::io::Checkpoint read = fedem::io::read_checkpoint(c.file("all.h5.checkpoint"), c.description);
  ASSERT_TRUE(read.de && read.fe && read.coupled);
  EXPECT_EQ(state_difference<fedem::de::Solver>("de", *saved.de, *read.de), "");
  EXPECT_EQ(state_difference<fedem::fe::RelaxationSolver>("fe", *saved.fe, *read.fe), "");
  EXPECT_EQ(state_difference<fedem::coupling::CoupledSolver>("coupled", *saved.coupled, *read.coupled), "");
  for (std::size_t k = 0; k < saved.de->walls.size(); ++k) EXPECT_EQ(read.de->walls[k].name, saved.de->walls[k].name);
  // The comparison sees a changed bit.
  fedem::io::Checkpoint changed = read;
  changed.coupled->contacts.back().history.rolling_angle.x() += 1e-300;
  EXPECT_NE(state_difference<fedem::coupling::CoupledSolver>("coupled", *saved.coupled, *changed.coupled), "");
}

TEST(CoupledCheckpointFile, RefusesAFileOfAnotherLayoutAndSaysWhatToDo) {
  CoupledCase c;
  scene::Scene s(c.description);
  MemoryRecorder rec;
  scene::StageRunner runner(s, rec);
  ASSERT_EQ(runner.run(nullptr, {}, 200), scene::StageRunner::Outcome::kInterrupted);
  const std::string path = c.file("old.h5.checkpoint");
  fedem::io::write_checkpoint(path, fedem::io::make_checkpoint(s, runner.state()));
  {  // as a file of the previous layout, which had no layout attribute
    const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    ASSERT_GE(H5Adelete(f, "layout"), 0);
    H5Fclose(f);
  }
  try {
    (void)fedem::io::read_checkpoint(path, c.description);
    ADD_FAILURE() << "a checkpoint of another layout was read";
  } catch (const fedem::InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("file layout 1"), std::string::npos) << m;
    EXPECT_NE(m.find("without --resume"), std::string::npos) << m;
  }
}

}  // namespace
