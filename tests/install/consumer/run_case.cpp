// An outside code that runs a case through the installed fedem::io: sand settles in a box and a
// servo lid presses it at 5 kPa. The same calls as fedem-run (docs/user_guide.md, "From C++").
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include <fedem/io/case_loader.hpp>
#include <fedem/io/hdf5_writer.hpp>
#include <fedem/scene/scene.hpp>
#include <fedem/scene/stage_runner.hpp>

int main() {
  const std::string text =
      "materials:\n"
      "  particle: {young_modulus: 5.0e7, friction_angle: 30, density: 2650}\n"
      "  wall: {young_modulus: 5.0e7}\n"
      "sample:\n"
      "  source: generate\n"
      "  generate: {box_min: [0, 0, 0], box_max: [0.01, 0.01, 0.01], mean_radius: 1.0e-3,\n"
      "             radius_spread: 1.0e-4, seed: 3}\n"
      "box: {min: [0, 0, 0], max: [0.01, 0.01, 0.0115]}\n"
      "stages:\n"
      "  - {name: settle, tolerances: {unbalanced_force: 0.05}, limits: {max_steps: 20000}}\n"
      "  - name: press\n"
      "    walls: [{wall: z_max, control: servo, stress: 5000}]\n"
      "    tolerances: {unbalanced_force: 0.05, servo_stress: 0.05}\n"
      "    limits: {max_steps: 200000}\n";  // converges in about 37,000 steps (0.3 s)
  const fedem::scene::CaseDescription description = fedem::io::load_case_text(text, "consumer case");
  fedem::scene::Scene scene(description);
  const std::string out = (std::filesystem::temp_directory_path() / "fedem_consumer_case.h5").string();
  auto writer = fedem::io::Hdf5Writer::create(out, description, scene.series(), /*overwrite=*/true);
  fedem::scene::StageRunner runner(scene, *writer, {});
  runner.run(nullptr);
  writer->flush();
  const double lid_stress = writer->series("wall_z_max_stress").back();
  std::printf("%zu spheres; stages converged: %s; lid stress %g Pa (servo target 5000 Pa)\n",
              scene.de().particles().size(), runner.all_converged() ? "yes" : "no", lid_stress);
  writer.reset();
  std::filesystem::remove(out);
  std::filesystem::remove(fedem::io::Hdf5Writer::xdmf_path(out));
  // The servo's own tolerance: 5 % of the target.
  return runner.all_converged() && std::abs(lid_stress - 5000.0) <= 0.05 * 5000.0 ? 0 : 1;
}
