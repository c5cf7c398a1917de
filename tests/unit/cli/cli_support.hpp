#pragma once
// Helpers of the fedem-run tests: a scratch folder per test, running the program, small cases.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace fedem::test {

/// A fresh folder under the system temp folder, removed at the end of the test.
class ScratchDir {
 public:
  ScratchDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = std::filesystem::temp_directory_path() /
            ("fedem_" + std::string(info->test_suite_name()) + "_" + info->name() + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() { std::filesystem::remove_all(path_); }
  [[nodiscard]] std::string file(const std::string& name) const { return (path_ / name).string(); }
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }
  [[nodiscard]] std::size_t entries() const {
    std::size_t n = 0;
    for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(path_)) ++n;
    return n;
  }

 private:
  std::filesystem::path path_;
};

inline void write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

inline std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct RunResult {
  int status = -1;     ///< exit status
  std::string output;  ///< stdout and stderr
};

/// Run fedem-run with `args` in folder `dir`.
inline RunResult run_fedem(const std::string& dir, const std::string& args) {
  const std::string log = dir + "/run.log";
  const std::string cmd = "cd '" + dir + "' && '" FEDEM_RUN_EXE "' " + args + " > '" + log + "' 2>&1";
  const int raw = std::system(cmd.c_str());
  RunResult r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.output = read_file(log);
  std::filesystem::remove(log);
  return r;
}

/// A small DE-only case: a 4×4×4 lattice settling under gravity in a box, then a servo lid.
/// `settle_steps` and `press_steps` are the stage limits.
inline std::string small_de_case(long settle_steps = 20000, long press_steps = 30000, double tolerance = 0.05) {
  std::ostringstream c;
  c << "run: {threads: 1}\n"
       "materials:\n"
       "  particle: {young_modulus: 5.0e7, friction_angle: 30, density: 2650}\n"
       "  wall: {young_modulus: 5.0e7}\n"
       "sample:\n"
       "  source: generate\n"
       "  generate: {box_min: [0, 0, 0], box_max: [0.01, 0.01, 0.01], mean_radius: 1.0e-3, radius_spread: 1.0e-4, seed: 3}\n"
       "box: {min: [0, 0, 0], max: [0.01, 0.01, 0.0115]}\n"
       "stages:\n"
       "  - name: settle\n"
       "    tolerances: {unbalanced_force: " << tolerance << "}\n"
       "    limits: {max_steps: " << settle_steps << "}\n"
       "    check_every: 500\n"
       "  - name: press\n"
       "    walls: [{wall: z_max, control: servo, stress: 5000}]\n"
       "    tolerances: {unbalanced_force: " << tolerance << ", servo_stress: 0.05}\n"
       "    limits: {max_steps: " << press_steps << "}\n"
       "    check_every: 500\n"
       "outputs: {every_steps: 250}\n";
  return c.str();
}

/// A small grid (2 × 3 members on 0.1 × 0.06 m) pulled in two clamp increments.
inline std::string small_tensile_case(const std::string& references = "") {
  return "materials:\n"
         "  structure: {young_modulus: 1.0e9, poisson_ratio: 0.3}\n"
         "fe:\n"
         "  mesh: geogrid\n"
         "  geogrid: {length: 0.1, width: 0.06, longitudinal_count: 2, transverse_count: 3, elements_along: 2}\n"
         "  fixed: [{set: far_end}]\n"
         "stages:\n"
         "  - {name: a, clamp: {velocity: 1.0e-5, displacement: 5.0e-4, direction: [-1, 0, 0]}, limits: {max_steps: 50000}}\n"
         "  - {name: b, clamp: {velocity: 1.0e-5, displacement: 5.0e-4, direction: [-1, 0, 0]}, limits: {max_steps: 50000}}\n"
         "outputs: {every_steps: 20, snapshots: false}\n" +
         references;
}

}  // namespace fedem::test
