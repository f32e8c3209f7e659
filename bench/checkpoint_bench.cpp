// SPDX-License-Identifier: Apache-2.0
// Sample runs:  checkpoint_bench                        (Simulation 1, checkpoints at 3 steps)
//               checkpoint_bench --scenario examples/sim1.textproto --steps 1,400,784 --threads 2
//
// Description: prints the size of a checkpoint and the time to write it
// (through run(), fsyncs included) and to resume from it, one JSON record a
// line. It measures; it checks nothing.
//
// 1. A run is cancelled after step N with checkpoints on: the checkpoint is
//    written on cancellation, between the observer's last on_progress and its
//    on_checkpoint, which gives the write time.
// 2. A run resumed from that checkpoint and stopped before its first step,
//    against one that is not resumed, gives the resume time (read, verify,
//    restore, snapshots rewritten).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stop_token>
#include <string>
#include <vector>

#include "io/scenario_file.hpp"
#include "model/validate.hpp"
#include "run/run.hpp"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

class CancelAfter : public ldem::RunObserver {
 public:
  CancelAfter(std::stop_source& stop, std::uint64_t step) : stop_(stop), step_(step) {}
  void on_progress(const ldem::Progress& p) override {
    if (p.step >= step_ && !stop_.stop_requested()) {
      stop_.request_stop();
      requested_ = Clock::now();
    }
  }
  void on_checkpoint(std::uint64_t, double, const fs::path&) override {
    write_seconds = seconds_since(requested_);
  }
  double write_seconds = 0;

 private:
  std::stop_source& stop_;
  std::uint64_t step_;
  Clock::time_point requested_;
};

/// Seconds of one run() stopped before its first step.
double once(const ldem::Model& model, const fs::path& output, const fs::path& from, int threads) {
  std::stop_source stop;
  stop.request_stop();
  ldem::RunObserver quiet;
  ldem::RunRequest r;
  r.model = &model;
  r.output = output;
  r.threads = threads;
  r.resume_from = from;
  const auto start = Clock::now();
  const auto out = ldem::run(r, quiet, stop.get_token());
  if (out.status().code() != ldem::StatusCode::kCancelled) {
    std::fprintf(stderr, "checkpoint_bench: %s\n", out.status().to_string().c_str());
  }
  return seconds_since(start);
}

/// Seconds of a run() stopped before its first step, resumed from `from` or
/// not: the least of 3, as the machine may be busy.
double stopped_run_seconds(const ldem::Model& model, const fs::path& output, const fs::path& from,
                           int threads) {
  double best = once(model, output, from, threads);
  for (int i = 0; i < 2; ++i) best = std::min(best, once(model, output, from, threads));
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Checkpoint size, write and resume time (prints figures, checks nothing)"};
  std::string scenario_path = std::string(LDEM_SOURCE_DIR) + "/examples/sim1.textproto";
  std::string steps_list = "1,400,784";
  int threads = 2;
  std::string directory = fs::temp_directory_path() / "ldem_checkpoint_bench";
  app.add_option("--scenario", scenario_path, "scenario file");
  app.add_option("--steps", steps_list, "comma-separated steps after which to checkpoint");
  app.add_option("--threads", threads, "OpenMP threads");
  app.add_option("--dir", directory, "where the checkpoint and result files go");
  CLI11_PARSE(app, argc, argv);

  auto scenario = ldem::load_scenario(scenario_path);
  if (!scenario.ok()) {
    std::fprintf(stderr, "%s\n", scenario.status().to_string().c_str());
    return 1;
  }
  auto model = ldem::validate(scenario.value());
  if (!model.ok()) {
    std::fprintf(stderr, "%s\n", model.status().to_string().c_str());
    return 1;
  }
  const auto prepared = ldem::prepare(model.value());  // for the step count
  if (!prepared.ok()) {
    std::fprintf(stderr, "%s\n", prepared.status().to_string().c_str());
    return 1;
  }
  fs::create_directories(directory);
  const fs::path checkpoint = fs::path(directory) / "bench.ckpt";
  const fs::path output = fs::path(directory) / "bench.h5";

  std::vector<std::uint64_t> steps;
  std::stringstream list(steps_list);
  for (std::string item; std::getline(list, item, ',');) steps.push_back(std::stoull(item));

  const double baseline = stopped_run_seconds(model.value(), output, {}, threads);
  for (std::uint64_t step : steps) {
    std::stop_source stop;
    CancelAfter observer(stop, step);
    ldem::RunRequest r;
    r.model = &model.value();
    r.output = output;
    r.threads = threads;
    r.progress_interval_seconds = 0;
    r.checkpoint = {checkpoint, 3600};
    const auto out = ldem::run(r, observer, stop.get_token());
    if (out.status().code() != ldem::StatusCode::kCancelled || observer.write_seconds == 0) {
      std::fprintf(stderr, "checkpoint_bench: no checkpoint at step %llu: %s\n",
                   static_cast<unsigned long long>(step), out.status().to_string().c_str());
      return 1;
    }
    const double resumed = stopped_run_seconds(model.value(), output, checkpoint, threads);
    std::printf(
        "{\"scenario\": \"%s\", \"step\": %llu, \"steps\": %llu, \"nodes\": %llu, "
        "\"checkpoint_bytes\": %llu, \"write_seconds\": %.4f, \"resume_seconds\": %.4f, "
        "\"threads\": %d}\n",
        model->name.c_str(), static_cast<unsigned long long>(step),
        static_cast<unsigned long long>(prepared->time_step.steps),
        static_cast<unsigned long long>(model->report.nodes),
        static_cast<unsigned long long>(fs::file_size(checkpoint)), observer.write_seconds,
        resumed - baseline, threads);
  }
  fs::remove_all(directory);
  return 0;
}
