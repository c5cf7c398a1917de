# Geogrid pullout test, σ_v = 93 kPa (paper §3; Alagiyawanna et al. 2001, Tensar SS-1 in
# Silica Sand No. 5). Materials of Table 1. Run: fedem-run cases/pullout_93kPa.yaml
#
# Domain (reduced from the paper's 0.68 × 0.30 × 0.62 m box, which at 15× D50 holds about a
# million spheres): the full box length and the full 0.5 m grid length (19 transverse members,
# the first 30 mm behind the front wall as in the paper), a strip of the grid's width with two of
# its eight longitudinal members, and 45 mm of sand above and below the grid. Why: the smooth side
# walls are planes of symmetry of a grid strip (the grid is periodic across its width, 37.5 mm
# per longitudinal member), and the servo walls hold σ_v at 45 mm from the grid as the air bags
# hold it at 0.31 m; what the shorter height changes is the vertical stress gradient from the
# sand's own weight (1.2 kPa over 45 mm against 93 kPa applied) and the room for dilation.
# The height's measured effect (at 49 kPa): cases/pullout_49kPa.yaml.
#
# Resolution: mean diameter 10.2 mm (30× D50, twice the paper's up-scaling) with the paper's
# standard deviation scaled in proportion (2.0 mm), so that the default run fits in 15 minutes
# on a 2-core machine; the paper's 5.1 mm is
#   fedem-run cases/pullout_93kPa.yaml --set sample.generate.mean_radius=2.55e-3 \
#                                      --set sample.generate.radius_spread=0.5e-3
# (8× the spheres and half the step: about 16× the run time).
# Run time measured (session 6, this file with η_r = 0.05, `fedem-run cases/pullout_93kPa.yaml
# --threads 1`, load 4-8 with other runs): 395 s CPU (23 min 12 s wall at that load); 4491
# spheres, 174,180 packing steps and 233,000 stage steps, all 11 stages converged, all pulls but
# the one to 15 mm by the steady clamp force. Stage-end force per width 12.0, 18.6, 25.0, 30.8,
# 34.1, 40.4, 50.0, 55.3, 54.1, 53.1 kN/m at 2.5 … 25 mm (peak 55.3 at 20 mm; the 49 kPa case:
# 33.8 at 17.5 mm). Session 5 with η_r = 0.1: 574 s CPU, 12.7 … 60.5, 56.7 kN/m.
# Session 9 (c81cdc1, `fedem-run cases/pullout_93kPa.yaml --threads 1`, cpu 0, load 2-4): 357 s
# CPU, 535 s wall; 4494 spheres (the sample has changed since session 6, as in
# cases/pullout_49kPa.yaml); the consolidation ended at its 100,000-step limit with the FE
# residual at 1.5e-3 (DE 3e-4, servos 2e-4: the floor of cases/pullout_49kPa.yaml's consolidation
# note, met by this case now and not by that one); the ten pulls converged. Stage-end force per
# width 8.70, 17.12, 25.50, 32.05, 32.74, 39.34, 42.42, 47.67, 49.48, 54.25 kN/m at 2.5 … 25 mm,
# above the 49 kPa case's (7.55 … 28.24 kN/m, same session) at every stage from 2.5 mm on.
# Session 10, the paper's resolution without the clamp lead (20415b6; 2 threads: 21.5 min wall):
# 9.57, 17.22, 25.98, 30.96, 34.89 kN/m at 2.5 … 12.5 mm, then it stopped at 14.65 mm. A sphere
# was squeezed between the front end of the grid and the front wall (overlap limit): the grid's
# end lay inside the box (origin x = 16.84 mm) and approached the wall as it was pulled.
# docs/regression.md has the figures.
# Session 11: the grid has the rigid clamp lead through the front wall (fe.geogrid.clamp_length,
# cases/pullout_49kPa.yaml, docs/geogrid.md). The paper resolution (the command above with
# --threads 1, 2e209a7, one core, the 49 kPa case on the other): 60.6 min wall, 3257 s CPU,
# 36,253 spheres, porosity 0.391, all 11 stages converged (consolidation 19,000 steps); 8.68,
# 16.16, 23.48, 31.34, 35.40, 35.90, 39.93, 42.49, 44.20, 42.79 kN/m at 2.5 … 25 mm. That is
# 12-19 % above the 49 kPa case at 15× up to its peak (10 mm) and 42-87 % above it past the peak,
# where the 49 kPa grid slips and this one keeps climbing (the paper: "slightly increased").
# F_f > F_bt at every stage (647-2956 N against 4-327 N). This curve is
# cases/reference/pullout_93kPa_15xD50.csv, the reference named below.
# This file as is with the lead (session 11, 2e209a7, `fedem-run cases/pullout_93kPa.yaml
# --threads 1`, one core, the other busy): 308 s CPU, 4492 spheres; the consolidation again ended
# at its 100,000-step limit (the FE residual floor, as in session 9); the ten pulls converged.
# 8.87, 17.47, 24.47, 30.59, 31.40, 37.45, 43.12, 45.09, 49.53, 55.93 kN/m at 2.5 … 25 mm.
# Against the 15× reference: max rel 0.297, RMS rel 0.106. Up to 10 mm it is within 3 % of the
# largest force, at 12.5 mm 9 % below, and from 20 mm on 6-30 % above.
#
# Chosen where the paper is silent (reasons in place): η_r = 0.05 (rolling limit, calibrated on
# the full triaxial cell to the sand's 29.9°); the pullout
# rate in simulated time (5 cm/s: the experiment's 1 mm/min would take 10^8 steps; each 2.5 mm
# increment is held until both domains converge, so the rate only sets how far from
# equilibrium the pull runs); servo gain γ = 0.3; one DE step per FE step (n = 1, below).
# Convergence of every stage: DE unbalanced-force ratio 0.01, servo stress error 2 %, FE residual
# ratio 1e-3 (the schema's default is 1e-4). Measured on cases/ci/pullout_49kPa.yaml (same sample,
# n = 1): tightening to FE residual 1e-4 and unbalanced force 1e-3 doubles the DE steps (57,000
# against 29,000) and moves the stage-end forces by 0.3 % at 2.5 mm and 2.8 % at 5 mm, far inside
# the scatter between samples. Past the peak the grid slides: the FE residual then stays at the
# level of the contact noise (0.4-2.5 %, measured at 15-20 mm) while the held force creeps down
# (15 mm: 37.2 to 29.7 kN/m over a 100,000-step hold, about 1 % per 10,000 steps), so a pull
# stage also ends when the clamp force changed by less than 1 % over the last 5000 steps with the
# DE converged (tolerances.clamp_force_drift; the stage reason says "clamp force steady").
# Measured on the session-5 run with n = 1 (holds of 100,000 steps at 15, 17.5 and 20 mm): it
# would have ended those holds after 52,000, 22,000 and 28,000 steps at forces 6 %, 2 % and 3 %
# above the 100,000-step ones; before the peak every hold ends on the residual first.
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
    box_max: [0.68, 0.075, 0.0908]
    method: pack                # radius expansion to the paper's porosity (§3.1: n = 0.39)
    distribution: normal
    mean_radius: 5.1e-3
    radius_spread: 1.0e-3
    seed: 49   # the same sample as the 49 kPa case
    pack:
      target_porosity: 0.39
      # Grown without friction from the start: in slabs 4.5 diameters thick the target cannot be
      # reached (the pack jams at n = 0.424 whatever the schedule), and the default schedule
      # (friction halved at each jam) reaches the same porosity in 281,940 steps against 174,180
      # (session 4: 0.4245 against 0.4244). Friction is restored before the sample is relaxed.
      initial_friction_factor: 0
box: {min: [0, 0, 0], max: [0.68, 0.075, 0.0908]}
fe:
  mesh: geogrid
  geogrid:                      # SS-1 ribs (docs/geogrid.md), a strip of two longitudinal members
    length: 0.5
    width: 0.075
    longitudinal_count: 2
    transverse_count: 19
    origin: [0.01684, 0, 0.0454]  # first transverse member 30 mm from the front wall (x = 0)
    clamp_length: 0.03             # the rigid clamp runs out through the front wall (its end 13 mm outside):
                                   # no sand can be caught between the grid's end and the wall
  clamp_set: clamp
coupling:
  n_substeps: 1                 # the paper's rule for this grid; measured reasons: cases/pullout_49kPa.yaml
stages:
  - name: consolidate           # air bags: σ_v on top and bottom; the clamp holds the
                                # grid's front end (a case that pulls constrains it from the start)
    walls:
      - {wall: z_min, control: servo, stress: 93e3}
      - {wall: z_max, control: servo, stress: 93e3}
    # Limit 100,000 steps (it converges in 15,000 with seed 49). The full 49 kPa case with η_r =
    # 0.05 and the CI variant with seed 14 reached it: the DE balanced while the FE residual stayed
    # at the 1-2e-2 noise floor of the light relaxation nodes (cases/pullout_49kPa.yaml). Such a
    # stage is reported as not converged; the pulls then converge normally.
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
  - name: pull to 7.5 mm
    clamp: {velocity: 0.05, displacement: 2.5e-3, direction: [-1, 0, 0]}
    tolerances: {unbalanced_force: 0.01, servo_stress: 0.02, fe_residual: 1e-3, clamp_force_drift: 0.01, clamp_force_window: 5000}
    limits: {max_steps: 100000}
    check_every: 1000
  - name: pull to 10.0 mm
    clamp: {velocity: 0.05, displacement: 2.5e-3, direction: [-1, 0, 0]}
    tolerances: {unbalanced_force: 0.01, servo_stress: 0.02, fe_residual: 1e-3, clamp_force_drift: 0.01, clamp_force_window: 5000}
    limits: {max_steps: 100000}
    check_every: 1000
  - name: pull to 12.5 mm
    clamp: {velocity: 0.05, displacement: 2.5e-3, direction: [-1, 0, 0]}
    tolerances: {unbalanced_force: 0.01, servo_stress: 0.02, fe_residual: 1e-3, clamp_force_drift: 0.01, clamp_force_window: 5000}
    limits: {max_steps: 100000}
    check_every: 1000
  - name: pull to 15.0 mm
    clamp: {velocity: 0.05, displacement: 2.5e-3, direction: [-1, 0, 0]}
    tolerances: {unbalanced_force: 0.01, servo_stress: 0.02, fe_residual: 1e-3, clamp_force_drift: 0.01, clamp_force_window: 5000}
    limits: {max_steps: 100000}
    check_every: 1000
  - name: pull to 17.5 mm
    clamp: {velocity: 0.05, displacement: 2.5e-3, direction: [-1, 0, 0]}
    tolerances: {unbalanced_force: 0.01, servo_stress: 0.02, fe_residual: 1e-3, clamp_force_drift: 0.01, clamp_force_window: 5000}
    limits: {max_steps: 100000}
    check_every: 1000
  - name: pull to 20.0 mm
    clamp: {velocity: 0.05, displacement: 2.5e-3, direction: [-1, 0, 0]}
    tolerances: {unbalanced_force: 0.01, servo_stress: 0.02, fe_residual: 1e-3, clamp_force_drift: 0.01, clamp_force_window: 5000}
    limits: {max_steps: 100000}
    check_every: 1000
  - name: pull to 22.5 mm
    clamp: {velocity: 0.05, displacement: 2.5e-3, direction: [-1, 0, 0]}
    tolerances: {unbalanced_force: 0.01, servo_stress: 0.02, fe_residual: 1e-3, clamp_force_drift: 0.01, clamp_force_window: 5000}
    limits: {max_steps: 100000}
    check_every: 1000
  - name: pull to 25.0 mm
    clamp: {velocity: 0.05, displacement: 2.5e-3, direction: [-1, 0, 0]}
    tolerances: {unbalanced_force: 0.01, servo_stress: 0.02, fe_residual: 1e-3, clamp_force_drift: 0.01, clamp_force_window: 5000}
    limits: {max_steps: 100000}
    check_every: 1000
outputs:
  every_steps: 2000
  profiles:                     # Figs. 6 and 7: along longitudinal member 0 (points at s < 0 are
                                # the rigid clamp lead: the clamp's displacement, tension NaN)
    - {name: member0, point: [0.01684, 0.01875, 0.0454], direction: [1, 0, 0], tolerance: 3e-3, quantity: tension}
references:
  # This case at the paper's resolution (15× D50, the command in the file's header; session 11,
  # with the clamp lead): the error of a run at this file's 30× against it is the up-scaling
  # error (reported, not checked).
  - {name: paper_resolution, file: reference/pullout_93kPa_15xD50.csv, x: clamp_displacement, y: clamp_force_per_width,
     model_points: stage_ends}
