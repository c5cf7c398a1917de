# Drained triaxial compression of the pullout sand (paper §3.1, Table 1), CI variant.
#
# Regression: tests/regression runs it and compares the mobilised friction angle with the
# reference below; tests/regression/paper_statements_test.cpp checks its peak against the
# paper's 29.9°.
#
# What it calibrates: the paper chose the particle parameters of Table 1 so that a numerical
# triaxial test gave the laboratory peak friction angle of Silica Sand No. 5, 29.9° (D_r 70 %).
# This case runs that test on a cuboid cell of six smooth rigid walls (a "true triaxial" cell
# with σ2 = σ3): σ3 held by servo walls x_max and y_max (x_min, y_min fixed), axial strain by
# the top wall z_max moving down at constant speed, z_min fixed. The mobilised friction angle
# sin φ = (σ1 − σ3)/(σ1 + σ3) is recorded from the wall stresses (series friction_angle); its
# maximum is the peak friction angle.
#
# CI variant: a 50 mm cube (about 10 mean diameters a side, ~1000 spheres) and 12 % axial
# strain. A cube, not the laboratory's height = 2 × width: with frictionless platens there is no
# end restraint for the slenderness to dilute, and a 50 × 50 × 100 mm cell took over 9 minutes
# to pack on the loaded machine. The full case is cases/triaxial_pullout_sand.yaml.
#
# Parameters the paper does not give, chosen here:
#   η_r = 0.05           rolling friction coefficient, calibrated: Table 1 gives β_r = 0.05 only,
#                        and the paper matched the triaxial test with tan φ and E (§3.1); η_r is
#                        the one free particle parameter left. On the full cell
#                        (cases/triaxial_pullout_sand.yaml, session 6) η_r = 0.1 peaks at 32.3°,
#                        0.05 at 29.7° (seed 1) and 29.5° (seed 2) against the target 29.9°.
#   σ3 = 49 kPa          the confining stress of the paper's triaxial tests is not stated; 49 kPa
#                        is the lower vertical stress of the pullout tests the sand serves.
#   no gravity           the weight over the cell height (~1.6 kPa) is small against σ3 and would
#                        only make the stress non-uniform.
#   pack: porosity 0.39  the paper's sample porosity (§3.1), measured one largest diameter
#                        (7.1 mm) inside the smooth walls (their looser wall layer cannot reach
#                        0.39 in a cell this small; the same choice as fedem-run --demo);
#                        growth starts at 0.25 × the friction (the packing lowers it further
#                        at each jam and restores it before relaxing; starting lower saves the
#                        first jams' steps).
#   axial speed 0.025 m/s axial strain rate 0.5 /s; inertial number I = ε̇ d sqrt(ρ/σ3) ≈ 6e-4,
#                        quasi-static (I < 1e-3).
#   servo gain 0.3, max speed 0.05 m/s (wall defaults).
#
# Measured run time and results: see the note at the end of this file.
run:
  gravity: [0, 0, 0]
  local_damping: 0.2           # Table 1
materials:
  particle:                    # Table 1: ρ 2640, E 100 MPa, K_T/K_N 0.1, tan φ 0.54, β_r 0.05
    young_modulus: 1.0e8
    stiffness_ratio: 0.1
    friction_angle: 28.369     # atan(0.54)
    rolling_stiffness: 0.05
    rolling_limit: 0.05        # η_r: not in the paper, calibrated (see above)
    density: 2640
  wall:                        # smooth rigid walls: no friction (as the paper's box, §3.2)
    young_modulus: 1.0e8
    stiffness_ratio: 0.1
    friction_angle: 0
sample:
  source: generate
  generate:
    method: pack
    box_min: [0, 0, 0]
    box_max: [0.05, 0.05, 0.05]
    distribution: normal       # diameters mean 5.1 mm (15 × D50 0.34 mm), std 1.0 mm, truncated ±2σ
    mean_radius: 2.55e-3
    radius_spread: 0.5e-3
    seed: 1
    pack:
      target_porosity: 0.39
      measurement_margin: 7.1e-3
      initial_friction_factor: 0.25   # compaction starts at a quarter of the friction (fewer jams)
box: {min: [0, 0, 0], max: [0.05, 0.05, 0.05]}
triaxial:
  from_stage: shear
stages:
  - name: consolidate          # isotropic σ3 = 49 kPa on x_max, y_max, z_max
    walls:
      - {wall: x_max, control: servo, stress: 49.0e3}
      - {wall: y_max, control: servo, stress: 49.0e3}
      - {wall: z_max, control: servo, stress: 49.0e3}
    tolerances: {unbalanced_force: 0.01, servo_stress: 0.01}
    limits: {max_steps: 200000}
  - name: shear                # 12 % axial strain of the 50 mm cell at 0.025 m/s: 0.24 s
    walls:
      - {wall: x_max, control: servo, stress: 49.0e3}
      - {wall: y_max, control: servo, stress: 49.0e3}
      - {wall: z_max, control: velocity, velocity: [0, 0, -0.025]}
    duration: 0.24             # displacement controlled: ends when the strain is applied
    limits: {max_steps: 10000000}
outputs:
  every_steps: 500
  snapshots: false
  series: [time, stage, steps, unbalanced_force, axial_strain, volumetric_strain, sigma1, sigma3, deviator_stress,
           friction_angle]
references:
  # fedem's own run of this case (seed 1, header of the CSV), every record of the shear stage
  # (from_stage: shear; the consolidation's records, whose strain counts from the initial cell
  # before the shear restarts it at 0, are left out on both sides, so the identical run scores 0).
  # Measure rms_rel (RMS of the difference over the reference's largest value): the curve rises
  # from 0 to 25° within the first 1 % of strain, so a sample that reaches it a little later
  # differs by several degrees at a point there while the curves agree elsewhere. Tolerance from
  # the measured scatter between samples: with η_r = 0.05 (session 6, reference remade), seeds 2,
  # 3, 4 against seed 1, shear stage only, gave rms_rel 0.057, 0.037, 0.027 (max_rel 0.128,
  # 0.079, 0.067; peaks 27.1°, 28.2°, 27.6° against 27.9°), so 0.09 (1.6 × the largest, the rule
  # used before). At η_r = 0.1 the same seeds gave 0.018, 0.038, 0.021 and the tolerance was 0.06:
  # the lower rolling limit spreads the samples more.
  - {name: ci_reference, file: reference/triaxial_pullout_sand.csv, x: axial_strain, y: friction_angle,
     tolerance: 0.09, tolerance_measure: rms_rel, from_stage: shear}
#
# Measured in session 2 (`fedem-run cases/ci-pending/triaxial_pullout_sand.yaml --threads 2`, on that
# session's machine; this session's runs are in the references' comments above):
#   run time 143 s wall, 29.6 s CPU, on the 2-core machine under a load average of ~12 (other
#   builds running: this job got 20 % of the CPUs); packing 25,500 steps to porosity 0.3900 of the
#   core, 1022 spheres.
#   peak mobilised friction angle 31.5° at 8.3 % axial strain (29.4-30.2° plateau between 3 % and
#   7 %, 29.5° at 12 %), target 29.9°; volumetric strain −3.4 % (dilation) at 12 %.
#   σ3 (mean of the four lateral walls) 50.4-50.8 kPa while shearing against the servo target of
#   49 kPa: the fixed walls x_min, y_min carry a few per cent more than the servo walls.
