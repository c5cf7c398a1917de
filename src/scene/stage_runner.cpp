#include "fedem/scene/stage_runner.hpp"

#include <cmath>

namespace fedem::scene {

StageRunner::StageRunner(Scene& scene, Recorder& recorder, RunnerState state)
    : scene_(scene), recorder_(recorder), state_(std::move(state)) {}

bool StageRunner::all_converged() const {
  for (const StageResult& r : state_.results)
    if (!r.converged) return false;
  return true;
}

bool StageRunner::clamp_force_steady(const StageSpec& s) {
  if (!(s.tolerances.clamp_force_drift > 0.0) || !scene_.has_clamp()) return false;
  if (scene_.fe().any_constraint_moving()) {  // a window starts once the clamp (and all else) holds
    state_.drift_start_steps = -1;
    return false;
  }
  const double f = scene_.clamp_force();
  if (state_.drift_start_steps >= 0 && state_.stage_steps - state_.drift_start_steps < s.tolerances.clamp_force_window)
    return false;
  // A window has closed (or none was open): compare, then start the next one here.
  const bool closed = state_.drift_start_steps >= 0;
  const bool steady = closed && std::abs(f) > 0.0 &&
                      std::abs(f - state_.drift_start_force) <= s.tolerances.clamp_force_drift * std::abs(f);
  state_.drift_start_steps = state_.stage_steps;
  state_.drift_start_force = f;
  return steady;
}

bool StageRunner::converged(const StageSpec& s, bool clamp_force_steady) const {
  if (scene_.target_pending()) return false;
  if (scene_.has_de()) {
    // Nothing touches yet (a sample still falling): nothing is balanced.
    if (scene_.touching_contacts() == 0 || !(scene_.unbalanced_force_ratio() < s.tolerances.unbalanced_force))
      return false;
    if (!(scene_.servo_error() < s.tolerances.servo_stress)) return false;
  }
  if (scene_.has_fe()) {
    const fe::RelaxationSolver& fe = scene_.fe();
    if (fe.any_constraint_moving() || !(fe.residual_ratio() <= s.tolerances.fe_residual || clamp_force_steady))
      return false;
  }
  return true;
}

void StageRunner::record() {
  scene_.measure(state_.stage, row_);
  recorder_.record(row_);
  ++state_.records;
  state_.steps_since_record = 0;
}

void StageRunner::finish_stage(const StageSpec& s, bool ok, const char* reason,
                               const std::function<void(const Progress&)>& progress) {
  record();
  StageResult r;
  r.name = s.name;
  r.converged = ok;
  r.steps = state_.stage_steps;
  r.end_time = scene_.time();
  r.unbalanced_force = scene_.unbalanced_force_ratio();
  r.fe_residual = scene_.has_fe() ? scene_.fe().residual_ratio() : 0.0;
  r.servo_error = scene_.servo_error();
  r.reason = reason;
  const CaseDescription& c = scene_.description();
  recorder_.stage_end(state_.stage, r, scene_, s.snapshot && c.outputs.snapshots);
  state_.results.push_back(r);
  if (progress) {
    Progress p;
    p.stage = state_.stage;
    p.stage_count = static_cast<int>(c.stages.size());
    p.spec = &s;
    p.stage_steps = r.steps;
    p.time = r.end_time;
    p.unbalanced_force = r.unbalanced_force;
    p.fe_residual = r.fe_residual;
    p.servo_error = r.servo_error;
    p.finished = &state_.results.back();
    progress(p);
  }
  ++state_.stage;
  state_.stage_started = false;
  state_.stage_steps = 0;
}

StageRunner::Outcome StageRunner::run(const std::atomic<bool>* stop, const std::function<void(const Progress&)>& progress,
                                      long stop_at_step) {
  const CaseDescription& c = scene_.description();
  const int n = static_cast<int>(c.stages.size());
  while (state_.stage < n) {
    const StageSpec& s = c.stages[static_cast<std::size_t>(state_.stage)];
    // Between two stages: a footing settled past footing.max_settlement has failed; the run ends
    // (kFinished with stages left: state().results holds fewer than the case's stages).
    if (!state_.stage_started && state_.stage > 0 && c.footing &&
        scene_.footing_settlement() > c.footing->max_settlement)
      return Outcome::kFinished;
    if (!state_.stage_started) {
      scene_.start_stage(s);
      state_.stage_started = true;
      state_.stage_steps = 0;
      state_.stage_start_time = scene_.time();
      state_.drift_start_steps = -1;
    }
    for (;;) {
      if (stop && stop->load(std::memory_order_relaxed)) return Outcome::kInterrupted;
      if (stop_at_step >= 0 && scene_.steps() >= stop_at_step) return Outcome::kInterrupted;
      if (s.duration > 0.0 && scene_.time() - state_.stage_start_time >= s.duration) {
        finish_stage(s, true, "duration reached", progress);
        break;
      }
      if (state_.stage_steps >= s.limits.max_steps) {
        finish_stage(s, false, "step limit", progress);
        break;
      }
      if (s.limits.max_time > 0.0 && scene_.time() - state_.stage_start_time >= s.limits.max_time) {
        finish_stage(s, false, "time limit", progress);
        break;
      }
      // A coupled scene step is one FE step of n DE steps: counters advance by n, and a record
      // or check is due when its interval has been crossed.
      const long taken = scene_.step();
      state_.stage_steps += taken;
      state_.steps_since_record += taken;
      if (state_.steps_since_record >= c.outputs.every_steps) record();
      if (state_.stage_steps / s.check_every != (state_.stage_steps - taken) / s.check_every) {
        const bool steady = clamp_force_steady(s);  // rolls the drift window even while not converged
        const bool ok = s.duration <= 0.0 && converged(s, steady);  // a timed stage ends on its duration only
        if (progress && !ok) {
          Progress p;
          p.stage = state_.stage;
          p.stage_count = n;
          p.spec = &s;
          p.stage_steps = state_.stage_steps;
          p.time = scene_.time();
          p.unbalanced_force = scene_.unbalanced_force_ratio();
          p.fe_residual = scene_.has_fe() ? scene_.fe().residual_ratio() : 0.0;
          p.servo_error = scene_.servo_error();
          progress(p);
        }
        if (ok) {
          // Say when the FE side was taken as converged on the steady clamp force alone.
          const bool by_drift = steady && scene_.has_fe() && !(scene_.fe().residual_ratio() <= s.tolerances.fe_residual);
          finish_stage(s, true, by_drift ? "converged (clamp force steady)" : "converged", progress);
          break;
        }
      }
    }
  }
  return Outcome::kFinished;
}

}  // namespace fedem::scene
