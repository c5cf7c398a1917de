# Direct shear test of the footing sand (paper §4.1, Table 2), CI variant.
#
# Regression: tests/regression runs it and compares the mobilised friction angle with the
# reference below; tests/regression/paper_statements_test.cpp checks its peak against the
# paper's 41° (a known miss, see "Measured").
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
# height, z in [0, 0.05] m (lower) or [0.05, 0.20] m (upper); the shear plane is z = 0.05 m, the
# middle of the ~0.1 m deep bed. The frames are 20 mm thick at the shear plane: the lower frame's
# leading top face (lower_lip, fixed) and the upper frame's trailing bottom face (upper_lid,
# moving with the upper walls), so that no sand runs out where the upper box overhangs the lower
# one (the full case says what happened without them).
#
# CI variant: a 150 × 150 mm box (about 15 mean diameters), 4 layers (~100 mm), 10 mm of shear
# (6.7 % of L). The full case is cases/direct_shear_footing_sand.yaml.
#
# Parameters the paper does not give, chosen here:
#   η_r = 0.1              rolling friction coefficient (the project's value for both sands,
#                          fedem/de/paper_materials.hpp); Table 2 gives β_r = 0.01 only.
#   σ_n = 50 kPa           the normal stress of the paper's direct shear tests is not stated;
#                          50 kPa is of the order of the vertical stress in the footing's
#                          influence zone at the pressures of Fig. 11.
#   box 150 × 150 mm       a laboratory box is 60-100 mm wide for the real sand; at 20 × D50 the
#                          particles need a box ~15 mean diameters wide to shear more than a few
#                          grains across.
#   smooth walls           friction 0 on every wall (the experiment's walls were polished, §4.1);
#                          the upper half is pushed by its trailing wall.
#   shear speed 0.02 m/s   inertial number I ≈ 5e-4 for a ~10 d shear band (quasi-static, < 1e-3).
#   top wall max_speed     0.5 m/s so it closes the ~0.1 m above the deposited bed in 0.2 s.
#   raining friction 5°    sample.generate.deposit.friction_angle: rained and settled with tan 5°
#                          between the spheres, tested with Table 2's 0.68: the calibrated
#                          parameter (cases/direct_shear_footing_sand.yaml: 40.7° in the full box).
#
# Measured: see the note at the end of this file.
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
    box_max: [0.15, 0.15, 0.20]  # z: cap of the released clouds
    distribution: normal         # diameters mean 10.2 mm (20 × D50 0.51 mm), std 2.0 mm, truncated ±2σ
    mean_radius: 5.1e-3
    radius_spread: 1.0e-3
    seed: 1
    deposit: {layers: 4, layer_thickness: 0.025, friction_angle: 5}  # raining friction: header
walls:
  - {name: floor, point: [0.075, 0.075, 0], normal: [0, 0, 1]}
  - {name: lower_x_min, point: [0, 0.075, 0.025], normal: [1, 0, 0], axis: [0, 0, 1], half_u: 0.025}
  - {name: lower_x_max, point: [0.15, 0.075, 0.025], normal: [-1, 0, 0], axis: [0, 0, 1], half_u: 0.025}
  - {name: lower_y_min, point: [0.075, 0, 0.025], normal: [0, 1, 0], axis: [0, 0, 1], half_u: 0.025}
  - {name: lower_y_max, point: [0.075, 0.15, 0.025], normal: [0, -1, 0], axis: [0, 0, 1], half_u: 0.025}
  - {name: upper_x_min, point: [0, 0.075, 0.125], normal: [1, 0, 0], axis: [0, 0, 1], half_u: 0.075}
  - {name: upper_x_max, point: [0.15, 0.075, 0.125], normal: [-1, 0, 0], axis: [0, 0, 1], half_u: 0.075}
  - {name: upper_y_min, point: [0.075, 0, 0.125], normal: [0, 1, 0], axis: [0, 0, 1], half_u: 0.075}
  - {name: upper_y_max, point: [0.075, 0.15, 0.125], normal: [0, -1, 0], axis: [0, 0, 1], half_u: 0.075}
  # The frames' thickness t = 0.02 m at the shear plane (see the header): the lower frame's leading
  # top face, fixed, and the upper frame's trailing bottom face, moving with the upper walls.
  - {name: lower_lip, point: [0.16, 0.075, 0.05], normal: [0, 0, 1], axis: [1, 0, 0], half_u: 0.01, half_v: 0.075}
  - {name: upper_lid, point: [-0.01, 0.075, 0.05], normal: [0, 0, -1], axis: [1, 0, 0], half_u: 0.01, half_v: 0.075}
  - {name: top, point: [0.075, 0.075, 0.20], normal: [0, 0, -1], area: 0.0225, max_speed: 0.5}
direct_shear:
  upper_walls: [upper_x_min, upper_x_max, upper_y_min, upper_y_max, upper_lid]
  normal_wall: top
  direction: [1, 0, 0]
  area: 0.0225
  from_stage: shear
stages:
  - name: consolidate            # σ_n = 50 kPa on the deposited bed
    walls:
      - {wall: top, control: servo, stress: 50.0e3}
    tolerances: {unbalanced_force: 0.01, servo_stress: 0.01}
    limits: {max_steps: 300000}
  - name: shear                  # 10 mm at 0.02 m/s: 0.5 s
    walls:
      - {wall: top, control: servo, stress: 50.0e3}
      - {wall: upper_x_min, control: velocity, velocity: [0.02, 0, 0]}
      - {wall: upper_x_max, control: velocity, velocity: [0.02, 0, 0]}
      - {wall: upper_y_min, control: velocity, velocity: [0.02, 0, 0]}
      - {wall: upper_y_max, control: velocity, velocity: [0.02, 0, 0]}
      - {wall: upper_lid, control: velocity, velocity: [0.02, 0, 0]}
    duration: 0.5                # displacement controlled: ends when the travel is applied
    limits: {max_steps: 10000000}
outputs:
  every_steps: 500
  snapshots: false
  series: [time, stage, steps, unbalanced_force, shear_displacement, shear_stress, normal_stress, shear_friction_angle]
  stress_cells:
    - {name: centre_column, point: [0.075, 0.075, 0.10], direction: [0, 0, -1], size: 0.02, width: 0.05, count: 5}
references:
  # fedem's own run of this case (seed 1, header of the CSV), every record of the shear stage
  # (from_stage: shear: the consolidation is recorded at shear displacement 0 with φ between −5°
  # and 0° while the servo lid still moves; compared too, those records shared x = 0 and the
  # identical run scored rms_rel 0.038, max_rel 0.39; now it scores 0). Measure rms_rel (RMS of
  # the difference over the reference's largest value). Tolerance 0.10 from the scatter between
  # samples: seed 2 against seed 1, shear stage only, rms_rel 0.076, max_rel 0.116 (peaks 34.8°
  # and 37.5°; 0.074 with the consolidation records in), same build; only one other seed was run,
  # so this is a thin estimate of the scatter. Session 8 (rained with tan 5°): seed 2 against seed 1
  # rms_rel 0.060, max_rel 0.126; the tolerance stays 0.10.
  - {name: ci_reference, file: reference/direct_shear_footing_sand.csv, x: shear_displacement,
     y: shear_friction_angle, tolerance: 0.10, tolerance_measure: rms_rel, from_stage: shear}
#
# Measured (session 4; `fedem-run cases/ci/direct_shear_footing_sand.yaml --threads 1`,
# OMP_WAIT_POLICY=passive, portable build, on the 2-core machine shared with two other
# developers, load average 6.4 at the start and 12.2 at the end, so wall ≫ CPU):
#   run time 78.4 s CPU (77.0 s user), 382 s wall; 2238 spheres deposited in 190,210 DE steps
#   (porosity 0.460 of the bed), consolidation 21,700 steps, shear 53,057 steps (0.5 s). An
#   earlier session's note (deposition alone 368 s CPU at load ~12, the run then ended on an
#   output-file lock) was not confirmed: the whole run takes 78 s CPU.
#   CI budget: 3 minutes on 2 cores is met on CPU time (the other CI cases are counted so too).
#   Peak mobilised friction angle 37.5° at 9.5 mm of shear (37.2° at the end, 10 mm): the curve
#   rises to a plateau without a drop (a loose deposited bed, porosity 0.46; the laboratory sand
#   at D_r 70 % and 17.14 kN/m³ has porosity 0.34, below what near-uniform spheres reach).
#   Target 41°: MISSED by 3.5°; reported, not tuned (paper_statements_test.cpp registers the 41°
#   ± 2° check as a known miss, WILL_FAIL).
#   Session 7, with the frame plates (lower_lip, upper_lid): 50.7 s wall / 39.2 s CPU at load
#   2-3 before them, the same 2238 spheres, consolidation 21,700 steps, shear 52,828 steps; peak
#   37.7° at 8.3 mm, 36.3° at 10 mm (without the plates, same build: 37.5° at 9.5 mm, 37.2° at
#   10 mm); against the reference made without them rms_rel 0.012. No sphere left the box (without
#   the plates 8 had fallen below the shear plane outside the lower box). The reference was remade
#   with the plates.
#   Seed 2 (same case, --set sample.generate.seed=2; load ~10-12): 2225 spheres, porosity 0.468,
#   peak 34.8° at 9.7 mm, 73.1 s CPU.
#   Rolling-limit sweep (η_r is not in the paper; --set materials.particle.rolling_limit=..., seed 1,
#   deposit and test with the same η_r; load ~10-13): η_r 0.1: 37.5°; 0.2: 37.1°; 0.3: 40.1°
#   (peaks; porosities 0.460, 0.466, 0.463; 67-78 s CPU each). The differences are of the order
#   of the seed-to-seed scatter (2.6° between seeds 1 and 2), so one run per value does not
#   calibrate η_r; η_r stays 0.1, the value the footing cases use. A calibration would need
#   several seeds per value (and the footing cases' references remade with the chosen value).
# Session 8, rained with tan 5° (the calibration, in the full case's header; same build for the
# sweep, one core, load ~2): 2238 spheres, porosity 0.419, deposited in 207,816 DE steps,
# consolidation 22,800, shear 55,356; 47.7 s CPU. Peak 41.4° at 8.3 mm (31.6°, 40.3°, 39.7° at 2,
# 5, 10 mm). Seed 2: porosity 0.421, peak 41.5° at 9.1 mm. The paper's 41° ± 2° holds for both
# (paper_statements_test.cpp no longer registers it as a known miss). The reference was remade.
