# CI variant of cases/footing_N2.yaml (regression tests): strip footing on sand with two geogrid
# layers 25 mm (0.33 B) and 50 mm (0.66 B) below the base. Same materials (Table 2) and protocol
# as the full case, on a smaller domain at a coarser resolution:
#   - spheres of mean diameter 15.3 mm (30 × D50; the full case: 10.2 mm, 20 ×), standard
#     deviation 3.0 mm (the paper's 2.0 mm scaled in proportion);
#   - a 0.3 m long box (4 B; the full case 1.1 m), 0.15 m deep (6 layers of 25 mm, 2 B), and a
#     slice 54.5 mm thick in y (2 of the grid's 11 longitudinal members; the full case: 3);
#   - each grid cut to its 7 middle transverse members (253 mm, centred under the footing);
#   - three pressure increments, 15, 30 and 45 kPa, each held 0.6 s (see "Increments" below).
# The sand is prepared exactly as in cases/ci/footing_N0.yaml and cases/ci/footing_N1.yaml (the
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
# Sand (coupling.sample_placement rain_through, since session 13): 6 layers of 25 mm rained
# under gravity; the 4 layers below the lower grid are drawn exactly as the same layers of the
# undivided deposit (same seeds), levelled at the grid's lower face (spheres above it removed, a
# surface screeded flat where the grid is laid); the layer between the grids is rained onto the
# lower grid and levelled at the upper grid's lower face; the top layer is rained onto the upper
# grid and levelled at 0.15 m. Each is rained onto its grid's elements (rigid blocks) and the
# sand under them, falling through the apertures. Until session 13 they were rained onto a
# smooth plane at each grid's upper face (split), which left a band of loose sand a sphere
# diameter thick at each grid (docs/regression.md, "the sand at the grids").
#
# Plane strain: the footing is a strip across the whole box width in the experiment (300 mm
# footing in a 300 mm container with polished walls), so the smooth side walls y = 0 and y = W are
# planes of symmetry; the grid is periodic across y with a 27.3 mm pitch (members at the pitch
# centres), so a slice of whole pitches between smooth walls is the same problem. What the thin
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
# other developers' work and 3 of these runs at once, so wall ≫ CPU): 507 spheres (N = 0: 588;
# the split placement's levelling and the layers rained onto the grids leave 14 % fewer), 252
# elements, 163,695 DE steps of preparation and 145,530 (14,553 FE steps) of the 4 stages (each
# ended on its duration); CPU 68.6 s, wall 348 s (the reference run: CPU 74.0 s, wall 596 s at
# load 12-17). Settlement 10.00, 16.10 and 18.03 mm at 15, 30 and 45 kPa; upper grid (layer0)
# max deflection 8.51, 14.57, 16.54 mm and σ_xx 3.70, 4.45, 5.38 MPa; lower grid (layer1) 0.89,
# 7.40, 8.95 mm and 0.22, 3.10, 4.33 MPa: the upper layer deflects and stretches more (paper
# §4.2; tests/regression/paper_statements_test.cpp). Not held: "N = 2 settles less than
# N = 1" (N = 1: 6.70, 9.08, 12.63 mm; with seed 7 N = 2 7.86, 13.73, 18.43 mm against N = 1
# 6.11, 10.68, 13.14 mm) and "the N = 1 grid deflects more than the N = 2 grids" (N = 1: 5.44,
# 7.95, 11.78 mm). The reinforced CI samples are looser (fewer spheres) and their grids are only
# 1.6 mean diameters apart at this resolution.
# Why, measured in session 9 (docs/regression.md, "the CI footing order"): this 0.3 m box's
# smooth end walls, 1.5 B from the footing, hold the unreinforced sand's failure wedges in. In a
# box twice as long at 20× D50 the N = 0 sand fails between 15 and 30 kPa (seeds 6 and 7) while
# N = 1 and N = 2 carry 30 kPa; the box stays 0.3 m so that the case fits CI's time.
#
# Reference and tolerance: cases/ci/reference/footing_N2.csv is this case's own run (its header
# says which), footing_settlement at the stage ends against the stage index (the stage, not the
# measured pressure, is the x: a stage past failure would not hold its pressure). Tolerance
# max_rel 0.35 (0.15 until session 7, see below). Why: runs are bitwise reproducible with one build (1 and 2 threads give the same
# bits: measured on the N = 0 case); another compiler or CPU changes round-off and a granular
# trajectory then drifts to an equivalent but different arrangement, whose scatter is measured by
# another sample (seed 7 instead of 6, same case): largest stage-end difference 2.4 mm at 30 kPa,
# 13.1 % of the largest settlement. 0.15 lay above that scatter for the reinforced cases, so only
# a change larger than a change of sample fails.
# Session 7 (n = 1, this build): the scatter was measured again, seed 7 against seed 6, and is
# larger than the figure above (which came from another build): N = 1 8.13 / 10.60 mm against
# 9.77 / 13.45 mm at 15 / 30 kPa, N = 2 13.24 / 14.83 against 11.73 / 18.81, largest difference
# 2.85 and 3.98 mm, 0.27 of the reference's largest settlement in both. With n = 10 it was larger
# still (N = 1 7.85 / 9.12 against 9.40 / 13.79 mm: 0.51). Tolerance therefore 0.35, 1.3 times the
# measured scatter (two samples: a thin estimate), as for the pullout cases.
# Session 8 (the sand rained with tan 5°, the footing a 0.05 m block; same build, seeds 6 and 7):
# N = 0 2.12 / 4.25 mm against 7.92 / 10.99 mm at 15 / 30 kPa, N = 1 3.52 / 4.92 against
# 5.02 / 6.62, N = 2 12.25 / 14.12 against 11.92 / 13.43: max_rel 1.58, 0.344 and 0.049 (the
# seed-7 runs scored against the seed-6 references).
# The tolerance stays 0.35: above both measured scatters of N = 2 (0.27 in session 7, 0.049 now).
# Session 13 (rain_through; the reference regenerated with it): seed 6 9.04 / 11.15 mm, seed 7
# 8.62 / 11.69 mm: max_rel 0.048. The tolerance stays 0.35.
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
  interface:                     # Table 2, interface elements
    young_modulus: 3.8e7
    stiffness_ratio: 0.25
    friction_angle: 22.78        # atan(0.42)
  structure:                     # Table 2, finite elements (SS-0)
    young_modulus: 1.4e9
    poisson_ratio: 0.3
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
fe:
  mesh: geogrid
  geogrid:                       # SS-0 (docs/geogrid.md): 2 of 11 members across, 7 of 21 along
    length: 0.253333             # 7 × 36.19 mm
    width: 0.054545              # 2 × 27.27 mm
    longitudinal_count: 2
    transverse_count: 7
    longitudinal_width: 4.38e-3
    transverse_width: 4.38e-3
    origin: [0.023333, 0, 0.125]   # centred under the footing; mid-plane 25 mm below the top
    layers:
      - {offset: [0, 0, 0]}        # layer0 (upper): 0.33 B below the base
      - {offset: [0, 0, -0.025]}   # layer1 (lower): 0.66 B below the base
coupling:
  n_substeps: 1                  # as the full case (reasons there; session 7, was 10)
  sample_placement: rain_through  # the layers above each grid rained through it (session 13; was split)
stages:
  - name: settle                 # the transferred sand and the grid under gravity, footing clear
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
  series: [time, stage, steps, unbalanced_force, fe_residual, footing_pressure, footing_settlement,
           layer0_max_deflection, layer0_max_tension, layer1_max_deflection, layer1_max_tension]
  stress_cells:                  # Fig. 14: under the footing centre, 15 mm cells to 0.12 m depth
    - {name: centre_column, point: [0.15, 0.027273, 0.15], direction: [0, 0, -1], size: 0.015, width: 0.05, count: 8}
references:
  - {name: ci_reference, file: reference/footing_N2.csv, x: stage, y: footing_settlement,
     tolerance: 0.35, tolerance_measure: max_rel, model_points: stage_ends}
