# Drained triaxial compression of the pullout sand (paper §3.1, Table 1), full case.
#
# What it calibrates: the paper chose the particle parameters of Table 1 so that a numerical
# triaxial test gave the laboratory peak friction angle of Silica Sand No. 5, 29.9° (D_r 70 %).
# This case runs that test on a cuboid cell of six smooth rigid walls (a "true triaxial" cell
# with σ2 = σ3): σ3 held by servo walls x_max and y_max (x_min, y_min fixed), axial strain by
# the top wall z_max moving down at constant speed, z_min fixed. The mobilised friction angle
# sin φ = (σ1 − σ3)/(σ1 + σ3) is recorded from the wall stresses (series friction_angle); its
# maximum is the peak friction angle.
#
# Full case: a 100 × 100 × 200 mm cell (about 20 × 20 × 40 mean diameters, ~16,000 spheres) and
# 12 % axial strain. The CI variant is cases/ci/triaxial_pullout_sand.yaml (a 50 mm cube).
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
#   axial speed 0.1 m/s  axial strain rate 0.5 /s (as the CI variant); inertial number I = ε̇ d sqrt(ρ/σ3) ≈ 6e-4,
#                        quasi-static (I < 1e-3).
#   servo gain 0.3, max speed 0.05 m/s (wall defaults).
#
# Run time measured (session 6, `fedem-run cases/triaxial_pullout_sand.yaml --threads 1`,
# OMP_WAIT_POLICY=passive, 2-core machine): with this file (η_r = 0.05) 389 s CPU, 868 s wall at
# load 4-7 (other runs and builds); 16,191 spheres packed to porosity 0.3900 in 30,920 DE steps,
# consolidation 3300 steps, shear 92,053 steps (0.24 s), exit 0. With η_r = 0.1 at load 1.5-2.9:
# 290 s CPU, 316 s wall (33,520 packing steps).
# Measured result (η_r = 0.05, seed 1): peak mobilised friction angle 29.7° at 2.8 % axial strain
# (target 29.9°), 28.8° at 5 %, 27.5° at 10 %, 26.8° at 12 %; volumetric strain +0.18 %
# (contraction) at 1 %, −3.8 % (dilation) at 12 %; seed 2: peak 29.5° at 2.9 %. With η_r = 0.1:
# 32.3° at 4.1 %, 30.0° at 10 %, 29.5° at 12 %, −4.5 % at 12 %. σ3 on the servo walls rose to
# 50-53 kPa during the shear (the walls' speed cap lags the dilation; sin φ uses the measured σ1
# and σ3). The CI cube (10 diameters a side) peaks about 2° lower than this cell with the same
# parameters (27.1-28.2° over four seeds at η_r = 0.05, 30.3-31.5° at 0.1): the calibration and
# its test (tests/regression, regression_full_triaxial_pullout_sand) use this cell.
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
    box_max: [0.10, 0.10, 0.20]
    distribution: normal       # diameters mean 5.1 mm (15 × D50 0.34 mm), std 1.0 mm, truncated ±2σ
    mean_radius: 2.55e-3
    radius_spread: 0.5e-3
    seed: 1
    pack:
      target_porosity: 0.39
      measurement_margin: 7.1e-3
      initial_friction_factor: 0.25   # compaction starts at a quarter of the friction (fewer jams)
box: {min: [0, 0, 0], max: [0.10, 0.10, 0.20]}
triaxial:
  from_stage: shear
stages:
  - name: consolidate          # isotropic σ3 = 49 kPa on x_max, y_max, z_max
    walls:
      - {wall: x_max, control: servo, stress: 49.0e3}
      - {wall: y_max, control: servo, stress: 49.0e3}
      - {wall: z_max, control: servo, stress: 49.0e3}
    tolerances: {unbalanced_force: 0.01, servo_stress: 0.01}
    limits: {max_steps: 400000}
  - name: shear                # 12 % axial strain of the 200 mm cell at 0.1 m/s: 0.24 s
    walls:
      - {wall: x_max, control: servo, stress: 49.0e3}
      - {wall: y_max, control: servo, stress: 49.0e3}
      - {wall: z_max, control: velocity, velocity: [0, 0, -0.1]}
    duration: 0.24             # displacement controlled: ends when the strain is applied
    limits: {max_steps: 10000000}
outputs:
  every_steps: 500
  snapshots: false
  series: [time, stage, steps, unbalanced_force, axial_strain, volumetric_strain, sigma1, sigma3, deviator_stress,
           friction_angle]
