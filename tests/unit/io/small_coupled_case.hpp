#pragma once
// A small coupled case for checkpoint tests: a 2 × 2 cm geogrid strip (two longitudinal and two
// transverse members, 0.76 mm thick, mid-plane at z = 4 mm) with two layers of 1 mm spheres
// stacked on its longitudinal ribs, pressed by a servo lid and then dragged by the clamp, so
// that facet contacts form, carry tangential history and slide. The 0.1 mm skin (also the facet
// grid's margin) is below the clamp's 0.2 mm: the grid is re-binned during the pull and the
// spheres' candidates are searched again several times.
#include <sstream>
#include <string>

namespace fedem::test {

/// The spheres as `x y z r` lines [m]: rows of 1 mm spheres along x over the two longitudinal
/// ribs (y = 5 and 15 mm), the lower layer 0.1 µm above the rib tops, the upper layer on it.
inline std::string small_coupled_sample() {
  constexpr double r = 1e-3, pitch = 2.02e-3, rib_top = 4e-3 + 0.38e-3;
  std::ostringstream s;
  s.precision(17);
  for (double y : {5e-3, 15e-3})
    for (int layer = 0; layer < 2; ++layer)
      for (int i = 0; i < 9; ++i)
        s << 7e-3 + pitch * i << ' ' << y << ' ' << rib_top + r + 1e-7 + pitch * layer << ' ' << r << '\n';
  return s.str();
}

/// The case text reading `sample_file` (relative to the case file). Stage limits in DE steps.
inline std::string small_coupled_case(const std::string& sample_file, long press_steps = 800, long pull_steps = 1600) {
  std::ostringstream c;
  c << "run: {threads: 1, skin: 1.0e-4}\n"
       "materials:\n"
       "  particle: {young_modulus: 1.0e8, friction_angle: 30, density: 2650, rolling_stiffness: 0.05, rolling_limit: 0.1}\n"
       "  wall: {young_modulus: 1.0e8}\n"
       "  interface: {young_modulus: 1.0e8, friction_angle: 40}\n"
       "  structure: {young_modulus: 1.0e9}\n"
       "sample: {source: text, file: "
    << sample_file
    << "}\n"
       "box: {min: [0, 0, 0], max: [0.03, 0.02, 0.00845]}\n"
       "fe:\n"
       "  mesh: geogrid\n"
       "  geogrid: {length: 0.02, width: 0.02, longitudinal_count: 2, transverse_count: 2, elements_along: 2,\n"
       "            origin: [0.005, 0, 0.004]}\n"
       "  fixed: [{set: far_end}]\n"
       "coupling: {n_substeps: 4, sample_placement: keep}\n"
       "stages:\n"
       "  - name: press\n"
       "    walls: [{wall: z_max, control: servo, stress: 2000}]\n"
       "    tolerances: {unbalanced_force: 1.0e-9, servo_stress: 0.01}\n"
       "    limits: {max_steps: "
    << press_steps
    << "}\n"
       "    check_every: 40\n"
       "  - name: pull\n"
       "    clamp: {velocity: 0.05, displacement: 2.0e-4, direction: [-1, 0, 0]}\n"
       "    tolerances: {unbalanced_force: 1.0e-9, servo_stress: 0.01}\n"
       "    limits: {max_steps: "
    << pull_steps
    << "}\n"
       "    check_every: 40\n"
       "outputs: {every_steps: 60}\n";
  return c.str();
}

}  // namespace fedem::test
