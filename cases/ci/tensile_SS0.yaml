# Regression variant of cases/tensile_SS0.yaml (the in-air tensile index test of the SS-0 footing
# geogrid, FE only): the same grid, mesh and material, so the same physics, but two 1 % strain
# increments to 2 % instead of four 0.5 % ones, and the FE residual ratio tolerance 1e-5
# instead of 1e-6. The mesh is not coarsened: the rib width is calibrated on this mesh
# (docs/geogrid.md), and a coarser grid would measure a different stiffness.
#
# Compared by tests/regression with
#  - fedem_reference: cases/ci/reference/tensile_SS0.csv, made by the paper-scale case (its header
#    says how); the reference points inside this variant's recorded range (1 to 2 %: 3 points,
#    interpolated between its two stage ends, exact for this linear grid) are compared.
#    Tolerance max_rel 1e-3: the looser residual (1e-5) leaves a measured max_rel of 2.2e-4 against
#    the 1e-6 reference; 1e-3 is about five times that, room for round-off differences between
#    compilers and machines, while a change of the element, the mesh generator, the material or the
#    relaxation that moves the stiffness by more than about 0.1 % fails.
#  - paper_stiffness: the paper's stated secant stiffness as a line (cases/reference/
#    paper_tensile_SS0.csv), tolerance max_rel 0.02 (the calibration's acceptance band).
#
# Run time measured with 1 OpenMP thread (OMP_WAIT_POLICY=passive) on the 2-core machine at
# load average 9.8 (other developers' builds): wall 3.6 s, CPU 1.4 s, 7400 FE steps.
materials:
  structure: {young_modulus: 1.4e9, poisson_ratio: 0.3}
fe:
  mesh: geogrid
  geogrid:
    length: 0.76
    width: 0.3
    longitudinal_count: 11
    transverse_count: 21
    longitudinal_width: 4.38e-3
    longitudinal_thickness: 0.76e-3
    transverse_width: 4.38e-3
    transverse_thickness: 0.76e-3
    junction_thickness: 0.76e-3
    elements_across: 1
    elements_along: 4
    elements_through_thickness: 1
  element: standard
  mass: fictitious
  clamp_set: clamp
  fixed:
    - {set: far_end, dofs: xyz}
stages:
  - name: strain_1.0
    clamp: {velocity: 2.5e-5, displacement: 0.0076, direction: [-1, 0, 0]}
    tolerances: {fe_residual: 1.0e-5}
    limits: {max_steps: 200000}
    fatal: true
  - name: strain_2.0
    clamp: {velocity: 2.5e-5, displacement: 0.0076, direction: [-1, 0, 0]}
    tolerances: {fe_residual: 1.0e-5}
    limits: {max_steps: 200000}
    fatal: true
outputs:
  series: [time, stage, steps, fe_residual, clamp_displacement, clamp_force, clamp_strain, clamp_force_per_width,
           set_far_end_force_x]
  every_steps: 1000000000
  snapshots: false
references:
  - name: paper_stiffness
    file: ../reference/paper_tensile_SS0.csv
    x: clamp_strain
    y: clamp_force_per_width
    model_points: stage_ends
    tolerance: 0.02
  - name: fedem_reference
    file: reference/tensile_SS0.csv
    x: clamp_strain
    y: clamp_force_per_width
    model_points: stage_ends
    tolerance: 1.0e-3
