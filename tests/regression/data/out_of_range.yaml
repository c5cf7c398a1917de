# Checks of tests/regression/check_case.cmake itself: the reference lies beyond the recorded
# strains, so no point is compared and the check must fail rather than pass on zero error.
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
  - {name: beyond, file: beyond.csv, x: clamp_strain, y: clamp_force_per_width, tolerance: 0.1}
