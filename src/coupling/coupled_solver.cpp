#include "fedem/coupling/coupled_solver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "fedem/core/error.hpp"
#include "fedem/core/parallel.hpp"

namespace fedem::coupling {
namespace {

using Clock = std::chrono::steady_clock;
double seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

void check_settings(const CouplingSettings& s) {
  if (s.substeps < 0) throw InputError("coupling: substeps must be >= 0 (0 = automatic)");
  if (!(s.fe_time_step_safety > 0.0 && s.fe_time_step_safety <= 1.0))
    throw InputError("coupling: fe_time_step_safety must be in (0, 1]");
  if (!(s.skin >= 0.0)) throw InputError("coupling: skin must be >= 0 m (0 = the DE skin)");
  if (!(s.facet_margin >= 0.0)) throw InputError("coupling: facet_margin must be >= 0 m (0 = the skin)");
  if (!(s.max_overlap_ratio > 0.0)) throw InputError("coupling: max_overlap_ratio must be > 0");
}

}  // namespace

CoupledSolver::CoupledSolver(de::Solver& de, CouplingSettings settings) : de_(de), settings_(settings) {
  check_settings(settings_);
}

CoupledSolver::CoupledSolver(de::Solver& de, fe::RelaxationSolver& fe, const InterfaceMaterial& interface,
                             CouplingSettings settings)
    : de_(de), fe_(&fe), interface_(interface), settings_(settings) {
  check_settings(settings_);
  interface_.validate();
}

void CoupledSolver::initialize() {
  if (!initialized_) de_automatic_ = de_.settings().time_step <= 0.0;
  if (de_automatic_) de_.settings().time_step = 0.0;  // the DE solver picks its own first step
  de_.initialize();
  contacts_.clear();
  facets_ = FacetSet{};
  facets_stale_ = false;
  hot_quads_behind_ = false;
  grid_ = FacetGrid{};
  active_.clear();
  position_at_search_.clear();
  n_ = 1;
  initialized_ = true;
  if (fe_ == nullptr || fe_->mesh().element_count() == 0) return;  // pure DE: nothing to build

  facets_.build(fe_->mesh());
  const Index nodes = fe_->node_count();
  node_x_.assign(static_cast<std::size_t>(nodes), Vec3::Zero());
  node_v_.assign(static_cast<std::size_t>(nodes), Vec3::Zero());
  node_x_binned_.clear();
  node_drift_ = 0.0;
  node_stiffness_.assign(static_cast<std::size_t>(nodes), 0.0);
  load_fe_state();
  refresh_all_facets();
  hot_quads_.clear();
  quad_is_hot_.assign(static_cast<std::size_t>(facets_.quad_count()), 0);
  impulse_.resize(nodes);
  interface_force_ = Eigen::VectorXd::Zero(3 * static_cast<Eigen::Index>(nodes));
  rolling_ = interface_.rolling_stiffness > 0.0;

  const de::ParticleSet& p = de_.particles();
  facet_force_.assign(static_cast<std::size_t>(p.size()), Vec3::Zero());
  facet_moment_.assign(static_cast<std::size_t>(p.size()), Vec3::Zero());
  double r_max = 0.0;
  lambda_potential_ = 0.0;
  for (Index i = 0; i < p.size(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    r_max = std::max(r_max, p.radius[k]);
    if (p.flags[k] & de::kFixed) continue;
    const de::ContactParameters cp = facet_contact_parameters(
        de_.materials()[p.material[k]].young_modulus, interface_.young_modulus, p.radius[k], interface_.stiffness_ratio,
        interface_.friction, interface_.rolling_stiffness, interface_.rolling_limit);
    const double inv_m = 1.0 / p.mass[k], inv_i = 1.0 / p.inertia[k];
    lambda_potential_ =
        std::max(lambda_potential_,
                 std::max(cp.kn * inv_m, cp.kt * (inv_m + p.radius[k] * p.radius[k] * inv_i)) + cp.kr * inv_i);
  }
  skin_ = settings_.skin > 0.0 ? settings_.skin : de_.skin();
  if (!(skin_ > 0.0)) skin_ = 1e-3;  // no particles: any positive skin (nothing is searched)
  margin_ = settings_.facet_margin > 0.0 ? settings_.facet_margin : skin_;
  cell_ = 2.0 * (r_max + skin_);
  update_broad_phase();
}

bool CoupledSolver::load_fe_state() {
  nodes_moving_ = false;
  bool moved = false;
  const bool binned = node_x_binned_.size() == node_x_.size();
  double drift = 0.0;
  for (Index i = 0; i < fe_->node_count(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    const Vec3 x = fe_->position(i);
    moved |= x != node_x_[k];
    node_x_[k] = x;
    node_v_[k] = fe_->velocity(i);
    nodes_moving_ |= node_v_[k] != Vec3::Zero();
    if (binned) drift = std::max(drift, (x - node_x_binned_[k]).cwiseAbs().maxCoeff());
  }
  node_drift_ = drift;
  return moved;
}

void CoupledSolver::refresh_hot_quads() {
  facets_.refresh_quads(node_x_, hot_quads_);
  facets_stale_ = static_cast<Index>(hot_quads_.size()) < facets_.quad_count();
}

void CoupledSolver::refresh_all_facets() const {
  facets_.refresh(node_x_);
  facets_stale_ = false;
  hot_quads_behind_ = false;
}

const FacetSet& CoupledSolver::facets() const {
  if (facets_stale_ || hot_quads_behind_) refresh_all_facets();
  return facets_;
}

void CoupledSolver::update_broad_phase() {
  const de::ParticleSet& p = de_.particles();
  bool search = position_at_search_.size() != static_cast<std::size_t>(p.size());
  if (grid_.empty() || node_drift_ > margin_) {
    if (facets_stale_) refresh_all_facets();
    grid_.build(facets_, cell_, margin_);
    node_x_binned_ = node_x_;
    node_drift_ = 0.0;
    search = true;
  }
  if (!search) {
    // Candidates stay complete while every sphere is within a skin of where it was searched
    // (FacetGrid: facets within r + skin of that point are listed while the grid is valid).
    const auto n = static_cast<std::ptrdiff_t>(p.size());
    double max_travel2 = 0.0;
    const double skin2 = skin_ * skin_;
#pragma omp parallel for schedule(static) reduction(max : max_travel2) if (n > 4096)
    for (std::ptrdiff_t i = 0; i < n; ++i)
      max_travel2 = std::max(
          max_travel2,
          (p.position[static_cast<std::size_t>(i)] - position_at_search_[static_cast<std::size_t>(i)]).squaredNorm());
    search = max_travel2 > skin2;
  }
  if (!search) return;
  position_at_search_ = p.position;
  collect_candidates();
  contacts_.remap(active_);
  ++searches_;
}

void CoupledSolver::collect_candidates() {
  const de::ParticleSet& p = de_.particles();
  grid_.find_candidates(position_at_search_, p.radius, skin_, all_offset_, all_facet_);
  // Compact to the active spheres (reused buffers) and collect the hot quads. A sphere that
  // leaves the active list gets no facet load.
  for (Index i : active_) {
    facet_force_[static_cast<std::size_t>(i)].setZero();
    facet_moment_[static_cast<std::size_t>(i)].setZero();
  }
  active_.clear();
  cand_offset_.assign(1, 0);
  cand_facet_.clear();
  for (Index q : hot_quads_) quad_is_hot_[static_cast<std::size_t>(q)] = 0;
  hot_quads_.clear();
  for (Index i = 0; i < p.size(); ++i) {
    const auto b = static_cast<std::size_t>(all_offset_[static_cast<std::size_t>(i)]);
    const auto e = static_cast<std::size_t>(all_offset_[static_cast<std::size_t>(i) + 1]);
    if (b == e) continue;
    active_.push_back(i);
    const auto first = static_cast<std::ptrdiff_t>(cand_facet_.size());
    for (std::size_t k = b; k < e; ++k) {
      const Index f = all_facet_[k];
      cand_facet_.push_back(f);
      const auto q = static_cast<std::size_t>(FacetSet::facet_quad(f));
      if (!quad_is_hot_[q]) {
        quad_is_hot_[q] = 1;
        hot_quads_.push_back(static_cast<Index>(q));
      }
    }
    // In the narrow phase's order, (patch, facet), once per search rather than at every step
    // (the grid lists each facet once, ascending).
    std::sort(cand_facet_.begin() + first, cand_facet_.end(), [&](Index f, Index g) {
      const Index pf = facets_.facet_patch(f), pg = facets_.facet_patch(g);
      return pf != pg ? pf < pg : f < g;
    });
    cand_offset_.push_back(static_cast<Index>(cand_facet_.size()));
  }
  std::sort(hot_quads_.begin(), hot_quads_.end());
  if (facets_stale_) refresh_hot_quads();  // newly hot quads may be behind the nodes
}

void CoupledSolver::choose_steps() {
  double dt = de_.time_step();
  if (de_automatic_) {
    const double bound = de_.time_step_report().bound;
    const double lambda_de = bound > 0.0 && std::isfinite(bound) ? 4.0 / (bound * bound) : 0.0;
    const double lambda_facet = std::max(lambda_potential_, contacts_.statistics().max_lambda);
    const double lambda = lambda_de + lambda_facet;
    if (lambda > 0.0) dt = de_.settings().time_step_safety * 2.0 / std::sqrt(lambda);
  }
  contact_node_stiffness(facets_, contacts_.records(), node_stiffness_);
  fe_->clear_node_stiffness();
  for (Index i = 0; i < fe_->node_count(); ++i)
    if (node_stiffness_[static_cast<std::size_t>(i)] > 0.0)
      fe_->add_node_stiffness(i, node_stiffness_[static_cast<std::size_t>(i)]);
  if (fe_->settings().mass == fe::MassKind::kPhysical) {
    fe_->set_time_step(0.0);  // let the report give the bound with the current node stiffness
    const double limit = settings_.fe_time_step_safety * fe_->time_step_report().bound;
    const double n_max = std::floor(limit / dt);
    if (n_max < 1.0) {
      dt = limit;  // the FE model is the stiffer one: the DE follows its step
      n_ = 1;
    } else {
      const int allowed = n_max > 1e6 ? 1000000 : static_cast<int>(n_max);
      n_ = settings_.substeps > 0 ? std::min(settings_.substeps, allowed) : allowed;
    }
  } else {
    n_ = settings_.substeps > 0 ? settings_.substeps : 1;
  }
  if (dt != de_.time_step() || de_.time_step_report().automatic) de_.set_time_step(dt);
  fe_->set_time_step(n_ * dt);
}

namespace {
const char* member_name(fe::MemberTag t) {
  switch (t) {
    case fe::MemberTag::kLongitudinal: return "longitudinal member";
    case fe::MemberTag::kTransverse: return "transverse member";
    case fe::MemberTag::kJunction: return "junction";
    case fe::MemberTag::kClamp: return "clamp lead";
    case fe::MemberTag::kNone: break;
  }
  return nullptr;
}
}  // namespace

std::string CoupledSolver::overlap_failure_message(double dt) const {
  // Only on failure: find the deepest contact and describe the sphere and what it touches, so
  // that a user can tell a sphere crushed between members from one pressed through a thin face.
  const auto records = contacts_.records();
  const de::ParticleSet& p = de_.particles();
  std::size_t worst = 0;
  double worst_ratio = -1.0;
  for (std::size_t k = 0; k < records.size(); ++k) {
    const double ratio = records[k].overlap / p.radius[static_cast<std::size_t>(records[k].sphere)];
    if (ratio > worst_ratio) worst_ratio = ratio, worst = k;
  }
  std::ostringstream s;
  s << "coupling instability at DE step " << de_.step_count() << ": a sphere-facet overlap reached "
    << 100.0 * contacts_.statistics().max_overlap_ratio << " % of the radius (limit "
    << 100.0 * settings_.max_overlap_ratio << " %)";
  if (worst_ratio >= 0.0) {
    const FacetContactRecord& c = records[worst];
    const auto i = static_cast<std::size_t>(c.sphere);
    const Vec3& x = p.position[i];
    s << ". Sphere id " << p.id[i] << " (radius " << 1e3 * p.radius[i] << " mm, centre [" << x.x() << ", " << x.y()
      << ", " << x.z() << "] m): overlap " << 1e3 * c.overlap << " mm, normal force " << c.normal_force
      << " N on element " << facets_.quad_element(c.quad);
    if (const char* member = member_name(facets_.quad_member(c.quad))) s << " (" << member << ")";
    s << ", face normal [" << c.normal.x() << ", " << c.normal.y() << ", " << c.normal.z() << "]";
    int others = 0;
    double others_force = 0.0;
    for (const FacetContactRecord& o : records)
      if (o.sphere == c.sphere && &o != &c) ++others, others_force += o.normal_force;
    if (others > 0) s << "; it touches " << others << " more facet patch(es), " << others_force << " N in all";
    // A sphere held by a rigid wall on the far side cannot give way: name the wall.
    for (const de::Wall& w : de_.walls()) {
      const bool unbounded = std::isinf(w.half_u) && std::isinf(w.half_v);
      const double gap = (x - w.point).dot(w.normal) - p.radius[i];
      if (unbounded && gap < 0.0 && w.normal.dot(c.normal) < 0.0)
        s << "; it is pressed against wall '" << w.name << "' (overlap " << -1e3 * gap
          << " mm): squeezed between the structure and the wall";
    }
  }
  s << ". Likely cause: the interface modulus is too low for the load, or the DE step (" << dt
    << " s) was fixed above the bound of the facet contacts";
  return s.str();
}

void CoupledSolver::de_substep(bool last) {
  // The facet contacts read the spheres' positions, velocities and spins at the start of the
  // step, which the DE contact pass does not change: they are formed first and handed to the
  // fused DE step as loads, which adds them to each sphere's resultant after its pair and wall
  // contacts, bitwise as adding them between the separate force and integration passes.
  const auto t0 = Clock::now();
  de_.begin_step();
  const auto t1 = Clock::now();
  const double dt = de_.time_step();
  update_broad_phase();
  contacts_.evaluate(facets_, node_v_, active_, cand_offset_, cand_facet_, de_.materials(), interface_, rolling_,
                     de_.particles(), dt, facet_force_, facet_moment_);
  ++narrow_passes_;
  if (contacts_.statistics().max_overlap_ratio > settings_.max_overlap_ratio)
    throw InstabilityError(overlap_failure_message(dt));
  impulse_.add(facets_, contacts_.records(), dt);
  const auto t2 = Clock::now();
  de_.compute_and_integrate({facet_force_, facet_moment_});
  de_.advance_walls();
  const auto t3 = Clock::now();
  // Between FE steps the facets move with the nodal velocities (nothing to do when the mesh is
  // at rest, e.g. fully held). After the last DE step of an FE step nothing reads the facets
  // before the FE step's new positions arrive (step()), so their refresh waits for those.
  if (nodes_moving_) {
    double drift = 0.0;
    for (std::size_t i = 0; i < node_x_.size(); ++i) {
      node_x_[i] += dt * node_v_[i];
      drift = std::max(drift, (node_x_[i] - node_x_binned_[i]).cwiseAbs().maxCoeff());
    }
    node_drift_ = drift;
    if (last)
      hot_quads_behind_ = true;
    else
      refresh_hot_quads();
  }
  const auto t4 = Clock::now();
  timers_.de += seconds(t0, t1) + seconds(t2, t3);
  timers_.coupling += seconds(t1, t2) + seconds(t3, t4);
}

void CoupledSolver::step() {
  FEDEM_VERIFY(initialized_, "CoupledSolver::initialize() must be called before stepping");
  if (!has_fe()) {
    const auto t0 = Clock::now();
    de_.step();
    timers_.de += seconds(t0, Clock::now());
    return;
  }
  auto t0 = Clock::now();
  choose_steps();
  impulse_.clear();
  timers_.coupling += seconds(t0, Clock::now());
  for (int j = 0; j < n_; ++j) de_substep(j + 1 == n_);

  t0 = Clock::now();
  // The FE step: averaged interface force; the stiffness of this step's contacts in its bound.
  contact_node_stiffness(facets_, contacts_.records(), node_stiffness_);
  fe_->clear_node_stiffness();
  for (Index i = 0; i < fe_->node_count(); ++i)
    if (node_stiffness_[static_cast<std::size_t>(i)] > 0.0)
      fe_->add_node_stiffness(i, node_stiffness_[static_cast<std::size_t>(i)]);
  impulse_.average(interface_force_);
  fe_->external_forces() = interface_force_;
  const auto t1 = Clock::now();
  fe_->step();
  const auto t2 = Clock::now();
  if (load_fe_state() || hot_quads_behind_) refresh_hot_quads();
  hot_quads_behind_ = false;
  const auto t3 = Clock::now();
  timers_.coupling += seconds(t0, t1) + seconds(t2, t3);
  timers_.fe += seconds(t1, t2);
}

void CoupledSolver::run(long fe_steps) {
  for (long k = 0; k < fe_steps; ++k) step();
}

CoupledConvergence CoupledSolver::run_to_convergence(double de_tolerance, double fe_tolerance, long max_fe_steps) {
  CoupledConvergence c = convergence(de_tolerance, fe_tolerance);
  for (long k = 0; k < max_fe_steps; ++k) {
    step();
    c = convergence(de_tolerance, fe_tolerance);
    if (c.converged) break;
  }
  return c;
}

double CoupledSolver::unbalanced_force_ratio() const {
  const de::ParticleSet& p = de_.particles();
  const Vec3 g = de_.settings().gravity;
  struct Acc {
    double sum = 0.0;
    long count = 0;
    Acc& operator+=(const Acc& o) {
      sum += o.sum;
      count += o.count;
      return *this;
    }
  };
  const Acc body = deterministic_sum<Acc>(p.size(), Acc{}, [&](std::ptrdiff_t i) {
    const auto k = static_cast<std::size_t>(i);
    if (p.flags[k] & de::kFixed) return Acc{};
    return Acc{(p.force[k] + p.mass[k] * g).norm(), 1};
  });
  auto list_term = [](const de::ContactList& l) {
    return [&l](std::ptrdiff_t c) {
      const auto k = static_cast<std::size_t>(c);
      return l.normal_stiffness[k] > 0.0 ? Acc{l.force[k].norm(), 1} : Acc{};
    };
  };
  Acc contact = deterministic_sum<Acc>(de_.pair_contacts().size(), Acc{}, list_term(de_.pair_contacts()));
  contact += deterministic_sum<Acc>(de_.wall_contacts().size(), Acc{}, list_term(de_.wall_contacts()));
  const auto records = contacts_.records();
  contact += deterministic_sum<Acc>(static_cast<std::ptrdiff_t>(records.size()), Acc{}, [&](std::ptrdiff_t c) {
    return Acc{records[static_cast<std::size_t>(c)].force.norm(), 1};
  });
  if (body.count == 0 || body.sum == 0.0) return 0.0;
  // Free particles with a resultant but nothing touching (falling): not in equilibrium.
  if (contact.count == 0 || contact.sum == 0.0) return std::numeric_limits<double>::infinity();
  return (body.sum / static_cast<double>(body.count)) / (contact.sum / static_cast<double>(contact.count));
}

CoupledConvergence CoupledSolver::convergence(double de_tolerance, double fe_tolerance) const {
  CoupledConvergence c;
  c.de_unbalanced_ratio = unbalanced_force_ratio();
  c.fe_residual_ratio = has_fe() ? fe_->residual_ratio() : 0.0;
  const bool settled_fe = !has_fe() || !fe_->any_constraint_moving();
  c.converged = c.de_unbalanced_ratio <= de_tolerance && c.fe_residual_ratio <= fe_tolerance && settled_fe;
  return c;
}

ResistanceSplit CoupledSolver::resistance(const Vec3& pull_direction, double alignment) const {
  return split_resistance(facets_, contacts_.records(), pull_direction, alignment);
}

}  // namespace fedem::coupling
