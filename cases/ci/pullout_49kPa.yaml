# CI variant of cases/pullout_49kPa.yaml (regression tests): the same materials, resolution
# (10.2 mm mean diameter) and protocol, on a 0.2 m long box with the first 6 transverse members
# of the grid, 30 mm of sand above and below it, and two 2.5 mm pull increments.
run:
  time_step_safety: 0.3
  local_damping: 0.2            # Table 1
materials:
  particle:                     # Table 1, discrete particles
    density: 2640
    young_modulus: 100e6
    stiffness_ratio: 0.1
    friction_angle: 28.369      # tan φ = 0.54
    rolling_stiffness: 0.05     # β_r
    rolling_limit: 0.05         # η_r: not in the paper (Eq. 9's limit); calibrated to 29.9° (cases/triaxial_pullout_sand.yaml)
  wall:                         # the smooth rigid box (paper §3.1: no friction with the box)
    young_modulus: 100e6
    stiffness_ratio: 0.1
    friction_angle: 0
  interface:                    # Table 1, interface elements
    young_modulus: 100e6
    stiffness_ratio: 0.1
    friction_angle: 43.531      # tan φ = 0.95
  structure:                    # Table 1, finite elements (SS-1, polypropylene)
    young_modulus: 2.8e9
    poisson_ratio: 0.3
sample:
  source: generate
  generate:
    box_min: [0, 0, 0]
    box_max: [0.2, 0.075, 0.0608]
    method: pack                # radius expansion to the paper's porosity (§3.1: n = 0.39)
    distribution: normal
    mean_radius: 5.1e-3
    radius_spread: 1.0e-3
    seed: 49
    pack:
      target_porosity: 0.39
      initial_friction_factor: 0  # as the full case (reasons there)
box: {min: [0, 0, 0], max: [0.2, 0.075, 0.0608]}
fe:
  mesh: geogrid
  geogrid:                      # SS-1 ribs (docs/geogrid.md), a strip of two longitudinal members
    length: 0.157895   # 6 of the 19 pitches of the 0.5 m grid
    width: 0.075
    longitudinal_count: 2
    transverse_count: 6
    origin: [0.01684, 0, 0.0304]  # first transverse member 30 mm from the front wall (x = 0)
    clamp_length: 0.03             # the rigid clamp runs out through the front wall (its end 13 mm outside):
                                   # no sand can be caught between the grid's end and the wall
  clamp_set: clamp
coupling:
  n_substeps: 1                 # as the full case (reasons there)
stages:
  - name: consolidate           # air bags: σ_v on top and bottom; the clamp holds the
                                # grid's front end (a case that pulls constrains it from the start)
    walls:
      - {wall: z_min, control: servo, stress: 49e3}
      - {wall: z_max, control: servo, stress: 49e3}
    tolerances: {unbalanced_force: 0.01, servo_stress: 0.02, fe_residual: 1e-3}
    limits: {max_steps: 100000}
    check_every: 1000
  - name: pull to 2.5 mm
    clamp: {velocity: 0.05, displacement: 2.5e-3, direction: [-1, 0, 0]}
    tolerances: {unbalanced_force: 0.01, servo_stress: 0.02, fe_residual: 1e-3, clamp_force_drift: 0.01, clamp_force_window: 5000}
    limits: {max_steps: 100000}
    check_every: 1000
  - name: pull to 5.0 mm
    clamp: {velocity: 0.05, displacement: 2.5e-3, direction: [-1, 0, 0]}
    tolerances: {unbalanced_force: 0.01, servo_stress: 0.02, fe_residual: 1e-3, clamp_force_drift: 0.01, clamp_force_window: 5000}
    limits: {max_steps: 100000}
    check_every: 1000
outputs:
  every_steps: 2000
  profiles:                     # Figs. 6 and 7: along longitudinal member 0
    - {name: member0, point: [0.01684, 0.01875, 0.0304], direction: [1, 0, 0], tolerance: 3e-3, quantity: tension}
references:
  # fedem's own run of this case (header of the CSV). Tolerance: 35 % of the largest force on the
  # converged stage ends, from the measured scatter between samples: with η_r = 0.05 (session 6,
  # reference remade), seeds 11-14 (same build) ended their pulls at 5201-7590 N/m (2.5 mm) and
  # 7607-9780 N/m (5 mm) against 5005 and 8529 N/m for seed 49, a largest deviation of 30 % of the
  # reference's largest force (21 % in the 93 kPa case; at η_r = 0.1, session 5: 33 % and 20 %;
  # with n = 10 and the old pack: 30 % and 25 %). Why a sample-to-sample bound: a run is bitwise reproducible with one build on one
  # machine, but any change of round-off (another compiler, a reordered sum) drifts the granular
  # trajectory to a different, equivalent arrangement, and at 871 spheres that is as different as
  # another seed. Measured: the session-2 references came from a -march=native build (875 spheres
  # after the split placement); a portable build of the same commit gives 871 spheres and stage-end
  # forces 29-32 % away (this session, same machine, both builds). Since session 3 the default
  # build is portable (FEDEM_NATIVE=OFF): the same compiler should then give bitwise these results
  # on every x86-64 CPU (not yet checked on a second machine); the references are portable runs.
  # This test still catches gross changes only; tests/regression/paper_statements_test.cpp checks the paper's statements on the same runs.
  - {name: ci_reference, file: reference/pullout_49kPa.csv, x: clamp_displacement, y: clamp_force_per_width,
     tolerance: 0.35, tolerance_measure: max_rel, model_points: stage_ends}
