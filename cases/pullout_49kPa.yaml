# Geogrid pullout test, σ_v = 49 kPa (paper §3; Alagiyawanna et al. 2001, Tensar SS-1 in
# Silica Sand No. 5). Materials of Table 1. Run: fedem-run cases/pullout_49kPa.yaml
#
# Domain (reduced from the paper's 0.68 × 0.30 × 0.62 m box, which at 15× D50 holds about a
# million spheres): the full box length and the full 0.5 m grid length (19 transverse members,
# the first 30 mm behind the front wall as in the paper), a strip of the grid's width with two of
# its eight longitudinal members, and 45 mm of sand above and below the grid. Why: the smooth side
# walls are planes of symmetry of a grid strip (the grid is periodic across its width, 37.5 mm
# per longitudinal member), and the servo walls hold σ_v at 45 mm from the grid as the air bags
# hold it at 0.31 m; what the shorter height changes is the vertical stress gradient from the
# sand's own weight (1.2 kPa over 45 mm against 49 kPa applied) and the room for dilation.
# Measured effect of the height (session 5, η_r = 0.1, cases/ci/pullout_49kPa.yaml with 30, 45 and 60 mm
# above and below the grid, seeds 49, 11 and 12 each; stage-end force per width at 2.5 / 5 mm):
#   30 mm: 4942-7746 / 8551-10967 N/m, mean 6155 / 9939
#   45 mm: 4809-5588 / 8307-8981 N/m, mean 5253 / 8598
#   60 mm: 7047-8052 / 9568-11747 N/m, mean 7710 / 10513
# The means move by -15 % to +25 % from 30 mm, not in order of height, while the seeds of one
# height differ by up to 33 %: at three samples per height the effect is not resolved from the
# sample scatter, so the bound stated for the reduction is that scatter (35 %, the CI tolerance),
# not a smaller figure. docs/regression.md has the command.
#
# Resolution: mean diameter 10.2 mm (30× D50, twice the paper's up-scaling) with the paper's
# standard deviation scaled in proportion (2.0 mm), so that the default run fits in 15 minutes
# on a 2-core machine; the paper's 5.1 mm is
#   fedem-run cases/pullout_49kPa.yaml --set sample.generate.mean_radius=2.55e-3 \
#                                      --set sample.generate.radius_spread=0.5e-3
# (8× the spheres, half the step). Run end to end (session 9, commit c81cdc1, 2 threads):
# 36,264 spheres, 53 min wall, 5201 s CPU (1.4 h; builds shared the machine for the first half
# hour); packed to porosity 0.391 (the paper's 0.39; 341,080 steps), where this file's 30× jams
# at 0.425: the slabs above and below the grid are 9 diameters thick there against 4.5 here;
# all 11 stages converged, the consolidation in 24,000 steps. Stage-end force per width 8.10,
# 14.85, 21.84, 25.73, 26.14, 21.67, 21.73, 22.50, 24.47, 26.36 kN/m at 2.5 … 25 mm (peak
# 26.1 kN/m at 12.5 mm): the reference this case named until session 11 (without the clamp lead).
# This file as is against it (session 9, c81cdc1, `fedem-run cases/pullout_49kPa.yaml --threads
# 1`, cpu 0, load 2.3-3.9): 4494 spheres, 351 s wall, 312 s CPU; 7.55, 14.83, 21.69, 26.56,
# 26.90, 27.35, 29.19, 25.53, 27.14, 28.24 kN/m: within 7 % of the paper resolution up to the
# peak (12.5 mm: +2.9 %), 26-34 % above it at 15 and 17.5 mm, where the paper resolution's
# grid slips after its peak and this one's keeps climbing; max rel 0.283, RMS rel 0.120 (the
# summary's paper_resolution row). So the 30× default answers the pre-peak curve; past the peak
# it is a sample of the slip, not the paper resolution's curve.
# Consolidation at c81cdc1: converged in 15,000 steps at 30× (FE residual 7.7e-4) and 24,000 at
# 15×. The floor described at the consolidation stage below was met by the session 5-7 samples
# of this file; the sample has changed since (packing in 155,230 steps against 174,180, 4494
# spheres against 4491; not bisected), so the session-6 forces (10.3, 15.4, 20.6, 26.6, 28.0,
# 32.6, 33.8, 31.7, 30.0, 25.9 kN/m; 286 s wall, 566 s CPU on 2 threads) are of another sample.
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
#
# Session 11: the clamp lead (fe.geogrid.clamp_length below). The grid's front end is inside the
# box, at origin x = 16.84 mm. Clamped there, the end face approached the front wall as it was
# pulled and pressed sand against it; at 15× and 93 kPa it crushed a sphere and stopped the run
# (session 10, docs/regression.md). The longitudinal members now continue 30 mm ahead of the end,
# out through the wall, and the clamp holds the whole lead rigidly (the paper's "non-deformable
# clamp", docs/geogrid.md). The clamp displacement is still the displacement of the grid's front
# end. This file's run with the lead (2e209a7, `fedem-run cases/pullout_49kPa.yaml --threads 1`,
# one core, the other busy): 288 s CPU, 4492 spheres, all 11 stages converged; 7.51, 14.59,
# 20.97, 26.00, 25.50, 26.62, 28.76, 23.68, 25.91, 28.22 kN/m at 2.5 … 25 mm (−7.2 % to −0.1 %
# from the session-9 figures above). Against the paper-resolution reference of session 11: max
# rel 0.217, RMS rel 0.089, within 3.1 % of the largest force up to 12.5 mm, and +17.5 / +21.7 %
# at 15 / 17.5 mm.
# The paper resolution with the lead (session 11, 2e209a7, the command above with --threads 1,
# one core; the 93 kPa case ran on the other): 64.5 min wall, 3453 s CPU, 36,253 spheres at
# porosity 0.391, all 11 stages converged; 7.33, 13.86, 20.93, 26.87, 24.95, 21.68, 22.65,
# 23.08, 23.58, 28.24 kN/m (peak 26.9 at 10 mm). This is now cases/reference/pullout_49kPa_15xD50.csv.
# It differs from the session-9 curve by at most 7.1 % of its largest force.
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
    seed: 49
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
  # n = 1, the paper's rule n <= floor(Δt_FE / Δt_DE) (§2.4): with the grid's physical masses its
  # stable step (ribs 0.76 mm thick, polypropylene of about 900 kg/m³: h / √(E/ρ) ≈ 4e-7 s) is
  # below the DE step (5.5e-6 s), so n = 1. The relaxation masses that make Δt_FE = n Δt_DE stable grow as n², and the grid with
  # n = 10 is about 10^4 times as heavy as the real one. Measured on cases/ci/pullout_49kPa.yaml,
  # same sample, 1 thread (docs/regression.md, error against run time): n = 1 ends the pulls at
  # 4848 and 9040 N/m in 23 s of CPU; the tightest run (n = 1, FE residual 1e-4, unbalanced force
  # 1e-3) at 4864 and 9302 N/m; a 4× slower pull with n = 1 within 0.9 % of it. n = 10 gave
  # 4553 and 8039 N/m in 54 s, and stayed 12 % below with tighter tolerances or a 4× slower pull
  # (n = 5: the same): the heavy grid settles into another equilibrium, and takes 2.3× as long.
  n_substeps: 1
stages:
  - name: consolidate           # air bags: σ_v on top and bottom; the clamp holds the
                                # grid's front end (a case that pulls constrains it from the start)
    walls:
      - {wall: z_min, control: servo, stress: 49e3}
      - {wall: z_max, control: servo, stress: 49e3}
    # Limit 100,000 steps. With η_r = 0.05 (session 6) this case's consolidation reaches it: the DE
    # balanced to 2.7e-5 and the servos to 2e-4, while the FE residual stayed at 1.0-1.5e-2 (0.0115
    # at the limit). With η_r = 0.1 it converged in 16,000 steps; the CI variant with seed 14
    # showed the same floor (1.2-1.9e-2 over 300,000 steps; n = 10 converged after 84,000). The
    # stage is reported as not converged and the pulls then converge normally. Tried, no effect:
    # (1) the residual against the gross contact load (a node of the one-layer grid carries
    # contacts of one face only); (2) session 7: the residual averaged over each 1000-step check
    # window, which ended at the same 0.0115 - the floor is not step-to-step contact jitter but a
    # persistent residual that decays very slowly (1.25e-2 to 1.05e-2 over 90,000 steps), the
    # pattern of an over-damped relaxation. Series fe_damping (session 7) shows it: the adaptive
    # c is 3e3-1.3e4 1/s while the residual falls, then from about 6000 steps on 7e4-3.3e5 1/s
    # (median 1.8e5, half its cap 2/Δt = 3.8e5): our reading: the contact loads make the increment
    # jitter, so its Rayleigh quotient follows the stiffest modes. A fixed c = 2000 1/s (restarted from the
    # consolidated sand) fell only from 6.7e-3 to 3.4e-3 over 20,000 steps. A fixed c = 200 1/s
    # (--set fe.damping=fixed --set fe.damping_coefficient=200, restarted from the consolidated
    # sand) passed the window-averaged check of (2) after 10,000 steps, but the instantaneous residual was then
    # 1.7e-2 (an oscillation averaged away), so neither was adopted. Without the clamp (a case
    # with no pull stage leaves the grid free) the same sand converged in 29,000 steps.
    # (3) fe.damping_smoothing 0.99 (the adaptive rule's quotient of the increment averaged over
    # ~100 steps, session 7): c stayed at 5e2-1e4 1/s and this consolidation converged after
    # 13,000 steps; the whole case took 275 s CPU on one thread, all 11 stages converged, forces
    # within 3 % of the ones above up to 12.5 mm and 10-25 % lower past the peak (peak 29.5 kN/m
    # at 15 mm). But cases/pullout_93kPa.yaml, which converges in 15,000 steps without it, then
    # ran into the 100,000-step limit at FE residual 0.0078. One case better, one worse: not
    # adopted; the option stays (default 0), with its test.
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
  # This case at the paper's resolution (15× D50, the command in the file's header): the error of
  # a run at this file's 30× against it is the up-scaling error (reported, not checked).
  - {name: paper_resolution, file: reference/pullout_49kPa_15xD50.csv, x: clamp_displacement, y: clamp_force_per_width,
     model_points: stage_ends}
