# Direct shear test of the footing sand (paper §4.1, Table 2), full case.
#
# What it calibrates: the paper chose the particle parameters of Table 2 so that a numerical
# direct shear test gave the laboratory peak friction angle of the footing sand, 41° (D_r 70 %).
# This case: the sand is rained in 25 mm layers (the paper's placement, §4.1) into a split box of
# smooth rigid walls; the lower half's side walls are fixed, the upper half's side walls move
# together along +x; a servo top wall holds the normal stress. Recorded: shear displacement,
# shear stress τ = (resisting force on the upper walls) / (nominal area L × W), normal stress and
# the mobilised friction angle atan(τ/σ_n) (series shear_friction_angle; its maximum is the peak).
#
# The split box uses finite walls (walls[].axis, half_u): each side wall covers only its half's
# height, z in [0, 0.10] m (lower) or [0.10, 0.40] m (upper); the shear plane is z = 0.10 m, the
# middle of the ~0.2 m deep bed.
#
# Full case: a 300 × 300 mm box (about 30 mean diameters), 8 layers (~200 mm), 20 mm of shear
# (6.7 % of L), ~17,000 spheres. The CI variant is cases/ci/direct_shear_footing_sand.yaml (the
# same test at half the size; its measured peak, 37.5°, misses the paper's 41°: see there).
#
# Parameters the paper does not give, chosen here:
#   η_r = 0.1              rolling friction coefficient (the project's value for both sands,
#                          fedem/de/paper_materials.hpp); Table 2 gives β_r = 0.01 only.
#   σ_n = 50 kPa           the normal stress of the paper's direct shear tests is not stated;
#                          50 kPa is of the order of the vertical stress in the footing's
#                          influence zone at the pressures of Fig. 11.
#   box 300 × 300 mm       a laboratory box is 60-100 mm wide for the real sand; at 20 × D50 the
#                          particles need a box ~15 mean diameters wide to shear more than a few
#                          grains across.
#   smooth walls           friction 0 on every wall (the experiment's walls were polished, §4.1);
#                          the upper half is pushed by its trailing wall.
#   shear speed 0.04 m/s   inertial number I ≈ 5e-4 for a ~10 d shear band (quasi-static, < 1e-3).
#   top wall max_speed     0.5 m/s so it closes the ~0.2 m above the deposited bed in 0.4 s.
#
# Run time measured (session 6, `fedem-run cases/direct_shear_footing_sand.yaml --threads 1`,
# OMP_WAIT_POLICY=passive, 2-core machine at load 2-7 with other runs and builds): the run STOPPED
# on a DE instability at 18.7 of its 20 mm of shear, after 915 s CPU (38 min wall): deposition
# 333,533 DE steps (porosity 0.460), consolidation 42,800 steps, then 95,960 steps of shear before
# "a contact overlap reached 99.7 % of the smaller radius (limit 50 %)" at t = 0.857 s (Δt
# 8.8e-6 s, well under its bound 2.9e-5 s, so not the step). Likely cause, not yet confirmed: the
# zero-gap split box. The upper walls' lower rims are knife edges at the shear plane; a sphere of
# the lower half whose top stands above z = 0.10 m is met by the moving trailing rim, pushed down
# into the locked sand below, and cannot get out of the way. A laboratory box has a gap and
# walls of some thickness. The CI variant (half the size) has not met it. The series up to the
# stop is in the output (nothing written is lost).
# Measured result up to the stop: mobilised friction angle 16.6° at 2 mm, 26.1° at 5 mm, 31.7° at
# 10 mm, 31.9° at 15 mm, 32.5° at 18 mm, largest 32.9° at 16.9 mm, still rising, with no peak
# and softening. The paper's target is 41°; the CI variant gives 37.5°. A known miss, as in the CI case.
run:
  local_damping: 0.2             # Table 2
materials:
  particle:                      # Table 2: ρ 2650, E 38 MPa, K_T/K_N 0.25, tan φ 0.68, β_r 0.01
    young_modulus: 3.8e7
    stiffness_ratio: 0.25
    friction_angle: 34.216       # atan(0.68)
    rolling_stiffness: 0.01
    rolling_limit: 0.1           # η_r: not in the paper (see above)
    density: 2650
  wall:
    young_modulus: 3.8e7
    stiffness_ratio: 0.25
    friction_angle: 0
sample:
  source: generate
  generate:
    method: deposit
    box_min: [0, 0, 0]
    box_max: [0.30, 0.30, 0.40]  # z: cap of the released clouds
    distribution: normal         # diameters mean 10.2 mm (20 × D50 0.51 mm), std 2.0 mm, truncated ±2σ
    mean_radius: 5.1e-3
    radius_spread: 1.0e-3
    seed: 1
    deposit: {layers: 8, layer_thickness: 0.025}
walls:
  - {name: floor, point: [0.15, 0.15, 0], normal: [0, 0, 1]}
  - {name: lower_x_min, point: [0, 0.15, 0.05], normal: [1, 0, 0], axis: [0, 0, 1], half_u: 0.05}
  - {name: lower_x_max, point: [0.30, 0.15, 0.05], normal: [-1, 0, 0], axis: [0, 0, 1], half_u: 0.05}
  - {name: lower_y_min, point: [0.15, 0, 0.05], normal: [0, 1, 0], axis: [0, 0, 1], half_u: 0.05}
  - {name: lower_y_max, point: [0.15, 0.30, 0.05], normal: [0, -1, 0], axis: [0, 0, 1], half_u: 0.05}
  - {name: upper_x_min, point: [0, 0.15, 0.25], normal: [1, 0, 0], axis: [0, 0, 1], half_u: 0.15}
  - {name: upper_x_max, point: [0.30, 0.15, 0.25], normal: [-1, 0, 0], axis: [0, 0, 1], half_u: 0.15}
  - {name: upper_y_min, point: [0.15, 0, 0.25], normal: [0, 1, 0], axis: [0, 0, 1], half_u: 0.15}
  - {name: upper_y_max, point: [0.15, 0.30, 0.25], normal: [0, -1, 0], axis: [0, 0, 1], half_u: 0.15}
  - {name: top, point: [0.15, 0.15, 0.40], normal: [0, 0, -1], area: 0.09, max_speed: 0.5}
direct_shear:
  upper_walls: [upper_x_min, upper_x_max, upper_y_min, upper_y_max]
  normal_wall: top
  direction: [1, 0, 0]
  area: 0.09
  from_stage: shear
stages:
  - name: consolidate            # σ_n = 50 kPa on the deposited bed
    walls:
      - {wall: top, control: servo, stress: 50.0e3}
    tolerances: {unbalanced_force: 0.01, servo_stress: 0.01}
    limits: {max_steps: 600000}
  - name: shear                  # 20 mm at 0.04 m/s: 0.5 s
    walls:
      - {wall: top, control: servo, stress: 50.0e3}
      - {wall: upper_x_min, control: velocity, velocity: [0.04, 0, 0]}
      - {wall: upper_x_max, control: velocity, velocity: [0.04, 0, 0]}
      - {wall: upper_y_min, control: velocity, velocity: [0.04, 0, 0]}
      - {wall: upper_y_max, control: velocity, velocity: [0.04, 0, 0]}
    duration: 0.5                # displacement controlled: ends when the travel is applied
    limits: {max_steps: 10000000}
outputs:
  every_steps: 500
  snapshots: false
  series: [time, stage, steps, unbalanced_force, shear_displacement, shear_stress, normal_stress, shear_friction_angle]
  stress_cells:
    - {name: centre_column, point: [0.15, 0.15, 0.20], direction: [0, 0, -1], size: 0.02, width: 0.10, count: 10}
