# Strip footing on sand reinforced by two geogrid layers (N = 2), paper §4 (Das et al. 1994):
# rigid rough footing B = 76 mm on the sand surface, Tensar SS-0 layers 25 mm (0.33 B) and 50 mm
# (0.66 B) below its base; pressure applied in 25 kPa increments (§4.1 holds each until both
# domains converge; here each is held 0.6 s, see "increments" below). Materials of Table 2.
# Run: fedem-run cases/footing_N2.yaml. Fig. 11 (footing_pressure against footing_settlement at
# the stage ends), Figs. 12-13 (layer0 = upper, layer1 = lower: max deflection and tension),
# Fig. 14 (/profiles/centre_column).
#
# Domain: the paper's container length (1.1 m) and height (0.9 m of sand, 36 layers of 25 mm),
# reduced across y to a plane-strain slice 81.8 mm thick (3 of the grid's 11 longitudinal members).
# Why: the footing is a strip across the whole 0.3 m container (a 300 mm footing between polished
# walls), so the problem is plane strain and the smooth side walls are planes of symmetry; the
# grid is periodic across y (pitch 27.3 mm, members at the pitch centres), so a slice of whole
# pitches between smooth walls is the same problem. What the slice changes: at 8 mean diameters
# the wall-ordered layers at y = 0 and y = W are a larger share of the sand than in the 0.3 m
# container. Full width (11 members, about 295,000 spheres): set the y extents to 0.3.
# Measured effect of the slice (session 13, benchmarks/error_vs_runtime/footing_slice_width.sh,
# the CI N = 0 box at this 20×): the 3-pitch slice settled 24-25 % less than the whole 0.3 m
# strip in the mean of two samples (at the CI's 30× the thin slices settled 67-97 % more), while
# samples of the whole strip agree within 0.3 mm. That is the bound this reduction carries, and
# it does not shrink with more samples of the slice (docs/regression.md, "the footing slice width").
#
# Resolution: the paper's, mean diameter 10.2 mm (20 × D50 0.51 mm), standard deviation 2.0 mm,
# truncated at ±2σ. Grid: the paper's SS-0 sheet (760 mm, 21 transverse members) cut to the slice
# (3 longitudinal members), meshed as in cases/tensile_SS0.yaml (rib width 4.38 mm calibrated to
# 182 kN/m at 2 %), centred under the footing.
#
# Sand: rained in 25 mm layers under gravity (§4.1, sample.generate.method deposit); the surface
# is levelled at 0.9 m (spheres reaching above it removed, as screeded). With a grid
# (coupling.sample_placement rain_through) the layers below a grid are the same layers (same
# seeds) of the undivided deposit, levelled at the grid's lower face where the grid is laid; the
# layers above are rained onto the grid (its elements as rigid blocks) and the sand under it, so
# that they fall through the apertures and fill them, as the test's sand was rained onto the laid
# grid. Until session 13 they were rained onto a smooth plane at the grid's upper face (split):
# that left a band of loose sand a sphere diameter thick at every grid (solid fraction 0.24 at
# its middle against the bed's 0.59, measured on this case's split sample), and the grids made
# the footing settle more (docs/regression.md, "the sand at the grids"). The N = 0, 1, 2 cases use the same deposit parameters and seed,
# so they differ only by the grids (and the layers rained onto them).
#
# Parameters the paper does not give, chosen here:
#   η_r = 0.1              rolling friction coefficient (the project's value for both sands,
#                          fedem/de/paper_materials.hpp); Table 2 gives β_r = 0.01 only.
#   rough base             footing.friction_angle 34.216° = the sand's (tan φ 0.68): the base had
#                          sand cemented to it (§4.1); a contact takes the smaller friction, so
#                          the base is as rough as sand on sand.
#   smooth walls           friction 0 on the container walls (polished, §4.1).
#   placed on the surface  footing.place_on_surface: the footing is lowered onto the highest
#                          sphere under it when the first pressure stage starts (§4.1: "placed at
#                          the surface"), so footing_settlement counts from contact.
#   settle stage           the sand transferred from the preparation (fresh contacts) and the
#                          grids come to rest under gravity before the footing is loaded.
#   increments            25 kPa to 300 kPa (the paper says "small increments"; Fig. 12 is at
#                          125 kPa; the range of Fig. 11 is not given in the text). Each is held
#                          0.6 s of simulated time (stages[].duration), not to a convergence test:
#                          in the CI runs the DE unbalanced-force ratio falls below 0.01 while the
#                          footing still creeps, and the free grid's FE residual ratio stays at
#                          0.03-0.3 even at rest (its loads are sphere contacts only), so neither
#                          measure says when an increment has come to rest. At 0.6 s the CI
#                          N = 0 run is at rest (settlement change < 0.01 % over the last 0.15 s
#                          at 45 kPa) but the reinforced runs still creep (N = 1: 5 %, N = 2: 1 %
#                          over the last 0.15 s): a stage-end settlement is the one after 0.6 s,
#                          not a state of rest. A stage past failure plunges at the speed cap.
#   servo                  gain γ 0.3 (the default), speed cap 0.05 m/s: the footing's stress
#                          control (§4.1 "stress control mechanism").
#   max_settlement 0.03 m  footing.max_settlement, 0.4 B: the run ends after the first increment
#                          that leaves the footing deeper, a failed footing (the paper's Fig. 11
#                          range is not given). Past failure an increment only plunges at the
#                          speed cap, about 30 mm in its 0.6 s. N = 0 failed so in its 75 kPa
#                          increment: 36.0 mm at its end (session 13).
#   raining friction 5°    sample.generate.deposit.friction_angle: the sand is rained and settles
#                          with tan 5° between the spheres and is loaded with Table 2's 0.68, the
#                          placement calibrated so that the direct shear test of this sand gives
#                          the paper's 41° (cases/direct_shear_footing_sand.yaml: 40.7°; rained with
#                          the full friction the bed was loose, porosity 0.46, and peaked at 33.2°).
#   footing block          walls[].thickness 0.05 m: the footing is a rigid block (its height is
#                          not given; 0.05 m is 2/3 B and deeper than the largest sphere), so the
#                          sand beside it meets its side faces. A plate of no thickness let a
#                          sphere heaved beside its edge sit behind its plane and meet the rim at
#                          once with most of its radius in overlap when it crossed back (session 8:
#                          the CI N = 1 run on the denser deposit stopped so, 83 % of a radius at
#                          30 kPa; with the block it runs through). With the previous deposit the
#                          CI runs were bitwise unchanged by the block.
#   cloud solid fraction   0.4: the released cloud of a layer fits under the 1.0 m cap.
#   FE substeps n = 1      one DE step per FE step, with relaxation masses, as the pullout cases:
#                          the relaxation masses that make Δt_FE = n Δt_DE stable grow as n², so
#                          n = 10 makes the grid 100 times as heavy as n = 1, and these stages are
#                          timed holds, in which a heavy grid lags behind the sand. Session 7 on
#                          cases/ci/footing_N1.yaml and _N2 (seeds 6 and 7, same samples): going
#                          from n = 10 to n = 1 moved the stage-end settlements by 3-16 % (N = 1)
#                          and 3-68 % (N = 2; 7.90 → 13.24 mm at 15 kPa with seed 6); n = 1 is
#                          also the closer to the 20× resolution on N = 1 (docs/regression.md).
#
# Run time, measured (sessions 14-15, binary 0754e4b, with N = 0's 34-layer bed from the deposit
# cache): the preparation (one layer rained through each grid) took 1.6 min, porosity 0.4141. The
# stages ran at 55-67 DE steps/s on one thread beside N = 1 (15-18 ms of CPU per DE step) to
# t = 3.61 s (in the 150 kPa increment, 2.24 h of CPU), then resumed with two threads (bitwise the
# same, about 105 steps/s). End to end: 14,079 s wall and 14,255 s CPU over 2 processes, 808,181
# DE steps of stages; the run ended by footing.max_settlement after the 250 kPa increment (11 of
# 13 stages). It carried every increment, with no failure under pressure control (q_u: none):
# stage ends 5.12, 7.46, 10.15, 12.19, 13.65, 21.92, 26.56, 28.36, 29.81 and 31.73 mm at
# 25-250 kPa (docs/regression.md, "the paper-scale footings with rain_through"). The curve ships
# as cases/reference/footing_N2_20xD50.csv.
# Without the cache, add N = 0's preparation, about 2.2 h of CPU.
# Run: bash scripts/run_paper_footings.sh runs the three cases, one thread each, with a
# checkpoint every 10 minutes (run it again after any stop: it resumes) and one deposit cache:
# N = 1 and 2 take the 35 and 34 layers under their grids from N = 0's beds, bit for bit the
# layers they would rain (fedem-run --deposit-cache, docs/user_guide.md).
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
    box_max: [1.1, 0.081818, 1.0]   # z: cap of the released clouds
    distribution: normal
    mean_radius: 5.1e-3            # diameters 10.2 mm (20 × D50), std 2.0 mm
    radius_spread: 1.0e-3
    seed: 6
    deposit: {layers: 36, layer_thickness: 0.025, friction_angle: 5, cloud_solid_fraction: 0.4, level: true}  # raining friction: header
walls:
  - {name: floor, point: [0.55, 0.040909, 0], normal: [0, 0, 1]}
  - {name: x_min, point: [0, 0.040909, 0.45], normal: [1, 0, 0]}
  - {name: x_max, point: [1.1, 0.040909, 0.45], normal: [-1, 0, 0]}
  - {name: y_min, point: [0.55, 0, 0.45], normal: [0, 1, 0]}
  - {name: y_max, point: [0.55, 0.081818, 0.45], normal: [0, -1, 0]}
  # B = 76 mm across x, the whole slice along y; area B × W for the pressure.
  - {name: footing, point: [0.55, 0.040909, 0.92], normal: [0, 0, -1], axis: [1, 0, 0], half_u: 0.038, thickness: 0.05,
     area: 6.21818e-3}
footing: {wall: footing, friction_angle: 34.216, place_on_surface: true, max_settlement: 0.03}  # 0.4 B: header
fe:
  mesh: geogrid
  geogrid:                       # SS-0 (docs/geogrid.md): 3 of 11 members across, all 21 along
    length: 0.76
    width: 0.081818              # 3 × 27.27 mm
    longitudinal_count: 3
    transverse_count: 21
    longitudinal_width: 4.38e-3
    transverse_width: 4.38e-3
    origin: [0.17, 0, 0.875]       # centred under the footing; mid-plane 25 mm below the top
    layers:
      - {offset: [0, 0, 0]}        # layer0 (upper): 0.33 B below the base
      - {offset: [0, 0, -0.025]}   # layer1 (lower): 0.66 B below the base
coupling:
  n_substeps: 1                  # see "FE substeps" above
  sample_placement: rain_through  # the layers above each grid rained through it (session 13; was split)
stages:
  - name: settle                 # the transferred sand and the grids under gravity, footing clear
    duration: 0.3
    limits: {max_steps: 10000000}
  - name: q 25 kPa
    footing: {pressure: 25.0e3}
    duration: 0.6                # held 0.6 s (see "increments" above)
    limits: {max_steps: 10000000}
  - name: q 50 kPa
    footing: {pressure: 50.0e3}
    duration: 0.6                # held 0.6 s (see "increments" above)
    limits: {max_steps: 10000000}
  - name: q 75 kPa
    footing: {pressure: 75.0e3}
    duration: 0.6                # held 0.6 s (see "increments" above)
    limits: {max_steps: 10000000}
  - name: q 100 kPa
    footing: {pressure: 100.0e3}
    duration: 0.6                # held 0.6 s (see "increments" above)
    limits: {max_steps: 10000000}
  - name: q 125 kPa
    footing: {pressure: 125.0e3}
    duration: 0.6                # held 0.6 s (see "increments" above)
    limits: {max_steps: 10000000}
  - name: q 150 kPa
    footing: {pressure: 150.0e3}
    duration: 0.6                # held 0.6 s (see "increments" above)
    limits: {max_steps: 10000000}
  - name: q 175 kPa
    footing: {pressure: 175.0e3}
    duration: 0.6                # held 0.6 s (see "increments" above)
    limits: {max_steps: 10000000}
  - name: q 200 kPa
    footing: {pressure: 200.0e3}
    duration: 0.6                # held 0.6 s (see "increments" above)
    limits: {max_steps: 10000000}
  - name: q 225 kPa
    footing: {pressure: 225.0e3}
    duration: 0.6                # held 0.6 s (see "increments" above)
    limits: {max_steps: 10000000}
  - name: q 250 kPa
    footing: {pressure: 250.0e3}
    duration: 0.6                # held 0.6 s (see "increments" above)
    limits: {max_steps: 10000000}
  - name: q 275 kPa
    footing: {pressure: 275.0e3}
    duration: 0.6                # held 0.6 s (see "increments" above)
    limits: {max_steps: 10000000}
  - name: q 300 kPa
    footing: {pressure: 300.0e3}
    duration: 0.6                # held 0.6 s (see "increments" above)
    limits: {max_steps: 10000000}
outputs:
  every_steps: 5000
  series: [time, stage, steps, unbalanced_force, fe_residual, footing_pressure, footing_settlement,
           layer0_max_deflection, layer0_max_tension, layer1_max_deflection, layer1_max_tension]
  stress_cells:                  # Fig. 14: under the footing centre, 19 mm (B/4) cells to 0.3 m (4 B)
    - {name: centre_column, point: [0.55, 0.040909, 0.9], direction: [0, 0, -1], size: 0.019, width: 0.076, count: 16}
references:
  # This case at the paper's resolution, its own run (the header of the file says which): the
  # error of a run of this case against it is reported, not checked.
  - {name: paper_resolution, file: reference/footing_N2_20xD50.csv, x: stage, y: footing_settlement,
     model_points: stage_ends}
