# Checks of tests/regression/check_case.cmake itself (not a case of the paper): a small grid
# pulled to 1 % strain in two stages, compared with curves it cannot match. The checker must fail
# on each (tests/regression/CMakeLists.txt expects its message).
materials:
  structure: {young_modulus: 1.0e9, poisson_ratio: 0.3}
fe:
  mesh: geogrid
  geogrid: {length: 0.1, width: 0.06, longitudinal_count: 2, transverse_count: 3, elements_along: 2}
  fixed: [{set: far_end}]
stages:
  - {name: a, clamp: {velocity: 1.0e-5, displacement: 5.0e-4, direction: [-1, 0, 0]}, limits: {max_steps: 50000}}
  - {name: b, clamp: {velocity: 1.0e-5, displacement: 5.0e-4, direction: [-1, 0, 0]}, limits: {max_steps: 50000}}
outputs: {every_steps: 1000000, snapshots: false}
references:
  # Twice the curve the grid gives (J ≈ 1e9 × 2 × 4.53e-3 × 0.76e-3 / 0.06 ≈ 115 kN/m, not 230).
  - {name: doubled, file: doubled.csv, x: clamp_strain, y: clamp_force_per_width, tolerance: 0.1,
     model_points: stage_ends}
