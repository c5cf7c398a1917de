# In-air tensile index test of the pullout geogrid (Tensar SS-1), FE only, no particles.
# Paper §3.1: "Tensar SS-1 with polypropylene material and stiffness 285.6 kN/m at a strain of
# 3%"; the FE material (Table 1: E = 2.8 GPa, ν = 0.3) was "determined by matching the
# experimental load-displacement curve obtained from the conducted index tests at a medium strain
# of 2%". (285.6 kN/m is a secant stiffness J = force per unit width / strain, not a force: F/W at
# 3 % is 8.568 kN/m. The paper quotes 3 % for the product figure and 2 % for its E match; for a
# linear elastic grid the secant stiffness is the same at both.) The footing grid's figure,
# 182 kN/m at 2 %, belongs to SS-0 (§4.1): cases/tensile_SS0.yaml.
#
# Records force per unit width (clamp_force_per_width, N/m) against nominal strain (clamp_strain)
# at the end of each 0.5 % strain increment, up to 3 %, each held until the FE residual ratio is
# below 1e-6.
#
# Parameters the paper does not give, and why (docs/geogrid.md):
#  - Specimen: the whole sheet the paper models (0.5 m × 0.3 m, 8 longitudinal × 19 transverse
#    members), pulled between a rigid clamp on the front end (x = 0, node set "clamp", all
#    components held, moved along −x: the paper's "non-deformable clamp") and a rigid grip on the
#    far end (x = 0.5 m, node set "far_end", all components held). The paper does not describe its
#    index-test specimen; this is the grid its FE model uses, so the stiffness found here is the one
#    the pullout cases see.
#  - Rib width, thickness, junctions: not in the paper. The generator's pullout SS-1 preset
#    (t = 0.76 mm for ribs and junctions, b = 4.53 mm in both directions), whose width was
#    calibrated so that this test on this mesh with the paper's E gives the product figure
#    (direct solve, tests/verification/fe/tensile_index_test.cpp: 285.79 kN/m).
#  - E and ν: the paper's (Table 1). The paper's E was itself matched to the index test, so E is
#    kept and the free geometric parameter (b) carries the calibration; this case checks it:
#    the reference paper_stiffness is the paper's line F/W = 285.6 kN/m × ε, tolerance 2 % (the
#    acceptance band of the calibration, docs/geogrid.md).
#  - Mesh: the generator's paper-like mesh (4 elements along a rib segment, 1 across, 1 through
#    the thickness: 1368 elements; the paper: "over 1300"). Refining it lowers the stiffness
#    (docs/geogrid.md: 272.8 kN/m at 2 across × 8 along), so b is tied to this mesh.
#  - Dynamic relaxation with fictitious masses (FE only: Δt = 1 s of pseudo-time, adaptive
#    damping). The clamp speed is in pseudo-time, 2.5e-5 m per step (100 steps per 2.5 mm); it does
#    not change the converged state of this linear quasi-static problem, only the step count.
#  - Residual ratio 1e-6 (the default is 1e-4): at 1e-4 the clamp force is 0.15 % above the
#    direct solve, at 1e-6 within 0.001 % (measured), for 40 % more steps.
#  - Records only at stage ends (every_steps larger than any stage): the curve holds converged
#    states only, which is what a reference curve compares.
#
# Measured: J = 285.79 kN/m at every strain (paper: 285.6 kN/m, +0.07 %); F/W = 8573.7 N/m at 3 %.
# Run time measured with 1 OpenMP thread (OMP_WAIT_POLICY=passive) on the 2-core machine at
# load average 9.8 (other developers' builds): wall 6.8 s, CPU 2.6 s, 19800 FE steps.
# (With the OpenMP default of 2 threads and no passive wait policy: wall 53 s, CPU 21 s.)
# Regression variant: cases/ci/tensile_SS1.yaml, compared with cases/ci/reference/tensile_SS1.csv,
# which this case made (scripts/regenerate_reference.sh cases/ci/reference/tensile_SS1.csv).
materials:
  structure: {young_modulus: 2.8e9, poisson_ratio: 0.3}
fe:
  mesh: geogrid
  geogrid:
    length: 0.5
    width: 0.3
    longitudinal_count: 8
    transverse_count: 19
    longitudinal_width: 4.53e-3
    longitudinal_thickness: 0.76e-3
    transverse_width: 4.53e-3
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
    clamp: {velocity: 2.5e-5, displacement: 2.5e-3, direction: [-1, 0, 0]}
    tolerances: {fe_residual: 1.0e-6}
    limits: {max_steps: 200000}
    fatal: true
  - name: strain_1.0
    clamp: {velocity: 2.5e-5, displacement: 2.5e-3, direction: [-1, 0, 0]}
    tolerances: {fe_residual: 1.0e-6}
    limits: {max_steps: 200000}
    fatal: true
  - name: strain_1.5
    clamp: {velocity: 2.5e-5, displacement: 2.5e-3, direction: [-1, 0, 0]}
    tolerances: {fe_residual: 1.0e-6}
    limits: {max_steps: 200000}
    fatal: true
  - name: strain_2.0
    clamp: {velocity: 2.5e-5, displacement: 2.5e-3, direction: [-1, 0, 0]}
    tolerances: {fe_residual: 1.0e-6}
    limits: {max_steps: 200000}
    fatal: true
  - name: strain_2.5
    clamp: {velocity: 2.5e-5, displacement: 2.5e-3, direction: [-1, 0, 0]}
    tolerances: {fe_residual: 1.0e-6}
    limits: {max_steps: 200000}
    fatal: true
  - name: strain_3.0
    clamp: {velocity: 2.5e-5, displacement: 2.5e-3, direction: [-1, 0, 0]}
    tolerances: {fe_residual: 1.0e-6}
    limits: {max_steps: 200000}
    fatal: true
outputs:
  series: [time, stage, steps, fe_residual, clamp_displacement, clamp_force, clamp_strain, clamp_force_per_width,
           set_far_end_force_x]
  every_steps: 1000000000
references:
  - name: paper_stiffness
    file: reference/paper_tensile_SS1.csv
    x: clamp_strain
    y: clamp_force_per_width
    model_points: stage_ends
    tolerance: 0.02
