#pragma once
/// The validated, YAML-free description of a case (DESIGN §2: case file → scene description →
/// solver objects). fedem::io::load_case fills it from a YAML file after checking it against the
/// schema (fedem/io/case_schema.hpp); code that builds scenes in C++ fills it directly. Every
/// quantity is SI; angles are converted to tan φ at load. Optional parts are std::optional: a
/// part that is absent is not built (no sample: no DE solver; no mesh: no FE solver).
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "fedem/core/types.hpp"
#include "fedem/de/material.hpp"
#include "fedem/de/wall.hpp"
#include "fedem/fe/geogrid.hpp"
#include "fedem/fe/relaxation_solver.hpp"

namespace fedem::scene {

/// Run-wide settings (`run:`).
struct RunSettings {
  int threads = 0;                         ///< OpenMP threads, 0 = OpenMP default
  double time_step = 0.0;                  ///< fixed DE Δt [s]; 0 = automatic
  double time_step_safety = 0.3;           ///< automatic DE Δt / bound, in (0, 1]
  Vec3 gravity = Vec3(0.0, 0.0, -9.81);    ///< [m/s²]
  double local_damping = 0.2;              ///< Cundall λ in [0, 1)
  double skin = 0.0;                       ///< Verlet skin [m]; 0 = automatic
  double max_memory_fraction = 0.8;        ///< refuse a case whose estimate exceeds this × RAM
};

/// Linear elastic structure material (`materials.structure:`).
struct StructureMaterial {
  double young_modulus = 0.0;  ///< [Pa]
  double poisson_ratio = 0.3;  ///< [-]
  double density = 0.0;        ///< [kg/m³] (physical masses only)
};

/// Materials (`materials:`). Wall and interface materials are contact materials of the DE law.
struct Materials {
  std::optional<de::Material> particle;
  std::optional<de::Material> wall;
  std::optional<de::Material> interface;
  std::optional<StructureMaterial> structure;
};

enum class SampleSource { kGenerate, kText, kHdf5 };
enum class PackingMethod { kLattice, kPack, kDeposit };
enum class RadiusDistribution { kUniform, kNormal, kSieve };

/// One point of a sieve curve (`sample.generate.sieve[]`).
struct SievePoint {
  double size = 0.0;     ///< sieve size [m] (before up-scaling)
  double passing = 0.0;  ///< cumulative percent passing by mass [%]
};

/// Radius expansion to a target porosity (`sample.generate.pack:`, de::PackingSettings).
struct PackGeneration {
  double target_porosity = 0.39;        ///< [-]
  double measurement_margin = 0.0;      ///< porosity region = box shrunk by this [m]
  double jamming_stress = 5e3;          ///< mean wall stress at which growth stops [Pa]
  double growth_rate = 5e-5;            ///< largest relative radius growth per step [-]
  double initial_friction_factor = 1.0; ///< friction during growth over the material's [-]
  double friction_reduction = 0.5;      ///< friction factor applied at each jam [-]
  double equilibrium_tolerance = 0.01;  ///< unbalanced-force ratio of the relaxed sample
  long max_steps = 2'000'000;
};

/// Gravitational deposition in layers (`sample.generate.deposit:`, de::DepositionSettings).
struct DepositGeneration {
  int layers = 1;
  double layer_thickness = 0.025;      ///< [m]
  double expected_porosity = 0.40;     ///< sizes each layer's solid volume [-]
  double cloud_solid_fraction = 0.25;  ///< of the released cloud [-]
  double equilibrium_tolerance = 0.01;
  long max_steps_per_layer = 1'000'000;
  /// tan φ between the spheres while they are rained and settle [-]; NaN = the particle
  /// material's. A lower value gives a denser deposit (the spheres slide into a closer
  /// packing); the scene then runs with the material's friction (DESIGN §1.2).
  double friction = std::numeric_limits<double>::quiet_NaN();
  /// Level the bed at the nominal top (box_min.z + layers × layer_thickness): the spheres
  /// reaching above it are removed, as a surface screeded flat.
  bool level = false;
  /// Set by a split placement (not a case key): the slab's first layer is layer `first_layer`
  /// of the whole deposit (its seeds), and the slab is levelled at `level_at` [m] if finite.
  int first_layer = 0;
  double level_at = std::numeric_limits<double>::infinity();
};

/// A generated sample (`sample.generate:`).
struct SampleGeneration {
  Vec3 box_min = Vec3::Zero();  ///< [m]
  Vec3 box_max = Vec3::Zero();  ///< [m]
  PackingMethod method = PackingMethod::kLattice;
  RadiusDistribution distribution = RadiusDistribution::kUniform;
  double mean_radius = 0.0;     ///< [m]
  double radius_spread = 0.0;   ///< uniform: half width; normal: standard deviation [m]
  double lattice_gap = 0.05;    ///< lattice spacing = 2 r_max (1 + gap)
  long seed = 1;
  std::vector<SievePoint> sieve;  ///< distribution: sieve
  double upscaling = 1.0;         ///< sieve sizes × this
  PackGeneration pack;            ///< method: pack
  DepositGeneration deposit;      ///< method: deposit
};

/// Where the particles come from (`sample:`).
struct SampleSpec {
  SampleSource source = SampleSource::kGenerate;
  std::string file;                         ///< text or HDF5 sample (resolved against the case)
  std::optional<SampleGeneration> generate;
  long particle_count_hint = 0;             ///< counted or estimated at load (memory estimate)
  /// A file sample's spheres, read after the memory check (io::read_sample_data) [m].
  std::vector<Vec3> positions;
  std::vector<double> radii;
};

/// A rigid wall (`walls[]` or the six walls of `box:`).
struct WallSpec {
  de::Wall wall;  ///< control, velocity, servo parameters as in de::Wall
};

/// A fixed constraint of an FE node set (`fe.fixed[]`).
struct FixedSet {
  std::string set;
  fe::DofMask dofs = fe::kAllDofs;
};

/// A constant total load on an FE node set, split equally over its nodes (`fe.loads[]`).
struct LoadedSet {
  std::string set;
  Vec3 force = Vec3::Zero();  ///< total [N]
};

enum class MeshSource { kGeogrid, kGmsh };

/// The FE structure (`fe:`).
struct MeshSpec {
  MeshSource source = MeshSource::kGeogrid;
  fe::Mesh mesh;               ///< the mesh, generated or read at load (node sets are checked against it)
  fe::GeogridParams geogrid;
  std::vector<Vec3> layer_offsets;  ///< fe.geogrid.layers: copies shifted by these [m]; empty = one grid
  std::string gmsh_file;       ///< resolved against the case file
  double length_scale = 1.0;   ///< Gmsh coordinates × this = metres
  fe::RelaxationSettings relaxation;
  std::vector<FixedSet> fixed;
  std::vector<LoadedSet> loads;
  std::string clamp_set = "clamp";  ///< node set a stage's `clamp` action moves
};

/// FE-DE coupling (`coupling:`).
struct CouplingSpec {
  int n_substeps = 0;                ///< DE steps per FE step; 0 = the largest stable
  double fe_time_step_safety = 0.9;  ///< physical FE masses: n Δt_DE ≤ this × the FE bound
  enum class Placement { kSplit, kRainThrough, kClear, kKeep };
  Placement sample_placement = Placement::kSplit;  ///< how a generated sample makes room for the mesh
};

/// The rigid footing (`footing:`): one of the walls, driven by the stages' footing actions.
struct FootingSpec {
  std::string wall;
  int wall_index = -1;  ///< resolved at load
  /// tan φ of the base (a wall material of its own, e.g. rough: sand cemented to it, §4.1);
  /// absent = materials.wall.
  std::optional<double> friction;
  /// Move the wall along its normal, at the start of the first stage with a footing action,
  /// until it touches the highest sphere under it
  /// (§4.1: the footing "initially placed at the surface of the soil layer"), so that its
  /// settlement is counted from first contact.
  bool place_on_surface = false;
  /// Displacement control: the fall after the peak of the pressure–settlement curve, as a
  /// fraction of the peak, that makes it the ultimate bearing capacity (bearing_capacity.hpp).
  double peak_drop = 0.05;
  /// End the run, finished, at the end of the first stage after which the footing has settled
  /// more than this [m]: a footing that has failed (the later increments would only plunge at
  /// the servo's speed cap). Infinite = run every stage.
  double max_settlement = std::numeric_limits<double>::infinity();
};

/// A wall's control for one stage (`stages[].walls[]`).
struct WallAction {
  std::string wall;
  int wall_index = -1;  ///< resolved at load
  de::WallControl control = de::WallControl::kFixed;
  Vec3 velocity = Vec3::Zero();  ///< [m/s]
  double stress = 0.0;           ///< servo target [Pa]
};

/// The clamp pulled by `displacement` along `direction` at `velocity`, then held.
struct ClampAction {
  double velocity = 0.0;      ///< [m/s]
  double displacement = 0.0;  ///< increment of this stage [m]
  Vec3 direction = Vec3::UnitX();
};

/// A node set moved rigidly by an increment (`stages[].prescribe[]`).
struct PrescribeAction {
  std::string set;
  Vec3 displacement = Vec3::Zero();  ///< increment of this stage [m]
  double speed = std::numeric_limits<double>::infinity();  ///< [m/s]
};

/// A stage's footing action: hold a pressure (servo wall) or move at a velocity along the
/// footing's normal, optionally until a settlement increment is reached.
struct FootingAction {
  std::optional<double> pressure;    ///< mean contact pressure on the base [Pa]
  std::optional<double> velocity;    ///< along the wall normal, into the soil > 0 [m/s]
  std::optional<double> settlement;  ///< with velocity: increment of this stage [m]
};

struct StageTolerances {
  double unbalanced_force = 0.01;  ///< DE unbalanced-force ratio
  double fe_residual = 1e-4;       ///< FE residual ratio
  double servo_stress = 0.02;      ///< relative servo stress error
  /// With a held clamp, the FE side also counts as converged when the clamp reaction changed by
  /// less than this fraction of its magnitude over the last clamp_force_window steps (a grid
  /// sliding in the sand, whose residual stays at the level of the contact noise); 0 = off.
  double clamp_force_drift = 0.0;
  long clamp_force_window = 10000;  ///< steps (DE steps; FE steps in an FE-only case)
};

struct StageLimits {
  long max_steps = 100000;  ///< DE steps (FE steps in an FE-only case)
  double max_time = 0.0;    ///< simulated time of the stage [s]; 0 = no limit
};

/// One stage (`stages[]`).
struct StageSpec {
  std::string name;
  std::vector<WallAction> walls;
  std::optional<ClampAction> clamp;
  std::vector<PrescribeAction> prescribe;
  std::optional<FootingAction> footing;
  StageTolerances tolerances;
  StageLimits limits;
  double duration = 0.0;   ///< > 0: a displacement-controlled stage (shearing) that ends, reached, after this simulated time [s]
  long check_every = 100;  ///< steps between convergence checks
  bool fatal = false;      ///< not converging fails the run (exit 1)
  bool snapshot = true;    ///< write a snapshot at the stage end
};

/// An FE displacement profile along a line, written at each stage end (`outputs.profiles[]`).
struct ProfileSpec {
  std::string name;
  Vec3 point = Vec3::Zero();
  Vec3 direction = Vec3::UnitX();
  double tolerance = 1e-3;  ///< [m]
  bool tension = false;     ///< also the members' mean section force at each station (Fig. 7)
};

/// Measurement cells along a line (`outputs.stress_cells[]`, paper Fig. 14): `count` boxes of
/// `size` along `direction` and `width` across it, the first starting at `point`; each stage
/// end writes their average contact stress (fedem/de/contact_stress.hpp).
struct StressCellSpec {
  std::string name;
  Vec3 point = Vec3::Zero();          ///< start of the line [m]
  Vec3 direction = -Vec3::UnitZ();    ///< unit; along an axis
  double size = 0.0;                  ///< cell length along the line [m]
  double width = 0.0;                 ///< cell extent across the line [m]
  int count = 1;
};

struct OutputSpec {
  std::vector<std::string> series;  ///< empty = every series the scene provides
  long every_steps = 1000;          ///< record interval [steps]
  bool snapshots = true;
  std::vector<ProfileSpec> profiles;
  std::vector<StressCellSpec> stress_cells;
};

/// Which error measure a reference's tolerance bounds (fedem/scene/reference_error.hpp).
enum class ToleranceMeasure { kMaxRel, kRmsRel, kMaxAbs, kRmsAbs };

/// A reference curve: a CSV of (x, y) points compared with two recorded series.
struct ReferenceSpec {
  std::string name;
  std::string file;  ///< resolved against the case file
  std::string x;     ///< series name for x
  std::string y;     ///< series name for y
  std::vector<double> x_points, y_points;  ///< the curve, read at load
  double tolerance = 0.0;  ///< largest allowed error (0: reported only); unit of y for the *_abs measures
  ToleranceMeasure tolerance_measure = ToleranceMeasure::kMaxRel;
  bool stage_ends_only = false;  ///< compare the stage-end records only (references[].model_points)
  std::string from_stage;        ///< compare the records from the start of this stage on ("" = all)
  int from_stage_index = 0;
};

/// A cuboid triaxial cell of the six `box` walls (`triaxial:`): σ1 along z (axial walls z_min,
/// z_max), σ3 on the four lateral walls. While declared, every wall's area follows the sample's
/// current cross-sections, so the servo walls hold a true stress.
struct TriaxialSpec {
  std::string from_stage;  ///< strains are measured from the start of this stage
  int from_stage_index = 0;
  int walls[6] = {-1, -1, -1, -1, -1, -1};  ///< x_min, x_max, y_min, y_max, z_min, z_max
};

/// A split shear box (`direct_shear:`): the upper walls move together along `direction`, the
/// normal stress is held by `normal_wall`.
struct DirectShearSpec {
  std::vector<std::string> upper_walls;
  std::vector<int> upper_indices;
  std::string normal_wall;
  int normal_index = -1;
  Vec3 direction = Vec3::UnitX();
  double area = 0.0;        ///< nominal shear-plane area [m²]
  std::string from_stage;   ///< shear displacement measured from the start of this stage
  int from_stage_index = 0;
};

struct CaseDescription {
  std::string source;     ///< case file path (messages)
  std::string text;       ///< the case file as read (written to the output)
  std::string effective;  ///< the validated case with defaults filled, as YAML
  RunSettings run;
  Materials materials;
  std::optional<SampleSpec> sample;
  std::vector<WallSpec> walls;
  std::optional<MeshSpec> mesh;
  std::optional<CouplingSpec> coupling;
  std::optional<FootingSpec> footing;
  std::vector<StageSpec> stages;
  std::optional<TriaxialSpec> triaxial;
  std::optional<DirectShearSpec> direct_shear;
  OutputSpec outputs;
  std::vector<ReferenceSpec> references;
};

/// Name, unit and meaning of a recorded time series.
struct SeriesInfo {
  std::string name;
  std::string units;
  std::string meaning;
};

/// Every time series the described scene can record, in recording order.
std::vector<SeriesInfo> available_series(const CaseDescription& c);

/// Memory a case needs, estimated from its particle and element counts [bytes].
double estimate_memory_bytes(const CaseDescription& c);

}  // namespace fedem::scene
