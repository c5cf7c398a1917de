# CI variant of cases/footing_N0.yaml (regression tests): strip footing on unreinforced
# sand (N = 0, DE only). Same materials (Table 2) and protocol as the full case, on a
# smaller domain at a coarser resolution:
#   - spheres of mean diameter 15.3 mm (30 × D50; the full case: 10.2 mm, 20 ×), standard
#     deviation 3.0 mm (the paper's 2.0 mm scaled in proportion);
#   - a 0.3 m long box (4 B; the full case 1.1 m), 0.15 m deep (6 layers of 25 mm, 2 B), and a
#     slice 54.5 mm thick in y (2 of the grid's 11 longitudinal members; the full case: 3);
#   - three pressure increments, 15, 30 and 45 kPa, each held 0.6 s (see "Increments" below).
# The sand is prepared exactly as in cases/ci/footing_N1.yaml and cases/ci/footing_N2.yaml (the
# same deposit parameters and seed; see "Sand" below): the three CI cases differ only by the
# number of geogrid layers.
#
# Session 3 (read this before the figures below): the 45 kPa increment was removed and the
# reference remade with the portable default build (FEDEM_NATIVE=OFF; the figures below are from a
# -march=native build, a different but equivalent sample arrangement). With the portable build the
# N = 0 sample, near failure at 45 kPa, stopped on a DE instability at t = 1.95 s (a contact
# overlap of 94.5 % of a radius: the zero-thickness footing, see below); the CI cases now load to
# 30 kPa, two increments.
#
# Sand: 6 layers of 25 mm rained under gravity and the top levelled at 0.15 m, the same deposit
# (parameters, seed, so the same layer seeds) as the CI N1 and N2 cases: with no grid (no mesh,
# a DE-only case) nothing splits it, so the 4 (5) bottom layers are those the N2 (N1) case
# keeps under its lower grid before levelling, the total height (6 × 25 mm, levelled at the same
# 0.15 m) and the layering are the same, and only the layers above the grids' levels differ.
#
# Plane strain: the footing is a strip across the whole box width in the experiment (300 mm
# footing in a 300 mm container with polished walls), so the smooth side walls y = 0 and y = W are
# planes of symmetry and a slice between them is the same problem (its thickness is that of the
# N1 and N2 cases, whose grids are periodic across y with a 27.3 mm pitch). What the thin
# slice changes: a slice 3.6 mean diameters thick has wall-ordered packing across its whole
# thickness, and the settlement is that of a slice, not of the 300 mm strip.
#
# Parameters the paper does not give, chosen here (as in the full case, reasons there):
# η_r = 0.1, rough base (footing.friction_angle = the sand's, 34.2°), footing placed on the
# surface at the first pressure stage, footing servo gain 0.3 and speed cap 0.05 m/s, a 0.3 s
# settle stage before loading, deposit cloud solid fraction 0.4 (a thin slice needs a denser
# cloud to fit under the cap).
#
# footing block: walls[].thickness 0.05 m, as the full case (reasons there).
# raining friction: sample.generate.deposit.friction_angle 5°, as the full case (reasons there).
#
# Increments: 15, 30 and 45 kPa, each held 0.6 s of simulated time (stages[].duration, about
# 41,000 steps), not to a convergence test (cases/footing_N1.yaml says why). The pressures stay
# below the unreinforced CI sample's failure: in a run at 20, 40, 60 kPa the N = 0 footing could
# not hold 60 kPa (the servo at its speed cap, 37 mm settlement and plunging at the stage end)
# while the N = 1 footing held it at 13.8 mm (same samples); a stage past failure ends anywhere
# along the plunge, which makes a poor regression point.
#
# Measured (1 OpenMP thread, OMP_WAIT_POLICY=passive, 2-core machine at load average 12-14 from
# other developers' work and 3 of these runs at once, so wall ≫ CPU): 588 spheres, 153,027 DE
# steps of preparation and 138,429 of the 4 stages (each ended on its duration); CPU 20.7 s,
# wall 165 s (the reference run: CPU 23.5 s, wall 299 s at load 12-17). Settlement 5.07, 7.35 and
# 9.91 mm at 15, 30 and 45 kPa; at rest at each stage end (unbalanced-force ratio < 1e-5).
# With seed 7 the sample fails at 30 kPa (21.4 mm, the servo holding only 28 kPa) and the run
# stopped at 45 kPa on a DE instability (a contact overlap of 99.5 % of a radius): the footing is
# one plane, and a sphere heaved over its edge can sit behind it and be met again from behind
# when the footing rises; a footing block with side faces is the fix (done in session 8:
# walls[].thickness, see "footing block" in cases/footing_N1.yaml).
#
# Reference and tolerance: cases/ci/reference/footing_N0.csv is this case's own run (its header
# says which), footing_settlement at the stage ends against the stage index (the stage, not the
# measured pressure, is the x: a stage past failure would not hold its pressure). Tolerance
# max_rel 0.15. Why: runs are bitwise reproducible with one build (1 and 2 threads give the same
# bits: measured on the N = 0 case); another compiler or CPU changes round-off and a granular
# trajectory then drifts to an equivalent but different arrangement, whose scatter is measured by
# another sample (seed 7 instead of 6, same case): for N = 0 that other sample fails at 30 kPa, so
# near failure no tolerance bounds the scatter; 0.15 is that of the reinforced cases (13 %). 0.15
# lies above that scatter for the reinforced cases, so only a change larger than a change of
# sample fails.
# Session 8 (the sand rained with tan 5°, the footing a 0.05 m block; same build, seeds 6 and 7):
# N = 0 2.12 / 4.25 mm against 7.92 / 10.99 mm at 15 / 30 kPa, N = 1 3.52 / 4.92 against
# 5.02 / 6.62, N = 2 12.25 / 14.12 against 11.92 / 13.43: max_rel 1.58, 0.344 and 0.049 (the
# seed-7 runs scored against the seed-6 references).
# For N = 0 the other sample's scatter, 1.58, is ten times the tolerance: 0.15 checks that this
# build reproduces its own sample (bitwise, so error 0), not that another sample is equivalent.
run:
  local_damping: 0.2             # Table 2
materials:
  particle:                      # Table 2: ρ 2650, E 38 MPa, K_T/K_N 0.25, tan φ 0.68, β_r 0.01
    young_modulus: 3.8e7
    stiffness_ratio: 0.25
    friction_angle: 34.216       # atan(0.68)
    rolling_stiffness: 0.01
    rolling_limit: 0.1           # η_r: not in the paper
    density: 2650
  wall:                          # the polished container walls (§4.1): smooth
    young_modulus: 3.8e7
    stiffness_ratio: 0.25
    friction_angle: 0
sample:
  source: generate
  generate:
    method: deposit
    box_min: [0, 0, 0]
    box_max: [0.3, 0.054545, 0.32]  # z: cap of the released clouds
    distribution: normal
    mean_radius: 7.65e-3
    radius_spread: 1.5e-3
    seed: 6
    deposit: {layers: 6, layer_thickness: 0.025, friction_angle: 5, cloud_solid_fraction: 0.4, level: true}  # raining friction: header
walls:
  - {name: floor, point: [0.15, 0.027273, 0], normal: [0, 0, 1]}
  - {name: x_min, point: [0, 0.027273, 0.1], normal: [1, 0, 0]}
  - {name: x_max, point: [0.3, 0.027273, 0.1], normal: [-1, 0, 0]}
  - {name: y_min, point: [0.15, 0, 0.1], normal: [0, 1, 0]}
  - {name: y_max, point: [0.15, 0.054545, 0.1], normal: [0, -1, 0]}
  # B = 76 mm across x, the whole slice along y; area B × W for the pressure.
  - {name: footing, point: [0.15, 0.027273, 0.17], normal: [0, 0, -1], axis: [1, 0, 0], half_u: 0.038, thickness: 0.05,
     area: 4.14545e-3}
footing: {wall: footing, friction_angle: 34.216, place_on_surface: true}
stages:
  - name: settle                 # the transferred sand under gravity, footing clear
    duration: 0.3
    limits: {max_steps: 1000000}
  - name: q 15 kPa
    footing: {pressure: 15.0e3}
    duration: 0.6                # held 0.6 s (about 41,000 steps): see "Increments" above
    limits: {max_steps: 1000000}
  - name: q 30 kPa
    footing: {pressure: 30.0e3}
    duration: 0.6                # held 0.6 s (about 41,000 steps): see "Increments" above
    limits: {max_steps: 1000000}
outputs:
  every_steps: 2000
  snapshots: false
  series: [time, stage, steps, unbalanced_force, footing_pressure, footing_settlement]
  stress_cells:                  # Fig. 14: under the footing centre, 15 mm cells to 0.12 m depth
    - {name: centre_column, point: [0.15, 0.027273, 0.15], direction: [0, 0, -1], size: 0.015, width: 0.05, count: 8}
references:
  - {name: ci_reference, file: reference/footing_N0.csv, x: stage, y: footing_settlement,
     tolerance: 0.15, tolerance_measure: max_rel, model_points: stage_ends}
