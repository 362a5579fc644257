#include "api/simulation.hpp"

#include <algorithm>

#include <omp.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <fstream>

#include "contact/rigid_wall_contact.hpp"
#include "coupling/sph_coupling.hpp"
#include "base/archive.hpp"
#include "fem/element_forces.hpp"
#include "io/durable_file.hpp"
#include "io/result_file.hpp"
#include "scene/history_sampler.hpp"
#include "scene/model.hpp"
#include "solver/solver.hpp"

namespace crater {

namespace {

// /summary figures of each body's mass, whole model: `<role>_mass` as meshed
// and run, `<role>_mass_at_material_density` at the density the material was
// written with (the two differ when Body.mass scaled the density), and
// `<role>_density` as run. The rigid-wall body is the "projectile".
void add_body_masses(const Model& model, ResultSummary& s) {
  const double factor = model.domain.symmetry.factor();
  for (std::size_t b = 0; b < model.domain.bodies.size() && b < model.density.size(); ++b) {
    const std::string role = static_cast<int>(b) == model.projectile_body ? "projectile" : "target_body";
    const double mass = factor * model.domain.bodies[b].initial_mass;
    s.numbers.emplace_back(role + "_mass", mass);
    s.numbers.emplace_back(role + "_mass_at_material_density", mass * model.written_density[b] / model.density[b]);
    s.numbers.emplace_back(role + "_density", model.density[b]);
  }
}
// Stop rules, as fractions of the impact speed: a rigid-wall body whose
// centre moves slower than this is at rest; a projectile below the larger
// one has stopped (its nose still rings at a few m/s in the crushed layer).
constexpr double kBodyAtRestFraction = 1e-3;
constexpr double kProjectileAtRestFraction = 5e-3;
}  // namespace

std::string_view to_string(RunStatus status) {
  switch (status) {
    case RunStatus::completed: return "completed";
    case RunStatus::cancelled: return "cancelled";
    case RunStatus::failed: return "failed";
    case RunStatus::suspended: return "suspended";
  }
  return "failed";
}

struct Simulation::Impl {
  v1::JobSpec spec;
  std::unique_ptr<Model> model;
  std::unique_ptr<Solver> solver;
  std::unique_ptr<HistorySampler> sampler;
  std::atomic<bool> cancel_requested{false};
  std::atomic<bool> suspend_requested{false};
  int threads = 1;
  RunObserver* observer = nullptr;
  std::chrono::steady_clock::time_point start;
  // What a checkpoint carries of the run itself.
  struct Progress {
    bool started = false, finished = false, contact_started = false;
    double max_depth = 0.0, next_sample = 0.0, next_field = 0.0;
    double wall_before = 0.0;  // s, of the run before the last restore
    double time_output = 0.0;
    int snapshots = 0;  // field snapshots written (or staged) so far
  } progress;
  std::vector<HistoryRow> history;
  RunResult result;

  const ParticleArrays* particles() const {
    return model->packages.sph ? &model->packages.sph->system().particles() : nullptr;
  }
  double elapsed() const {
    return progress.wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  FieldSnapshot snapshot() const { return take_snapshot(model->domain, particles(), solver->time()); }
  void begin();
  HistoryRow record();
  bool advance();
  void finish(RunStatus status, std::string end_reason, std::string message = {});
  void persist(Archive& archive);
  void write_fields(ResultFile& file);
  void write_checkpoint(const std::filesystem::path& path);
  // Checkpoints when due or asked to suspend; true if the run is to stop.
  bool checkpoint_if_due(const CheckpointPolicy& policy, std::chrono::steady_clock::time_point& last);
  // Where an energy blow-up sits: the element holding the most internal +
  // hourglass energy, with its part and both values.
  std::string largest_energy_element() const {
    const ElementArrays& el = model->domain.elements;
    std::size_t worst = 0;
    for (std::size_t e = 1; e < el.size(); ++e)
      if (el.internal_energy[e] + el.hourglass_energy[e] > el.internal_energy[worst] + el.hourglass_energy[worst]) worst = e;
    std::size_t part = 0;
    for (std::size_t p = 0; p < model->domain.parts.size(); ++p)
      if (worst >= model->domain.parts[p].first_element && worst < model->domain.parts[p].last_element) part = p;
    return "most energy in element " + std::to_string(worst) + " (part " + std::to_string(part) + "): internal " +
           std::to_string(el.internal_energy[worst]) + " J, hourglass " + std::to_string(el.hourglass_energy[worst]) + " J";
  }
  // A scene's stop rule, checked at history samples.
  std::string stop_reason(const HistoryRow& row);
  ResultSummary summary(double wall_time) const;
};

std::string Simulation::Impl::stop_reason(const HistoryRow& row) {
  const double v = row[history_index("projectile_velocity")];
  if (model->scene == SceneKind::rigid_wall) {
    const std::size_t touching = model->packages.wall->nodes_in_contact(model->domain);
    if (touching > 0) progress.contact_started = true;
    if (progress.contact_started && v < 0.0 && touching == 0) return "rebounded";
    if (progress.contact_started && std::abs(v) < kBodyAtRestFraction * model->impact_velocity) return "at_rest";
    return {};
  }
  // Penetration: the projectile at rest, moving back out, or through.
  const double depth = row[history_index("penetration_depth")];
  if (depth > 0.0) progress.contact_started = true;
  if (!progress.contact_started) return {};
  if (v < 0.0) return "projectile_rebounding";
  if (v < kProjectileAtRestFraction * model->impact_velocity) return "projectile_at_rest";
  const Body& projectile = model->domain.bodies[model->projectile_body];
  double top = -1e300;
  for (std::size_t n = projectile.first_node; n < projectile.last_node; ++n)
    if (model->domain.nodes.active[n]) top = std::max(top, model->domain.nodes.z[n]);
  if (top < -model->target_depth) return "perforation";
  return {};
}

ResultSummary Simulation::Impl::summary(double wall_time) const {
  ResultSummary s;
  const double element_cycles = static_cast<double>(model->packages.elements->element_cycles());
  const double velocity = sampler->projectile_velocity();
  const SphSystem* sph = model->packages.sph ? &model->packages.sph->system() : nullptr;
  const double particle_steps = sph ? static_cast<double>(sph->particle_steps()) : 0.0;
  auto phase = [&](std::string_view name) {
    double seconds = 0.0;
    for (const PhaseTime& t : solver->timers())
      if (t.name == name) seconds += t.seconds;
    return seconds;
  };
  // The node integration counts with the elements: it is their half of the cycle.
  const double time_elements = phase("elements") + phase("nodes");
  const double time_sph = phase("sph_neighbours") + phase("sph_forces");
  s.numbers = {{"penetration_depth", sampler->penetration_depth()},
               {"max_penetration_depth", progress.max_depth},
               {"residual_velocity", velocity},
               {"cycles", static_cast<double>(solver->cycle())},
               {"element_cycles", element_cycles},
               {"particle_steps", particle_steps},
               {"wall_time", wall_time},
               {"threads", static_cast<double>(threads)},
               // Whole problem, like every extensive output (DESIGN §2).
               {"eroded_by_damage", model->domain.symmetry.factor() * static_cast<double>(model->domain.erosion.eroded_by_damage)},
               {"eroded_by_distortion",
                model->domain.symmetry.factor() * static_cast<double>(model->domain.erosion.eroded_by_distortion)},
               // Selectively reduced elements that fell back to one point (0 for the one-point element).
               {"one_point_fallbacks",
                model->domain.symmetry.factor() *
                    static_cast<double>(std::count(model->domain.elements.points.one_point.begin(),
                                                   model->domain.elements.points.one_point.end(), 1))},
               // Elements subcycled at the end (whole problem) and their ticks (fem/subcycling).
               {"subcycled_elements", model->domain.symmetry.factor() *
                                          static_cast<double>(model->packages.elements->subcycling().element_count())},
               {"subcycle_ticks", static_cast<double>(model->packages.elements->subcycling().ticks())},
               {"time_elements", time_elements},
               {"time_contact", phase("contact")},
               {"time_sph_neighbours", phase("sph_neighbours")},
               {"time_sph_forces", phase("sph_forces")},
               {"time_erosion", phase("erosion")},
               {"time_budget", phase("budget")},
               {"time_output", progress.time_output},
               {"grind_time_element", element_cycles > 0 ? 1e6 * time_elements / element_cycles : 0.0},
               {"grind_time_particle", particle_steps > 0 ? 1e6 * time_sph / particle_steps : 0.0},
               {"elements", static_cast<double>(model->domain.elements.size())},
               {"nodes", static_cast<double>(model->domain.nodes.size())}};
  s.texts = {{"end_reason", result.end_reason}};
  add_body_masses(*model, s);
  return s;
}

Simulation::Simulation(const v1::JobSpec& spec, int threads) : impl_(std::make_unique<Impl>()) {
  impl_->spec = resolve_spec(spec);
  impl_->threads = threads > 0 ? threads : impl_->spec.numerics().threads();
  impl_->model = build_model(impl_->spec);
  impl_->solver = make_solver(*impl_->model);
  impl_->sampler = std::make_unique<HistorySampler>(*impl_->model);
}

Simulation::~Simulation() = default;

const v1::JobSpec& Simulation::spec() const { return impl_->spec; }
std::size_t Simulation::element_count() const { return impl_->model->domain.elements.size(); }
std::size_t Simulation::node_count() const { return impl_->model->domain.nodes.size(); }
void Simulation::cancel() { impl_->cancel_requested.store(true); }
void Simulation::suspend() { impl_->suspend_requested.store(true); }
HistoryRow Simulation::sample() const { return impl_->sampler->sample(*impl_->solver, impl_->elapsed()); }

void Simulation::Impl::begin() {
  if (progress.started) return;
  omp_set_num_threads(threads);
  start = std::chrono::steady_clock::now();
  history.reserve(static_cast<std::size_t>(model->end_time / model->history_interval) + 3);
  solver->initialize();
  progress.started = true;
  record();
  progress.next_sample = model->history_interval;
  progress.next_field = model->field_interval > 0 ? 0.0 : model->end_time * 2.0;
  result.status = RunStatus::completed;
}

HistoryRow Simulation::Impl::record() {
  const double output_start = omp_get_wtime();
  history.push_back(sampler->sample(*solver, elapsed()));
  progress.max_depth = std::max(progress.max_depth, history.back()[history_index("penetration_depth")]);
  if (observer) observer->on_sample(history.back());
  progress.time_output += omp_get_wtime() - output_start;
  return history.back();
}

void Simulation::Impl::finish(RunStatus status, std::string end_reason, std::string message) {
  result.status = status;
  result.end_reason = std::move(end_reason);
  result.message = std::move(message);
  // The last state is always a row.
  if (history.back()[history_index("cycle")] != static_cast<double>(solver->cycle())) record();
  result.history_rows = history.size();
  progress.finished = true;
}

bool Simulation::Impl::advance() {
  if (progress.finished) return false;
  begin();
  Solver& s = *solver;
  if (!std::isfinite(s.dt())) {
    // Nothing left to integrate (every element eroded, no particle).
    finish(RunStatus::completed, "everything_eroded");
    return false;
  }
  const StepFailure failure = s.step();
  if (failure.failed) {
    finish(RunStatus::failed, "failed", failure.message);
    return false;
  }
  const bool at_end = s.time() >= model->end_time;
  if (s.time() < progress.next_sample && !at_end) return true;
  while (progress.next_sample <= s.time()) progress.next_sample += model->history_interval;
  const HistoryRow row = record();
  const double error = row[history_index("energy_error")];
  if (!std::isfinite(error) || std::abs(error) > model->energy_error_limit) {
    finish(RunStatus::failed, "failed",
           "energy balance error " + std::to_string(error) + " above the limit " +
               std::to_string(model->energy_error_limit) + " at cycle " + std::to_string(s.cycle()) +
               ", t = " + std::to_string(s.time()) + " s; " + largest_energy_element());
    return false;
  }
  if (cancel_requested.load()) {
    finish(RunStatus::cancelled, "cancelled", "cancelled at t = " + std::to_string(s.time()) + " s");
    return false;
  }
  if (at_end) {
    finish(RunStatus::completed, "end_time");
    return false;
  }
  const std::string reason = stop_reason(row);
  if (!reason.empty()) {
    finish(RunStatus::completed, reason);
    return false;
  }
  return true;
}

namespace {
// The version of the layout every package's persist() writes: raised with
// any change to it, so an older checkpoint is refused by name.
// 5: Gauss-point state; 6: the resolved spec echoes numerics.nonlocal_damage_length;
// 7: the penetration contact keeps its interior target nodes; 8: only active
// SPH entries have lists, and each entry's bound-force row is kept.
constexpr char kCheckpointMagic[] = "crater-checkpoint-8";
}

void Simulation::Impl::persist(Archive& a) {
  std::string magic = kCheckpointMagic, spec_text = spec_to_json(spec);
  const std::string expected_spec = spec_text;
  a(magic, spec_text);
  if (magic != kCheckpointMagic) throw std::runtime_error("not a crater checkpoint (or of another version)");
  if (spec_text != expected_spec) throw std::runtime_error("the checkpoint is of another job spec");
  solver->persist(a);
  double initial_energy = sampler->initial_energy();
  a(initial_energy);
  sampler->restore_initial_energy(initial_energy);
  a(progress, history, result.status, result.message, result.end_reason, result.history_rows);
}

void Simulation::Impl::write_fields(ResultFile& file) {
  file.write_fields(snapshot());
  ++progress.snapshots;
}

bool Simulation::Impl::checkpoint_if_due(const CheckpointPolicy& policy,
                                         std::chrono::steady_clock::time_point& last) {
  const bool suspending = suspend_requested.load();
  const auto now = std::chrono::steady_clock::now();
  if (!suspending && std::chrono::duration<double>(now - last).count() < policy.interval) return false;
  write_checkpoint(policy.checkpoint_file());
  last = std::chrono::steady_clock::now();
  if (observer) {
    std::error_code ignored;
    observer->on_checkpoint(solver->time(), std::chrono::duration<double>(last - now).count(),
                            std::filesystem::file_size(policy.checkpoint_file(), ignored));
  }
  if (!suspending) return false;
  result.status = RunStatus::suspended;
  result.end_reason = "suspended";
  result.message = "suspended at t = " + std::to_string(solver->time()) + " s with a checkpoint";
  return true;
}

RunResult Simulation::run(const std::filesystem::path& result_path, RunObserver* observer,
                          const CheckpointPolicy* checkpoints) {
  Impl& s = *impl_;
  s.observer = observer;
  try {
    std::unique_ptr<ResultFile> file =
        checkpoints ? std::make_unique<ResultFile>(result_path, checkpoints->directory / "fields", s.progress.snapshots)
                    : std::make_unique<ResultFile>(result_path);
    s.begin();
    auto last_checkpoint = std::chrono::steady_clock::now();
    while (!s.progress.finished) {
      if (s.solver->time() >= s.progress.next_field) {
        s.write_fields(*file);
        s.progress.next_field += s.model->field_interval;
      }
      if (!checkpoints && s.suspend_requested.load()) s.cancel_requested.store(true);
      if (!s.advance()) break;
      if (checkpoints && s.checkpoint_if_due(*checkpoints, last_checkpoint)) {
        s.observer = nullptr;
        return s.result;
      }
    }
    s.write_fields(*file);
    ResultAttributes attributes{spec_to_json(s.spec), std::string(to_string(s.result.status)), s.result.message,
                                s.model->domain.symmetry.factor()};
    file->commit(attributes, s.history, s.summary(s.elapsed()));
    if (checkpoints) {
      std::error_code ignored;
      std::filesystem::remove_all(checkpoints->directory, ignored);
    }
  } catch (const std::exception& error) {
    s.result.status = RunStatus::failed;
    s.result.end_reason = "failed";
    s.result.message = std::string("run aborted: ") + error.what();
  }
  s.observer = nullptr;
  return s.result;
}

bool Simulation::step() { return impl_->advance(); }
double Simulation::time() const { return impl_->solver->time(); }
long Simulation::cycle() const { return impl_->solver->cycle(); }
bool Simulation::finished() const { return impl_->progress.finished; }
const RunResult& Simulation::result() const { return impl_->result; }
const std::vector<HistoryRow>& Simulation::history() const { return impl_->history; }
FieldSnapshot Simulation::snapshot() const { return impl_->snapshot(); }

void Simulation::checkpoint(const std::filesystem::path& path) const { impl_->write_checkpoint(path); }

void Simulation::Impl::write_checkpoint(const std::filesystem::path& path) {
  std::filesystem::path temporary = path;
  temporary += ".tmp";
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write checkpoint " + temporary.string());
    Archive archive(out);
    const double wall_before = progress.wall_before;
    progress.wall_before = elapsed();  // the wall time so far travels with the checkpoint
    persist(archive);
    progress.wall_before = wall_before;
    out.flush();
    if (!out) throw std::runtime_error("cannot write checkpoint " + temporary.string());
  }
  durable_rename(temporary, path);
}

void Simulation::restore(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read checkpoint " + path.string());
  Impl& s = *impl_;
  s.begin();  // wires the packages to the domain; everything is then overwritten
  s.history.clear();
  Archive archive(in);
  s.persist(archive);
  s.start = std::chrono::steady_clock::now();
}

}  // namespace crater

#include "api/white_box.hpp"

namespace crater {

Model& model_of(Simulation& simulation) { return *simulation.impl_->model; }

}  // namespace crater
