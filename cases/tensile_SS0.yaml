# In-air tensile index test of the footing geogrid (Tensar SS-0), FE only, no particles.
# Paper §4.1: "Biaxial geogrids (Tensar SS-0 with PP/HDPE copolymer material and tensile modulus
# of 182 kN/m at 2% strain) of 760 mm in length and 300mm in width"; FE material Table 2:
# E = 1.4 GPa, ν = 0.3. (182 kN/m is a secant stiffness J = force per unit width / strain: F/W at
# 2 % is 3.64 kN/m.) The paper does not say how its SS-0 E was found; by analogy with §3.1 it is
# taken as matched to this index test. The 285.6 kN/m at 3 % figure is the pullout grid's (SS-1,
# §3.1): cases/tensile_SS1.yaml.
#
# Records force per unit width (clamp_force_per_width, N/m) against nominal strain (clamp_strain)
# at the end of each 0.5 % strain increment (3.8 mm), up to 2 %, each held until the FE residual
# ratio is below 1e-6.
#
# Parameters the paper does not give, and why (docs/geogrid.md):
#  - Specimen: the whole sheet the paper models (0.76 m × 0.3 m, 11 longitudinal × 21 transverse
#    members), pulled between a rigid clamp on the x = 0 end (node set "clamp", all components
#    held, moved along −x) and a rigid grip on the far end (x = 0.76 m, node set "far_end", all
#    components held). The paper does not describe its index-test specimen; this is the grid its
#    FE model uses.
#  - Rib width, thickness, junctions: not in the paper. The generator's footing SS-0 preset
#    (t = 0.76 mm for ribs and junctions, b = 4.38 mm in both directions), whose width was
#    calibrated so that this test on this mesh with the paper's E gives the product figure
#    (direct solve, tests/verification/fe/tensile_index_test.cpp: 182.20 kN/m). The 0.76 mm
#    thickness is SS-1's; no SS-0 product data was found (docs/geogrid.md).
#  - E and ν: the paper's (Table 2), kept; the free geometric parameter (b) carries the
#    calibration, checked here: the reference paper_stiffness is the paper's line
#    F/W = 182 kN/m × ε, tolerance 2 % (the acceptance band of the calibration).
#  - Mesh: the generator's paper-like mesh (4 elements along a rib segment, 1 across, 1 through
#    the thickness: 2079 elements). Refining it lowers the stiffness (docs/geogrid.md: 177.4 kN/m
#    at 2 across × 8 along), so b is tied to this mesh.
#  - Dynamic relaxation with fictitious masses (FE only: Δt = 1 s of pseudo-time, adaptive
#    damping). The clamp speed is in pseudo-time, 2.5e-5 m per step (152 steps per 3.8 mm); it does
#    not change the converged state of this linear quasi-static problem, only the step count.
#  - Residual ratio 1e-6 (the default is 1e-4), as in cases/tensile_SS1.yaml.
#  - Records only at stage ends (every_steps larger than any stage): the curve holds converged
#    states only, which is what a reference curve compares.
#
# Measured: J = 182.20 kN/m at every strain (paper: 182 kN/m, +0.11 %); F/W = 3644.0 N/m at 2 %.
# Run time measured with 1 OpenMP thread (OMP_WAIT_POLICY=passive) on the 2-core machine at
# load average 9.8 (other developers' builds): wall 10.6 s, CPU 4.1 s, 17100 FE steps.
# Regression variant: cases/ci/tensile_SS0.yaml, compared with cases/ci/reference/tensile_SS0.csv,
# which this case made (scripts/regenerate_reference.sh cases/ci/reference/tensile_SS0.csv).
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
  - name: strain_0.5
    clamp: {velocity: 2.5e-5, displacement: 3.8e-3, direction: [-1, 0, 0]}
    tolerances: {fe_residual: 1.0e-6}
    limits: {max_steps: 200000}
    fatal: true
  - name: strain_1.0
    clamp: {velocity: 2.5e-5, displacement: 3.8e-3, direction: [-1, 0, 0]}
    tolerances: {fe_residual: 1.0e-6}
    limits: {max_steps: 200000}
    fatal: true
  - name: strain_1.5
    clamp: {velocity: 2.5e-5, displacement: 3.8e-3, direction: [-1, 0, 0]}
    tolerances: {fe_residual: 1.0e-6}
    limits: {max_steps: 200000}
    fatal: true
  - name: strain_2.0
    clamp: {velocity: 2.5e-5, displacement: 3.8e-3, direction: [-1, 0, 0]}
    tolerances: {fe_residual: 1.0e-6}
    limits: {max_steps: 200000}
    fatal: true
outputs:
  series: [time, stage, steps, fe_residual, clamp_displacement, clamp_force, clamp_strain, clamp_force_per_width,
           set_far_end_force_x]
  every_steps: 1000000000
references:
  - name: paper_stiffness
    file: reference/paper_tensile_SS0.csv
    x: clamp_strain
    y: clamp_force_per_width
    model_points: stage_ends
    tolerance: 0.02
