// SPDX-License-Identifier: Apache-2.0
#include "run/run.hpp"

#include <omp.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <memory>
#include <optional>
#include <utility>

#include "analysis/derive_products.hpp"
#include "io/result_writer.hpp"
#include "io/xdmf_sidecar.hpp"
#include "recorders/damage_record.hpp"
#include "recorders/energy_recorder.hpp"
#include "recorders/probe_recorder.hpp"
#include "recorders/snapshot_recorder.hpp"
#include "run/run_checkpoint.hpp"
#include "solver/simulation.hpp"

namespace ldem {

Result<RunOutcome> run(const RunRequest& request, RunObserver& observer, std::stop_token stop) {
  if (request.threads > 0) omp_set_num_threads(request.threads);
  Result<Prepared> prepared = prepare(*request.model);
  if (!prepared.ok()) return prepared.status();
  return run(request, std::move(prepared).value(), observer, stop);
}

Result<RunOutcome> run(const RunRequest& request, Prepared prepared, RunObserver& observer,
                       std::stop_token stop) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  auto logger = spdlog::get("ldem.core");
  if (!logger) logger = spdlog::default_logger();
  // The result file and the checkpoints record the time step with the report.
  Model model = *request.model;
  model.report = prepared_report(model, prepared);
  for (const std::string& w : model.report.warnings) observer.on_warning(w);

  auto created = Simulation::create(model, std::move(prepared), {request.threads});
  if (!created.ok()) return created.status();
  Simulation& sim = *created.value();
  const std::uint64_t steps = sim.time_step().steps;

  std::unique_ptr<ResultWriter> writer;
  if (!request.output.empty()) {
    auto w = ResultWriter::create(request.output, model, sim.lattice());
    if (!w.ok()) return w.status();
    writer = std::move(w).value();
  }

  EnergyRecorder energy(
      model.outputs.energy_interval, [&observer](const EnergySeries& s, std::size_t i) {
        observer.on_energy({s.time[i], s.kinetic[i], s.elastic[i], s.damping[i], s.absorbed[i],
                            s.external_work[i], s.residual[i], s.fracture[i]});
      });
  ProbeRecorder probes(model, sim.lattice());
  SnapshotRecorder snapshots(
      model.outputs.snapshot_times, sim.dt(), steps,
      [&writer](const Snapshot& s) { return writer ? writer->write_snapshot(s) : Status{}; });
  Recorder* recorders[] = {&energy, &probes, &snapshots};
  RunCheckpoints checkpointer(request.checkpoint.path);
  std::uint64_t first_step = 0;
  if (!request.resume_from.empty()) {
    Status s = checkpointer.resume(request.resume_from, sim, recorders, writer.get());
    if (!s.ok()) return s;
    first_step = sim.step_index();
    logger->info("run {}: resumed from {} at step {}", model.name, request.resume_from.string(),
                 first_step);
  }
  const bool checkpoints =
      !request.checkpoint.path.empty() && request.checkpoint.interval_seconds > 0;
  std::optional<std::uint64_t> checkpointed_step;
  auto save_checkpoint = [&]() -> Status {
    if (checkpointed_step == sim.step_index()) return {};
    const auto begin = Clock::now();
    const Recorder* const saved[] = {&energy, &probes, &snapshots};
    Result<std::uint64_t> bytes = checkpointer.save(sim, saved, writer.get());
    if (!bytes.ok()) return bytes.status();
    logger->info("run {}: checkpoint at step {}: {:.1f} MB in {:.3f} s", model.name,
                 sim.step_index(), double(bytes.value()) / 1e6,
                 std::chrono::duration<double>(Clock::now() - begin).count());
    checkpointed_step = sim.step_index();
    observer.on_checkpoint(sim.step_index(), sim.time(), request.checkpoint.path);
    return {};
  };

  logger->info("run {}: {} nodes, {} bars, dt = {:.4g} s, {} steps, {} threads", model.name,
               model.report.nodes, model.report.bars, sim.dt(), steps, omp_get_max_threads());
  const auto loop_start = Clock::now();
  auto last_progress = loop_start;
  auto last_checkpoint = loop_start;
  double kernel_seconds = 0;
  for (std::uint64_t n = first_step; n < steps; ++n) {
    if (stop.stop_requested()) {
      // A last checkpoint, so that a run stopped for a shutdown loses nothing.
      if (checkpoints) {
        Status s = save_checkpoint();
        if (!s.ok()) return s;
      }
      return Status(StatusCode::kCancelled, "run cancelled at step " + std::to_string(n));
    }
    for (Recorder* r : recorders) r->before_step(sim);
    const auto step_start = Clock::now();
    sim.compute_step();
    kernel_seconds += std::chrono::duration<double>(Clock::now() - step_start).count();
    for (Recorder* r : recorders) {
      Status s = r->after_step(sim, n + 1 == steps);
      if (!s.ok()) return s;
    }
    if ((n + 1) % Simulation::kStabilityCheckInterval == 0 || n + 1 == steps) {
      Status s = sim.check_stability();
      if (!s.ok()) return s;
    }
    sim.commit_step();
    const auto now = Clock::now();
    if (n + 1 == steps || std::chrono::duration<double>(now - last_progress).count() >=
                              request.progress_interval_seconds) {
      last_progress = now;
      const double wall = std::chrono::duration<double>(now - loop_start).count();
      Progress p;
      p.step = n + 1;
      p.total_steps = steps;
      p.time = sim.time();
      p.end_time = model.end_time;
      p.fraction = double(n + 1) / double(steps);
      p.steps_per_second = wall > 0 ? double(n + 1 - first_step) / wall : 0;
      p.bar_updates_per_second = p.steps_per_second * double(model.report.bars);
      p.eta_seconds = p.steps_per_second > 0 ? double(steps - n - 1) / p.steps_per_second : 0;
      observer.on_progress(p);
    }
    if (checkpoints && n + 1 < steps &&
        std::chrono::duration<double>(now - last_checkpoint).count() >=
            request.checkpoint.interval_seconds) {
      Status s = save_checkpoint();
      if (!s.ok()) return s;
      last_checkpoint = Clock::now();
    }
  }
  const double loop_seconds = std::chrono::duration<double>(Clock::now() - loop_start).count();

  RunOutcome out;
  out.info.dt = sim.dt();
  out.info.dt_limit = sim.time_step().limit;
  out.info.steps = steps;
  out.info.end_time = sim.time();
  out.info.threads = omp_get_max_threads();
  out.info.kernel_seconds = kernel_seconds;
  out.info.bar_updates_per_second =
      loop_seconds > 0 ? double(steps - first_step) * double(model.report.bars) / loop_seconds : 0;
  out.info.max_relative_residual = energy.max_relative_residual();
  out.info.geometry = model.geometry == Geometry::Nonlinear ? "nonlinear" : "linearised";
  out.records.energy = energy.take();
  out.records.probes = probes.take_probes();
  out.records.lines = probes.take_lines();
  out.records.damage = record_damage(sim);
  const DerivedProducts derived = derive_products(model, out.records);
  out.info.wall_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  if (writer) {
    Status s = writer->finish(out.info, out.records, derived);
    if (!s.ok()) return s;
    out.result_path = request.output;
    // The sidecar only describes the finished file: its failure is a warning.
    if (Status x = write_xdmf_sidecar(request.output); !x.ok()) {
      observer.on_warning(x.message());
    }
  }
  logger->info("run {}: done in {:.2f} s ({:.3g} bar updates/s), max energy residual {:.2e}",
               model.name, out.info.wall_seconds, out.info.bar_updates_per_second,
               out.info.max_relative_residual);
  return out;
}

}  // namespace ldem
