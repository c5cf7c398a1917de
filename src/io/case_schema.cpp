#include "fedem/io/case_schema.hpp"

#include <cmath>
#include <limits>
#include <sstream>

namespace fedem::io {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr Presence R = Presence::kRequired;
constexpr Presence O = Presence::kOptional;
constexpr Presence D = Presence::kDefault;

KeySpec section(std::string_view path, Presence p, std::string_view meaning) {
  return {path, KeyType::kSection, p, "", "", -kInf, kInf, false, false, "", meaning};
}
KeySpec list(std::string_view path, Presence p, std::string_view meaning) {
  return {path, KeyType::kList, p, "", "", -kInf, kInf, false, false, "", meaning};
}
KeySpec real(std::string_view path, Presence p, std::string_view def, std::string_view unit, double lo, double hi,
             bool lo_open, bool hi_open, std::string_view meaning) {
  return {path, KeyType::kReal, p, def, unit, lo, hi, lo_open, hi_open, "", meaning};
}
/// A real > 0.
KeySpec positive(std::string_view path, Presence p, std::string_view def, std::string_view unit, std::string_view meaning) {
  return real(path, p, def, unit, 0.0, kInf, true, false, meaning);
}
/// A real ≥ 0.
KeySpec nonnegative(std::string_view path, Presence p, std::string_view def, std::string_view unit,
                    std::string_view meaning) {
  return real(path, p, def, unit, 0.0, kInf, false, false, meaning);
}
KeySpec integer(std::string_view path, Presence p, std::string_view def, double lo, double hi, std::string_view meaning) {
  return {path, KeyType::kInt, p, def, "-", lo, hi, false, false, "", meaning};
}
KeySpec text(std::string_view path, Presence p, std::string_view def, std::string_view meaning) {
  return {path, KeyType::kString, p, def, "", -kInf, kInf, false, false, "", meaning};
}
KeySpec choice(std::string_view path, Presence p, std::string_view def, std::string_view choices, std::string_view meaning) {
  return {path, KeyType::kChoice, p, def, "", -kInf, kInf, false, false, choices, meaning};
}
KeySpec vec3(std::string_view path, Presence p, std::string_view def, std::string_view unit, std::string_view meaning) {
  return {path, KeyType::kVec3, p, def, unit, -kInf, kInf, false, false, "", meaning};
}
KeySpec flag(std::string_view path, Presence p, std::string_view def, std::string_view meaning) {
  return {path, KeyType::kBool, p, def, "", -kInf, kInf, false, false, "", meaning};
}

/// The contact-material keys shared by materials.particle, .wall and .interface.
void add_contact_material(std::vector<KeySpec>& s, const char* const (&p)[7], std::string_view what) {
  s.push_back(section(p[0], O, what));
  s.push_back(positive(p[1], R, "", "Pa", "material modulus E of Eq. 5"));
  s.push_back(real(p[2], D, "0.1", "-", 0.0, kInf, true, false, "stiffness ratio α = K_T/K_N of Eq. 6"));
  s.push_back(real(p[3], D, "0", "deg", 0.0, 90.0, false, true,
                   "micro friction angle φ_micro of Eq. 7 (a contact uses the smaller of its two materials)"));
  s.push_back(nonnegative(p[4], D, "0", "-", "rolling stiffness coefficient β_r of Eq. 10; 0 disables rolling resistance"));
  s.push_back(nonnegative(p[5], D, "0", "-", "rolling friction coefficient η_r of Eq. 9"));
  s.push_back(positive(p[6], D, "2650", "kg/m³", "density (particles: grain density; walls and interface: unused)"));
}

std::vector<KeySpec> build_schema() {
  std::vector<KeySpec> s;
  // ---- run --------------------------------------------------------------------------------
  s.push_back(section("run", D, "run-wide settings"));
  s.push_back(integer("run.threads", D, "0", 0, 4096, "OpenMP threads; 0 = the OpenMP default (--threads overrides)"));
  s.push_back(nonnegative("run.time_step", D, "0", "s", "fixed DE time step; 0 = automatic from the stability bound"));
  s.push_back(real("run.time_step_safety", D, "0.3", "-", 0.0, 1.0, true, false, "automatic DE time step / stability bound"));
  s.push_back(vec3("run.gravity", D, "[0, 0, -9.81]", "m/s²", "gravitational acceleration"));
  s.push_back(real("run.local_damping", D, "0.2", "-", 0.0, 1.0, false, true, "Cundall local damping λ (Tables 1 and 2: 0.2)"));
  s.push_back(nonnegative("run.skin", D, "0", "m", "Verlet skin of the neighbour lists; 0 = 0.4 × smallest radius"));
  s.push_back(real("run.max_memory_fraction", D, "0.8", "-", 0.0, 1.0, true, false,
                   "refuse a case whose memory estimate exceeds this fraction of the machine's RAM"));
  // ---- materials ----------------------------------------------------------------------------
  s.push_back(section("materials", D, "materials of the particles, walls, FE-DE interface and structure"));
  static const char* const particle[7] = {"materials.particle", "materials.particle.young_modulus",
                                          "materials.particle.stiffness_ratio", "materials.particle.friction_angle",
                                          "materials.particle.rolling_stiffness", "materials.particle.rolling_limit",
                                          "materials.particle.density"};
  static const char* const wall[7] = {"materials.wall", "materials.wall.young_modulus", "materials.wall.stiffness_ratio",
                                      "materials.wall.friction_angle", "materials.wall.rolling_stiffness",
                                      "materials.wall.rolling_limit", "materials.wall.density"};
  static const char* const iface[7] = {"materials.interface", "materials.interface.young_modulus",
                                       "materials.interface.stiffness_ratio", "materials.interface.friction_angle",
                                       "materials.interface.rolling_stiffness", "materials.interface.rolling_limit",
                                       "materials.interface.density"};
  add_contact_material(s, particle, "particle material (required with a sample)");
  add_contact_material(s, wall, "wall material (required with walls; friction_angle 0 = smooth)");
  add_contact_material(s, iface, "FE-DE interface material (required for coupled cases)");
  s.push_back(section("materials.structure", O, "linear elastic FE material (required with fe)"));
  s.push_back(positive("materials.structure.young_modulus", R, "", "Pa", "Young's modulus E"));
  s.push_back(real("materials.structure.poisson_ratio", D, "0.3", "-", 0.0, 0.5, false, true, "Poisson's ratio ν"));
  s.push_back(nonnegative("materials.structure.density", D, "0", "kg/m³", "density (physical masses only)"));
  // ---- sample -------------------------------------------------------------------------------
  s.push_back(section("sample", O, "the particles; absent = no DE domain"));
  s.push_back(choice("sample.source", R, "", "generate|text|hdf5",
                     "generate (sample.generate), a text file of `x y z r` lines, or an HDF5 sample file"));
  s.push_back(text("sample.file", O, "",
                   "sample file, relative to the case file: text `x y z r` lines, or an HDF5 sample "
                   "(fedem/io/sample_hdf5.hpp) whose positions and radii are used; every sphere gets materials.particle"));
  s.push_back(section("sample.generate", O, "sample generation (source: generate)"));
  s.push_back(vec3("sample.generate.box_min", R, "", "m", "lower corner of the region filled"));
  s.push_back(vec3("sample.generate.box_max", R, "", "m", "upper corner of the region filled"));
  s.push_back(choice("sample.generate.method", D, "lattice", "lattice|pack|deposit",
                     "lattice: one sphere per cell of a cubic lattice with spacing 2 r_max (1 + lattice_gap), "
                     "placed loose for a settling stage; pack: radius expansion to a target porosity in smooth walls "
                     "around the box, no gravity (sample.generate.pack, fedem/de/packing.hpp); deposit: layers "
                     "rained under gravity onto the box floor (sample.generate.deposit, fedem/de/deposition.hpp)"));
  s.push_back(choice("sample.generate.distribution", D, "uniform", "uniform|normal|sieve",
                     "radius distribution (pack and deposit: normal or sieve)"));
  s.push_back(positive("sample.generate.mean_radius", R, "", "m", "mean particle radius"));
  s.push_back(nonnegative("sample.generate.radius_spread", D, "0", "m",
                          "uniform: half width of the radius range; normal: standard deviation, truncated at 2 σ"));
  s.push_back(nonnegative("sample.generate.lattice_gap", D, "0.05", "-", "relative gap between lattice neighbours"));
  s.push_back(integer("sample.generate.seed", D, "1", 0, 9.0e15, "random seed of radii and jitter"));
  s.push_back(list("sample.generate.sieve", O, "sieve curve (distribution: sieve), sizes increasing, 0 % to 100 %"));
  s.push_back(positive("sample.generate.sieve[].size", R, "", "m", "sieve size (before up-scaling)"));
  s.push_back(real("sample.generate.sieve[].passing", R, "", "%", 0.0, 100.0, false, false, "cumulative percent passing by mass"));
  s.push_back(positive("sample.generate.upscaling", D, "1", "-", "sieve sizes × this (the paper: 15 or 20)"));
  s.push_back(section("sample.generate.pack", D, "method: pack (fedem/de/packing.hpp)"));
  s.push_back(real("sample.generate.pack.target_porosity", D, "0.39", "-", 0.0, 1.0, true, true,
                   "porosity to reach (the pullout sand: 0.39); the radii fill (1 − n) of the box"));
  s.push_back(nonnegative("sample.generate.pack.measurement_margin", D, "0", "m",
                          "porosity measured in the box shrunk by this on every side"));
  s.push_back(positive("sample.generate.pack.jamming_stress", D, "5000", "Pa", "mean wall stress at which growth stops"));
  s.push_back(positive("sample.generate.pack.growth_rate", D, "5e-5", "-", "largest relative radius growth per step"));
  s.push_back(real("sample.generate.pack.initial_friction_factor", D, "1", "-", 0.0, 1.0, false, false,
                   "particle friction during compaction over the material's (lower: denser)"));
  s.push_back(real("sample.generate.pack.friction_reduction", D, "0.5", "-", 0.0, 1.0, true, true,
                   "friction factor applied each time the growth jams above the target"));
  s.push_back(positive("sample.generate.pack.equilibrium_tolerance", D, "0.01", "-", "unbalanced-force ratio of the relaxed sample"));
  s.push_back(integer("sample.generate.pack.max_steps", D, "2000000", 1, 1e15, "limit on growth plus relaxation steps"));
  s.push_back(section("sample.generate.deposit", D, "method: deposit (fedem/de/deposition.hpp); box_max.z caps the clouds"));
  s.push_back(integer("sample.generate.deposit.layers", D, "1", 1, 1e6, "number of layers"));
  s.push_back(positive("sample.generate.deposit.layer_thickness", D, "0.025", "m", "settled thickness per layer (the footing sand: 25 mm)"));
  s.push_back(real("sample.generate.deposit.expected_porosity", D, "0.4", "-", 0.0, 1.0, true, true,
                   "porosity used to size each layer's solid volume"));
  s.push_back(real("sample.generate.deposit.cloud_solid_fraction", D, "0.25", "-", 0.0, 0.6, true, false,
                   "solid fraction of the released cloud"));
  s.push_back(positive("sample.generate.deposit.equilibrium_tolerance", D, "0.01", "-", "unbalanced-force ratio of a settled layer"));
  s.push_back(integer("sample.generate.deposit.max_steps_per_layer", D, "1000000", 1, 1e15, "step limit per layer"));
  s.push_back(real("sample.generate.deposit.friction_angle", O, "", "deg", 0.0, 90.0, false, true,
                   "interparticle friction angle while the layers are rained and settle (default: the particle "
                   "material's); lower gives a denser deposit, the scene then runs with the material's friction"));
  s.push_back(flag("sample.generate.deposit.level", D, "false",
                   "level the bed at box_min.z + layers × layer_thickness: spheres reaching above it are removed (a "
                   "surface screeded flat); a split placement levels every slab at its top"));
  // ---- walls --------------------------------------------------------------------------------
  s.push_back(section("box", O, "six fixed, inward-facing walls x_min, x_max, y_min, y_max, z_min, z_max "
                                "(servo area: the face area)"));
  s.push_back(vec3("box.min", R, "", "m", "lower corner"));
  s.push_back(vec3("box.max", R, "", "m", "upper corner"));
  s.push_back(list("walls", O, "rigid plane walls (besides those of box)"));
  s.push_back(text("walls[].name", R, "", "unique name (stages refer to it)"));
  s.push_back(vec3("walls[].point", R, "", "m", "a point of the plane"));
  s.push_back(vec3("walls[].normal", R, "", "-", "unit normal pointing into the sample"));
  s.push_back(choice("walls[].control", D, "fixed", "fixed|velocity|servo", "initial control"));
  s.push_back(vec3("walls[].velocity", D, "[0, 0, 0]", "m/s", "velocity (control: velocity)"));
  s.push_back(nonnegative("walls[].stress", D, "0", "Pa", "target compressive stress (control: servo)"));
  s.push_back(nonnegative("walls[].area", D, "0", "m²", "area the stress acts on (required > 0 for servo)"));
  s.push_back(real("walls[].servo_relaxation", D, "0.3", "-", 0.0, 1.0, true, false, "servo gain γ (fedem/de/wall.hpp)"));
  s.push_back(positive("walls[].max_speed", D, "0.05", "m/s", "servo speed cap"));
  s.push_back(vec3("walls[].axis", O, "", "-",
                   "in-plane unit axis u of a finite wall's rectangle (required when half_u or half_v is finite)"));
  s.push_back(positive("walls[].half_u", D, ".inf", "m", "half-width of the wall along axis, about point; .inf = unbounded"));
  s.push_back(positive("walls[].half_v", D, ".inf", "m",
                       "half-width along normal × axis; a particle whose centre projects outside the rectangle "
                       "touches its rim; a finite servo wall with area 0 takes the rectangle's area"));
  s.push_back(nonnegative("walls[].thickness", D, "0", "m",
                          "depth of a finite wall behind its face: a block (a footing) whose side faces touch the "
                          "spheres beside it; 0 = a plate, touched from the front only (fedem/de/wall.hpp)"));
  // ---- fe -----------------------------------------------------------------------------------
  s.push_back(section("fe", O, "the FE structure; absent = no FE domain"));
  s.push_back(choice("fe.mesh", R, "", "geogrid|gmsh", "generated geogrid (fe.geogrid) or a Gmsh MSH 4.1 hex8 file"));
  s.push_back(text("fe.gmsh_file", O, "", "Gmsh file (mesh: gmsh), relative to the case file; physical groups name node sets"));
  s.push_back(positive("fe.length_scale", D, "1", "-", "Gmsh coordinates × this = metres"));
  s.push_back(section("fe.geogrid", D, "geogrid generator parameters (mesh: geogrid), fedem/fe/geogrid.hpp"));
  s.push_back(positive("fe.geogrid.length", D, "0.5", "m", "extent along x"));
  s.push_back(positive("fe.geogrid.width", D, "0.3", "m", "extent along y"));
  s.push_back(integer("fe.geogrid.longitudinal_count", D, "8", 1, 1e6, "longitudinal members (along x)"));
  s.push_back(integer("fe.geogrid.transverse_count", D, "19", 2, 1e6, "transverse members (along y)"));
  s.push_back(positive("fe.geogrid.longitudinal_width", D, "4.53e-3", "m", "plan width of a longitudinal rib"));
  s.push_back(positive("fe.geogrid.longitudinal_thickness", D, "0.76e-3", "m", "thickness of a longitudinal rib"));
  s.push_back(positive("fe.geogrid.transverse_width", D, "4.53e-3", "m", "plan width of a transverse rib"));
  s.push_back(positive("fe.geogrid.transverse_thickness", D, "0.76e-3", "m", "thickness of a transverse rib"));
  s.push_back(nonnegative("fe.geogrid.junction_length", D, "0", "m", "junction size along x; 0 = transverse_width"));
  s.push_back(nonnegative("fe.geogrid.junction_width", D, "0", "m", "junction size along y; 0 = longitudinal_width"));
  s.push_back(positive("fe.geogrid.junction_thickness", D, "0.76e-3", "m", "junction thickness"));
  s.push_back(nonnegative("fe.geogrid.clamp_length", D, "0", "m",
                          "rigid clamp lead ahead of the front end (local x from -clamp_length to 0), its nodes in "
                          "the clamp set: lets the grid run out through a wall; 0 = none"));
  s.push_back(integer("fe.geogrid.elements_across", D, "1", 1, 1000, "elements across a rib width"));
  s.push_back(integer("fe.geogrid.elements_along", D, "4", 1, 1000, "elements along a rib segment"));
  s.push_back(integer("fe.geogrid.elements_through_thickness", D, "1", 1, 1000, "elements through a thickness"));
  s.push_back(vec3("fe.geogrid.origin", D, "[0, 0, 0]", "m", "global position of the grid's local origin"));
  s.push_back(list("fe.geogrid.layers", O,
                   "several copies of the grid in one mesh (reinforcement layers); copy k has its node and element "
                   "sets named `layer<k>.<set>` and an element set `layer<k>`; absent = one grid"));
  s.push_back(vec3("fe.geogrid.layers[].offset", R, "", "m", "shift of this copy from fe.geogrid.origin"));
  s.push_back(choice("fe.element", D, "standard", "standard|incompatible", "hex8 formulation (incompatible modes for bending)"));
  s.push_back(choice("fe.kinematics", D, "small_strain", "small_strain|corotational",
                     "small strain (the paper's) or element-level corotational: large rotations of the members, "
                     "the stretch of a sagging grid (fedem/fe/corotation.hpp)"));
  s.push_back(choice("fe.mass", D, "fictitious", "fictitious|physical", "relaxation masses or physical masses"));
  s.push_back(nonnegative("fe.time_step", D, "0", "s", "FE step; 0 = automatic (see fedem/fe/relaxation_solver.hpp)"));
  s.push_back(choice("fe.damping", D, "adaptive", "adaptive|fixed", "dynamic-relaxation damping c"));
  s.push_back(nonnegative("fe.damping_coefficient", D, "0", "1/s", "c when damping is fixed"));
  s.push_back(real("fe.damping_smoothing", D, "0", "-", 0.0, 1.0, false, true,
                   "adaptive damping: weight β of the moving average of the increment its Rayleigh quotient is taken of "
                   "(about 1/(1 − β) steps; 0 = the current increment)"));
  s.push_back(real("fe.mass_scale", D, "1.1", "-", 1.0, kInf, false, false, "fictitious mass scale s ≥ 1"));
  s.push_back(text("fe.clamp_set", D, "clamp", "node set a stage's clamp action moves"));
  s.push_back(list("fe.fixed", O, "node sets held fixed"));
  s.push_back(text("fe.fixed[].set", R, "", "node set name (geogrid: clamp, far_end, longitudinal_<j>; Gmsh: physical group)"));
  s.push_back(choice("fe.fixed[].dofs", D, "xyz", "xyz|x|y|z|xy|xz|yz", "components held"));
  s.push_back(list("fe.loads", O, "constant loads on node sets"));
  s.push_back(text("fe.loads[].set", R, "", "node set name"));
  s.push_back(vec3("fe.loads[].force", R, "", "N", "total force, split equally over the set's nodes"));
  // ---- coupling -----------------------------------------------------------------------------
  s.push_back(section("coupling", O, "FE-DE coupling; needs sample and fe"));
  s.push_back(integer("coupling.n_substeps", D, "0", 0, 1e6, "DE steps per FE step; 0 = the largest stable"));
  s.push_back(real("coupling.fe_time_step_safety", D, "0.9", "-", 0.0, 1.0, true, false,
                   "physical FE masses: n Δt_DE ≤ this × the FE step bound"));
  s.push_back(choice("coupling.sample_placement", D, "split", "split|rain_through|clear|keep",
                     "how a generated sample makes room for the mesh. split: a pack or deposit sample is prepared "
                     "separately in the slabs of the box below, between and above the mesh layers' z ranges, each "
                     "against smooth walls at the layer faces, so that the sand lies flat on the grid as placed "
                     "around it in the test (a lattice sample is cleared); rain_through (deposit only): as split, "
                     "but each slab above a grid is rained onto the grid's elements and the sand below them (held "
                     "fixed), so that it falls through the apertures and fills them, as the test's sand was rained "
                     "onto the laid grid; clear: spheres reaching into an element are removed; keep: nothing is done"));
  s.push_back(section("footing", O, "a rigid footing: one of the walls (give it an extent), driven by stages[].footing"));
  s.push_back(text("footing.wall", R, "", "name of the wall that is the footing (its normal points into the soil)"));
  s.push_back(real("footing.friction_angle", O, "", "deg", 0.0, 90.0, false, true,
                   "friction angle of the base, a wall material of its own (rough: sand cemented to it, paper §4.1); "
                   "absent = materials.wall"));
  s.push_back(flag("footing.place_on_surface", D, "false",
                   "at the start of the first stage with a footing action, move the footing along its normal until it "
                   "touches the highest sphere under its rectangle (paper §4.1: placed at the soil surface), so that "
                   "footing_settlement counts from contact"));
  s.push_back(real("footing.peak_drop", D, "0.05", "-", 0.0, 1.0, true, true,
                   "displacement-controlled footing: the ultimate bearing capacity is the peak of the "
                   "pressure-settlement curve once the pressure has fallen this fraction below it (docs/bearing_capacity.md)"));
  s.push_back(positive("footing.max_settlement", O, "", "m",
                       "end the run, finished, at the end of the first stage after which the footing has settled more "
                       "than this (a failed footing: later increments would plunge at the servo's speed cap); the "
                       "summary gives the stages not run. Absent = run every stage"));
  // ---- stages -------------------------------------------------------------------------------
  s.push_back(list("stages", R, "the loading stages, run in order"));
  s.push_back(text("stages[].name", R, "", "stage name (output and log)"));
  s.push_back(list("stages[].walls", O, "wall controls set at the stage start"));
  s.push_back(text("stages[].walls[].wall", R, "", "wall name"));
  s.push_back(choice("stages[].walls[].control", R, "", "fixed|velocity|servo", "control for this stage"));
  s.push_back(vec3("stages[].walls[].velocity", D, "[0, 0, 0]", "m/s", "velocity (control: velocity)"));
  s.push_back(nonnegative("stages[].walls[].stress", D, "0", "Pa", "target compressive stress (control: servo)"));
  s.push_back(section("stages[].clamp", O, "pull the fe.clamp_set node set by an increment, then hold"));
  s.push_back(positive("stages[].clamp.velocity", R, "", "m/s", "clamp speed"));
  s.push_back(positive("stages[].clamp.displacement", R, "", "m", "increment of this stage"));
  s.push_back(vec3("stages[].clamp.direction", D, "[1, 0, 0]", "-", "unit pull direction"));
  s.push_back(list("stages[].prescribe", O, "FE node sets moved rigidly by an increment, then held"));
  s.push_back(text("stages[].prescribe[].set", R, "", "node set (constrained in all components)"));
  s.push_back(vec3("stages[].prescribe[].displacement", R, "", "m", "increment of this stage"));
  s.push_back(positive("stages[].prescribe[].speed", D, ".inf", "m/s", "speed; .inf = in one step"));
  s.push_back(section("stages[].footing", O, "footing action of the stage: pressure (servo) or velocity; needs footing"));
  s.push_back(positive("stages[].footing.pressure", O, "", "Pa", "hold this mean contact pressure on the footing base"));
  s.push_back(real("stages[].footing.velocity", O, "", "m/s", -kInf, kInf, false, false,
                   "move the footing at this speed along its normal (into the soil > 0)"));
  s.push_back(positive("stages[].footing.settlement", O, "", "m",
                       "with velocity: the stage's target settlement increment, then the footing is held"));
  s.push_back(section("stages[].tolerances", D, "the stage is converged when every measure applicable is below its tolerance"));
  s.push_back(positive("stages[].tolerances.unbalanced_force", D, "0.01", "-", "DE unbalanced-force ratio"));
  s.push_back(positive("stages[].tolerances.fe_residual", D, "1e-4", "-", "FE residual ratio"));
  s.push_back(positive("stages[].tolerances.servo_stress", D, "0.02", "-", "relative stress error of every servo wall"));
  s.push_back(real("stages[].tolerances.clamp_force_drift", D, "0", "-", 0.0, 1.0, false, true,
                   "held clamp: the FE side also counts as converged, whatever its residual, when the clamp reaction "
                   "changed by less than this fraction of its magnitude over the last clamp_force_window steps (a grid "
                   "sliding in the sand, whose residual stays at the level of the contact noise); 0 = off"));
  s.push_back(integer("stages[].tolerances.clamp_force_window", D, "10000", 1, 1e15,
                      "steps over which clamp_force_drift is measured (DE steps; FE steps in an FE-only case), "
                      "counted from the clamp's stop"));
  s.push_back(section("stages[].limits", D, "a stage reaching a limit ends not converged"));
  s.push_back(integer("stages[].limits.max_steps", D, "100000", 1, 1e15, "steps (DE steps; FE steps in an FE-only case)"));
  s.push_back(nonnegative("stages[].limits.max_time", D, "0", "s", "simulated time of the stage; 0 = no limit"));
  s.push_back(nonnegative("stages[].duration", D, "0", "s",
                          "> 0: a displacement-controlled stage (triaxial or direct shear loading) that runs this "
                          "simulated time and ends as reached, without the equilibrium checks; 0 = run to convergence"));
  s.push_back(integer("stages[].check_every", D, "100", 1, 1e12, "steps between convergence checks"));
  s.push_back(flag("stages[].fatal", D, "false", "not converging fails the run (exit status 1)"));
  s.push_back(flag("stages[].snapshot", D, "true", "write particles and mesh at the stage end"));
  // ---- calibration tests (DE only) ---------------------------------------------------------
  s.push_back(section("triaxial", O,
                      "a cuboid triaxial cell of the six box walls: σ1 on z_min/z_max, σ3 on the four lateral walls; "
                      "while declared the walls' areas follow the sample's current faces; series axial_strain, "
                      "volumetric_strain, sigma1, sigma3, deviator_stress, friction_angle"));
  s.push_back(text("triaxial.from_stage", D, "", "stage from whose start strains are measured; \"\" = the first"));
  s.push_back(section("direct_shear", O,
                      "a split shear box: series shear_displacement, shear_stress, normal_stress, shear_friction_angle"));
  s.push_back({"direct_shear.upper_walls", KeyType::kStringList, R, "", "", -kInf, kInf, false, false, "",
               "walls of the moving upper half (their forces along direction make the shear force)"});
  s.push_back(text("direct_shear.normal_wall", R, "", "the (servo) wall holding the normal stress"));
  s.push_back(vec3("direct_shear.direction", D, "[1, 0, 0]", "-", "unit shear direction"));
  s.push_back(positive("direct_shear.area", R, "", "m²", "nominal shear-plane area (τ = force / area)"));
  s.push_back(text("direct_shear.from_stage", D, "", "stage from whose start the shear displacement is measured; \"\" = the first"));
  // ---- outputs ------------------------------------------------------------------------------
  s.push_back(section("outputs", D, "what is recorded"));
  s.push_back({"outputs.series", KeyType::kStringList, D, "[]", "", -kInf, kInf, false, false, "",
               "time series to record (docs: Time series); [] = every series the scene provides"});
  s.push_back(integer("outputs.every_steps", D, "1000", 1, 1e15, "record interval in steps (and at every stage end)"));
  s.push_back(flag("outputs.snapshots", D, "true", "stage-end snapshots (with stages[].snapshot)"));
  s.push_back(list("outputs.profiles", O, "FE profiles along a line, at every stage end (Figs. 6, 7)"));
  s.push_back(text("outputs.profiles[].name", R, "", "profile name"));
  s.push_back(choice("outputs.profiles[].quantity", D, "displacement", "displacement|tension",
                     "displacement: mean nodal displacement at each station of the line; tension: also the mean "
                     "tensile force P of the longitudinal members at each station's section (P_xx of Fig. 7)"));
  s.push_back(vec3("outputs.profiles[].point", R, "", "m", "a point of the line (reference coordinates)"));
  s.push_back(vec3("outputs.profiles[].direction", R, "", "-", "line direction"));
  s.push_back(positive("outputs.profiles[].tolerance", D, "1e-3", "m", "nodes within this distance of the line"));
  s.push_back(list("outputs.stress_cells", O,
                   "DE measurement cells along a line (Fig. 14): each stage end writes the average stress "
                   "(1/V) Σ f ⊗ l of the contacts in each cell to /profiles/<name>"));
  s.push_back(text("outputs.stress_cells[].name", R, "", "profile name"));
  s.push_back(vec3("outputs.stress_cells[].point", R, "", "m", "start of the line (e.g. the footing centre at its base)"));
  s.push_back(vec3("outputs.stress_cells[].direction", D, "[0, 0, -1]", "-", "unit direction along a coordinate axis"));
  s.push_back(positive("outputs.stress_cells[].size", R, "", "m", "cell length along the line"));
  s.push_back(positive("outputs.stress_cells[].width", R, "", "m", "cell extent across the line (both other axes)"));
  s.push_back(integer("outputs.stress_cells[].count", D, "10", 1, 1e6, "number of cells"));
  // ---- references ---------------------------------------------------------------------------
  s.push_back(list("references", O, "reference curves the summary reports the error against"));
  s.push_back(text("references[].name", R, "", "curve name"));
  s.push_back(text("references[].file", R, "", "CSV file (x,y per line; '#' comment lines say where the points came from)"));
  s.push_back(text("references[].x", R, "", "recorded series the reference x is compared on"));
  s.push_back(text("references[].y", R, "", "recorded series compared with the reference y"));
  s.push_back(nonnegative("references[].tolerance", D, "0", "-",
                          "largest error allowed (measured by tolerance_measure; unit of y for *_abs); 0 = reported, not checked"));
  s.push_back(choice("references[].model_points", D, "all", "all|stage_ends",
                     "model records compared: all (interpolated along the recording, first bracketing segment) or "
                     "stage_ends (the converged state of each stage only: use it for curves held at each increment, "
                     "where all would take the first arrival at a held x); stage_ends needs the stage series"));
  s.push_back(text("references[].from_stage", D, "",
                   "compare only the records from the start of this stage on (a curve whose x restarts in a stage, e.g. "
                   "the strain of a triaxial shear measured from triaxial.from_stage); \"\" = every stage"));
  s.push_back(choice("references[].tolerance_measure", D, "max_rel", "max_rel|rms_rel|max_abs|rms_abs",
                     "error measure the tolerance applies to (summary JSON: within_tolerance)"));
  return s;
}

std::string_view type_name(KeyType t) {
  switch (t) {
    case KeyType::kSection: return "section";
    case KeyType::kList: return "list";
    case KeyType::kBool: return "bool";
    case KeyType::kInt: return "int";
    case KeyType::kReal: return "real";
    case KeyType::kString: return "string";
    case KeyType::kChoice: return "choice";
    case KeyType::kVec3: return "[x, y, z]";
    case KeyType::kStringList: return "[strings]";
  }
  return "?";
}

std::string number(double x) {
  std::ostringstream o;
  o << x;
  return o.str();
}

}  // namespace

const std::vector<KeySpec>& case_schema() {
  static const std::vector<KeySpec> schema = build_schema();
  return schema;
}

const KeySpec* find_key(std::string_view path) {
  for (const KeySpec& k : case_schema())
    if (k.path == path) return &k;
  return nullptr;
}

std::string range_text(const KeySpec& k) {
  if (k.type != KeyType::kReal && k.type != KeyType::kInt) return "";
  const bool lo = std::isfinite(k.min), hi = std::isfinite(k.max);
  std::ostringstream o;  // (streams: GCC 12 warns falsely on "literal" + std::string)
  if (lo && hi) o << (k.min_open ? "(" : "[") << number(k.min) << ", " << number(k.max) << (k.max_open ? ")" : "]");
  else if (lo) o << (k.min_open ? "> " : ">= ") << number(k.min);
  else if (hi) o << (k.max_open ? "< " : "<= ") << number(k.max);
  return o.str();
}

std::string schema_markdown() {
  std::ostringstream o;
  o << "# Case file reference\n\n"
       "Generated from the schema in `src/io/case_schema.cpp` by `fedem-run --schema-markdown`;\n"
       "a test checks that this file matches it. Units are SI. Key paths use `.` between map keys\n"
       "and `[]` for the items of a list. *required* keys must be given when their parent is;\n"
       "*optional* keys and sections may be left out (a section left out is not built); other\n"
       "keys take the default shown. Unknown keys are errors.\n\n"
       "| key | type | default | unit | range | meaning |\n"
       "|---|---|---|---|---|---|\n";
  for (const KeySpec& k : case_schema()) {
    std::string def;
    if (k.presence == Presence::kRequired) def = "*required*";
    else if (k.presence == Presence::kOptional) def = "*optional*";
    else if (!k.default_value.empty()) def.append("`").append(k.default_value).append("`");
    std::string type(type_name(k.type));
    if (k.type == KeyType::kChoice) type = std::string("`").append(k.choices).append("`");
    std::string meaning(k.meaning);
    for (std::size_t p = meaning.find('|'); p != std::string::npos; p = meaning.find('|', p + 2)) meaning.replace(p, 1, "\\|");
    std::string choices_md = type;
    for (std::size_t p = choices_md.find('|'); p != std::string::npos; p = choices_md.find('|', p + 2))
      choices_md.replace(p, 1, "\\|");
    o << "| `" << k.path << "` | " << choices_md << " | " << def << " | " << k.unit << " | " << range_text(k) << " | "
      << meaning << " |\n";
  }
  o << "\n## Time series\n\n"
       "Recorded every `outputs.every_steps` steps and at every stage end (names for `outputs.series`\n"
       "and `references[].x`/`.y`); which exist depends on the scene:\n\n"
       "| series | unit | present when |\n|---|---|---|\n"
       "| `time` | s | always (DE time; FE time in an FE-only case) |\n"
       "| `stage` | - | always (stage index from 0) |\n"
       "| `steps` | - | always (DE steps; FE steps in an FE-only case) |\n"
       "| `unbalanced_force` | - | sample |\n"
       "| `kinetic_energy` | J | sample |\n"
       "| `wall_<name>_stress` | Pa | walls (compressive normal stress over the wall's area) |\n"
       "| `wall_<name>_position` | m | walls (displacement along the wall's normal) |\n"
       "| `axial_strain`, `volumetric_strain`, `sigma1`, `sigma3`, `deviator_stress`, `friction_angle` | -, -, Pa, Pa, Pa, deg | triaxial |\n"
       "| `shear_displacement`, `shear_stress`, `normal_stress`, `shear_friction_angle` | m, Pa, Pa, deg | direct_shear |\n"
       "| `fe_residual` | - | fe |\n"
       "| `fe_damping` | 1/s | fe (dynamic-relaxation damping c of the last step) |\n"
       "| `clamp_displacement` | m | fe with the clamp node set (along the clamp direction) |\n"
       "| `clamp_force` | N | fe with the clamp node set (reaction along the clamp direction) |\n"
       "| `clamp_strain` | - | fe geogrid with the clamp node set (clamp displacement / fe.geogrid.length) |\n"
       "| `clamp_force_per_width` | N/m | fe geogrid with the clamp node set (clamp force / fe.geogrid.width) |\n"
       "| `set_<name>_force_x`, `_y`, `_z` | N | fe, for every fixed and prescribed set (reaction) |\n"
       "\n## Run summary\n\n"
       "Printed at the end of a run, written by `--summary FILE.json` and as attributes of the output's\n"
       "`/summary` group:\n\n"
       "| JSON key | HDF5 `/summary` | unit | meaning |\n|---|---|---|---|\n"
       "| `wall_seconds`, `cpu_seconds` | same | s | run time, summed over the processes of a resumed run (the time between them not counted) |\n"
       "| `processes` | same | - | processes the run took: 1, plus one per `--resume` |\n"
       "| `particles`, `elements` | same | - | spheres and FE elements of the scene |\n"
       "| `de_steps`, `fe_steps` | same | - | steps taken |\n"
       "| `stages` | `stages` (a count; per stage: `/stages`) | - | name, converged, steps, end_time, reason of each stage |\n"
       "| `converged` | same (0/1) | - | every stage converged |\n"
       "| `ultimate_bearing_capacity` | `bearing_capacity*` (footing cases only) | | ultimate bearing capacity q_u "
       "(docs/bearing_capacity.md); null / NaN when the curve shows no failure or the case has no footing |\n"
       "| `.pressure` | `bearing_capacity` | Pa | q_u: the peak (displacement control) or the largest pressure held "
       "before the first increment not carried (pressure control) |\n"
       "| `.settlement` | `bearing_capacity_settlement` | m | footing settlement at q_u |\n"
       "| `.stage` | `bearing_capacity_stage` (index, −1: none) | - | stage of q_u |\n"
       "| `.criterion` | `bearing_capacity_criterion` | - | `peak` or `runaway` (HDF5 also `none`, `not recorded`) |\n"
       "| `.failed_stage`, `.failed_pressure` | `bearing_capacity_failed_stage`, `_failed_pressure` | -, Pa | "
       "runaway: the first increment not carried and its target (q_u lies below it) |\n"
       "| `errors` | `errors/<reference>` | | error against each reference curve (docs/regression.md) |\n";
  return o.str();
}

}  // namespace fedem::io
