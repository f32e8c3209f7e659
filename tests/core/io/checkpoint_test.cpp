// SPDX-License-Identifier: Apache-2.0
// Checkpoints: a run interrupted and resumed writes a result file whose every
// dataset is bitwise equal to an uninterrupted run's; damaged, foreign or
// missing checkpoints are clear errors; the write is atomic.
#include "common/checkpoint_file.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <set>
#include <stop_token>
#include <string>
#include <vector>

#include "io/result_writer.hpp"
#include "io/scenario_file.hpp"
#include "lattice/lattice.hpp"
#include "model/validate.hpp"
#include "run/run.hpp"
#include "run/run_checkpoint.hpp"
#include "solver/prepare.hpp"
#include "support/hdf5_compare.hpp"

namespace ldem {
namespace {

namespace fs = std::filesystem;

// About 240 steps on 12 x 2 x 6 cells: damping, absorbing faces with their
// default layer, a prescribed source and a point force, probes every ~2 steps,
// a line, snapshots at t = 0, mid-run and the end.
constexpr const char* kScenario = R"pb(
  name: "checkpoint_small"
  domain {
    origin { x: 0 y: -0.5 z: 0 }
    cells_x: 12
    cells_y: 2
    cells_z: 6
    cell_size: 0.5
  }
  materials {
    name: "soil"
    young_modulus: 0.33e9
    poisson_ratio: 0.25
    density: 1750
    damping_ratio: 0.02
  }
  ground_material: "soil"
  damping { reference_frequency: 50 }
  boundaries {
    x_min: BOUNDARY_KIND_SYMMETRY
    x_max: BOUNDARY_KIND_ABSORBING
    y_min: BOUNDARY_KIND_SYMMETRY
    y_max: BOUNDARY_KIND_SYMMETRY
    z_min: BOUNDARY_KIND_ABSORBING
    z_max: BOUNDARY_KIND_FREE
  }
  excitations {
    name: "source"
    amplitude: 0.002
    time_function { sine_burst { frequency: 50 start_time: 0.0 end_time: 0.04 } }
    prescribed_displacement {
      point { x: 0.25 y: 0.25 z: 2.75 }
      axis: AXIS_Z
    }
  }
  excitations {
    name: "push"
    amplitude: 1e5
    time_function { sine_burst { frequency: 30 start_time: 0.01 end_time: 0.05 } }
    point_force {
      point { x: 3.0 y: 0 z: 3.0 }
      axis: AXIS_X
    }
  }
  time { end_time: 0.15 }
  outputs {
    energy_interval: 0.002
    probe_interval: 0.001
    probes {
      name: "A"
      point { x: 4.75 y: 0.25 z: 2.75 }
    }
    probes {
      name: "B"
      point { x: 2.0 y: 0 z: 1.0 }
    }
    lines {
      name: "surface"
      start { x: 0.5 y: 0 z: 3 }
      end { x: 5.5 y: 0 z: 3 }
      count: 11
    }
    snapshot_times: [ 0, 0.03, 0.06, 0.15 ]
  }
)pb";

// The attributes that may differ between an uninterrupted and a resumed run.
const std::set<std::string> kRunDependent = {"@created", "/run@wall_seconds", "/run@kernel_seconds",
                                             "/run@bar_updates_per_second"};

Model model_of(const std::string& text) {
  Result<v1::Scenario> scenario = parse_scenario(text, ScenarioFormat::TextProto, "test");
  EXPECT_TRUE(scenario.ok()) << scenario.status().to_string();
  Result<Model> model = validate(scenario.value());
  EXPECT_TRUE(model.ok()) << model.status().to_string();
  // The report with the time step, as the run records it.
  const Result<Prepared> prepared = prepare(model.value());
  EXPECT_TRUE(prepared.ok()) << prepared.status().to_string();
  model->report = prepared_report(model.value(), prepared.value());
  return std::move(model).value();
}

class Dir {
 public:
  Dir() {
    path_ = fs::temp_directory_path() /
            ("ldem_checkpoint_test_" + std::to_string(::getpid()) + "_" + std::to_string(next_++));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~Dir() { fs::remove_all(path_); }
  fs::path operator/(const std::string& name) const { return path_ / name; }

 private:
  static inline int next_ = 0;
  fs::path path_;
};

/// Records what the run tells; cancels it when step `cancel_at` is done
/// (told by on_progress) or checkpointed (told by on_checkpoint).
class Recording : public RunObserver {
 public:
  enum class Trigger { kNone, kProgress, kCheckpoint };
  Recording() = default;
  Recording(std::stop_source* stop, std::uint64_t cancel_at, Trigger trigger)
      : stop_(stop), cancel_at_(cancel_at), trigger_(trigger) {}
  void on_progress(const Progress& p) override {
    progress_steps.push_back(p.step);
    if (trigger_ == Trigger::kProgress && p.step >= cancel_at_) stop_->request_stop();
  }
  void on_energy(const EnergySample& s) override { energy_times.push_back(s.time); }
  void on_checkpoint(std::uint64_t step, double time, const fs::path& path) override {
    checkpoints.push_back(step);
    checkpoint_times.push_back(time);
    EXPECT_TRUE(fs::exists(path));
    if (trigger_ == Trigger::kCheckpoint && step >= cancel_at_) stop_->request_stop();
  }
  std::vector<std::uint64_t> progress_steps, checkpoints;
  std::vector<double> energy_times, checkpoint_times;

 private:
  std::stop_source* stop_ = nullptr;
  std::uint64_t cancel_at_ = 0;
  Trigger trigger_ = Trigger::kNone;
};

RunRequest request_for(const Model& m, const fs::path& output, int threads = 1) {
  RunRequest r;
  r.model = &m;
  r.output = output;
  r.threads = threads;
  r.progress_interval_seconds = 0;  // every step
  return r;
}

/// Runs and cancels after step `cancel_at`. The checkpoint holds that step:
/// the one written on cancellation (interval an hour), or with `periodic` the
/// last of those written after every step.
Status run_and_cancel(const Model& m, const fs::path& output, const fs::path& checkpoint,
                      std::uint64_t cancel_at, const fs::path& resume_from = {},
                      bool periodic = false) {
  std::stop_source stop;
  Recording observer(&stop, cancel_at,
                     periodic ? Recording::Trigger::kCheckpoint : Recording::Trigger::kProgress);
  RunRequest r = request_for(m, output);
  r.checkpoint = {checkpoint, periodic ? 1e-12 : 3600};
  r.resume_from = resume_from;
  Result<RunOutcome> out = run(r, observer, stop.get_token());
  EXPECT_FALSE(observer.checkpoints.empty());
  if (!observer.checkpoints.empty()) {
    EXPECT_EQ(observer.checkpoints.back(), cancel_at);
    // The simulated time of the checkpointed state: steps x dt.
    EXPECT_DOUBLE_EQ(observer.checkpoint_times.back(), double(cancel_at) * m.report.dt);
  }
  if (periodic) {
    EXPECT_EQ(observer.checkpoints.size(), cancel_at - (observer.progress_steps.front() - 1));
  } else {
    EXPECT_EQ(observer.checkpoints.size(), 1u);
  }
  return out.ok() ? Status{} : out.status();
}

void expect_identical(const fs::path& a, const fs::path& b,
                      std::set<std::string> ignored = kRunDependent) {
  ASSERT_TRUE(fs::exists(a)) << a;
  ASSERT_TRUE(fs::exists(b)) << b;
  const testing::Hdf5Contents contents = testing::read_hdf5_contents(a);
  ASSERT_TRUE(contents.error.empty()) << contents.error;
  // The comparison covers what matters: every record group is there.
  for (const char* key : {"/energy/kinetic", "/probes/A/velocity", "/lines/surface/displacement",
                          "/snapshots/centre_velocity", "/run@max_relative_residual"}) {
    EXPECT_EQ(contents.entries.count(key), 1u) << key;
  }
  const std::vector<std::string> differences = testing::hdf5_differences(a, b, ignored);
  std::string listed;
  for (const std::string& d : differences) listed += d + "\n";
  EXPECT_TRUE(differences.empty()) << "differ:\n" << listed;
}

class CheckpointRun : public ::testing::Test {
 protected:
  void SetUp() override {
    model_ = model_of(kScenario);
    ASSERT_GT(model_.report.steps, 150u);
    NoOp observer;
    Result<RunOutcome> out = run(request_for(model_, dir_ / "whole.h5"), observer);
    ASSERT_TRUE(out.ok()) << out.status().to_string();
  }
  struct NoOp : RunObserver {};
  Dir dir_;
  Model model_;
};

TEST_F(CheckpointRun, ResumedRunWritesABitwiseIdenticalResultFile) {
  const fs::path checkpoint = dir_ / "run.ckpt";
  // Periodic checkpoints, as a killed run leaves them.
  Status cancelled = run_and_cancel(model_, dir_ / "a.h5", checkpoint, 100, {}, true);
  EXPECT_EQ(cancelled.code(), StatusCode::kCancelled) << cancelled.to_string();
  EXPECT_FALSE(fs::exists(dir_ / "a.h5"));
  EXPECT_FALSE(fs::exists(dir_ / "run.ckpt.partial"));

  Recording observer;
  RunRequest r = request_for(model_, dir_ / "resumed.h5");
  r.resume_from = checkpoint;
  Result<RunOutcome> out = run(r, observer);
  ASSERT_TRUE(out.ok()) << out.status().to_string();
  // The callbacks continue from the restored step.
  ASSERT_FALSE(observer.progress_steps.empty());
  EXPECT_EQ(observer.progress_steps.front(), 101u);
  EXPECT_EQ(observer.progress_steps.back(), model_.report.steps);
  ASSERT_FALSE(observer.energy_times.empty());
  EXPECT_GT(observer.energy_times.front(), 100 * model_.report.dt);
  expect_identical(dir_ / "whole.h5", dir_ / "resumed.h5");
}

TEST_F(CheckpointRun, ComparisonSeesASlightlyDifferentRun) {
  // The check below must be able to fail: a 1 % stronger force differs.
  std::string text = kScenario;
  text.replace(text.find("amplitude: 1e5"), 14, "amplitude: 1.01e5");
  const Model other = model_of(text);
  NoOp observer;
  ASSERT_TRUE(run(request_for(other, dir_ / "other.h5"), observer).ok());
  const std::vector<std::string> d =
      testing::hdf5_differences(dir_ / "whole.h5", dir_ / "other.h5", kRunDependent);
  const std::set<std::string> differing(d.begin(), d.end());
  for (const char* key : {"/energy/kinetic", "/probes/A/displacement", "/lines/surface/velocity",
                          "/snapshots/corner_velocity", "/scenario/text"}) {
    EXPECT_EQ(differing.count(key), 1u) << key;
  }
  EXPECT_EQ(differing.count("/energy/time"), 0u);
}

TEST_F(CheckpointRun, RunInterruptedTwiceStillMatches) {
  const fs::path first = dir_ / "first.ckpt", second = dir_ / "second.ckpt";
  EXPECT_EQ(run_and_cancel(model_, dir_ / "a.h5", first, 30).code(), StatusCode::kCancelled);
  EXPECT_EQ(run_and_cancel(model_, dir_ / "b.h5", second, 170, first, true).code(),
            StatusCode::kCancelled);
  NoOp observer;
  RunRequest r = request_for(model_, dir_ / "resumed.h5");
  r.resume_from = second;
  Result<RunOutcome> out = run(r, observer);
  ASSERT_TRUE(out.ok()) << out.status().to_string();
  expect_identical(dir_ / "whole.h5", dir_ / "resumed.h5");
}

// The small scenario with brittle bars near the source: they soften and
// break during the run.
std::string damaged_scenario() {
  std::string text = kScenario;
  const std::string damping = "damping_ratio: 0.02";
  text.replace(text.find(damping), damping.size(),
               damping +
                   " damage { mean_fracture_energy: 1 fracture_energy_cv: 0.3 peak_strain: 1e-4"
                   " correlation_length { x: 1 y: 1 z: 1 } seed: 7 }");
  return text;
}

// Runs `m` whole into whole.h5, and again cancelled at step 90 and resumed
// from that checkpoint into resumed.h5 (the caller compares the two).
Result<RunOutcome> whole_and_resumed(const Model& m, const Dir& dir) {
  RunObserver observer;
  if (Result<RunOutcome> whole = run(request_for(m, dir / "whole.h5"), observer); !whole.ok()) {
    return whole.status();
  }
  EXPECT_EQ(run_and_cancel(m, dir / "a.h5", dir / "run.ckpt", 90, {}, true).code(),
            StatusCode::kCancelled);
  RunRequest r = request_for(m, dir / "resumed.h5");
  r.resume_from = dir / "run.ckpt";
  return run(r, observer);
}

TEST_F(CheckpointRun, DamagedRunResumesBitwise) {
  const Model damaged = model_of(damaged_scenario());
  Result<RunOutcome> out = whole_and_resumed(damaged, dir_);
  ASSERT_TRUE(out.ok()) << out.status().to_string();
  // Bars broke both before and after the checkpoint, and the ledger saw it.
  std::size_t before = 0, after = 0;
  for (double t : out->records.damage.break_time) {
    if (!std::isnan(t)) (t < 90 * damaged.report.dt ? before : after) += 1;
  }
  EXPECT_GT(before, 0u);
  EXPECT_GT(after, 0u);
  expect_identical(dir_ / "whole.h5", dir_ / "resumed.h5");
  const testing::Hdf5Contents contents = testing::read_hdf5_contents(dir_ / "resumed.h5");
  EXPECT_EQ(contents.entries.count("/damage/break_time"), 1u);
  EXPECT_EQ(contents.entries.count("/energy/fracture"), 1u);
}

TEST_F(CheckpointRun, DamagedRunOnTheDilatationLatticeResumesBitwise) {
  // nu = 0.35: the nodes' fracture booking reads u^{n-1}, which the
  // checkpoint carries (docs/poisson.md), so the ledger keeps its bits too.
  std::string text = damaged_scenario();
  const std::string nu = "poisson_ratio: 0.25";
  ASSERT_NE(text.find(nu), std::string::npos);
  text.replace(text.find(nu), nu.size(), "poisson_ratio: 0.35");
  const Model damaged = model_of(text);
  ASSERT_TRUE(damaged.materials[0].has_dilatation());
  Result<RunOutcome> out = whole_and_resumed(damaged, dir_);
  ASSERT_TRUE(out.ok()) << out.status().to_string();
  EXPECT_GT(out->records.energy.fracture.back(), 0);
  expect_identical(dir_ / "whole.h5", dir_ / "resumed.h5");
}

TEST_F(CheckpointRun, CheckpointAtStepZeroResumesFromTheStart) {
  // A run cancelled before its first step leaves a checkpoint of step 0.
  std::stop_source stop;
  stop.request_stop();
  Recording cancelled;
  RunRequest r = request_for(model_, dir_ / "a.h5");
  r.checkpoint = {dir_ / "zero.ckpt", 60};
  Result<RunOutcome> first = run(r, cancelled, stop.get_token());
  EXPECT_EQ(first.status().code(), StatusCode::kCancelled);
  EXPECT_EQ(cancelled.checkpoints, std::vector<std::uint64_t>{0});

  NoOp observer;
  RunRequest resume = request_for(model_, dir_ / "resumed.h5");
  resume.resume_from = dir_ / "zero.ckpt";
  Result<RunOutcome> out = run(resume, observer);
  ASSERT_TRUE(out.ok()) << out.status().to_string();
  expect_identical(dir_ / "whole.h5", dir_ / "resumed.h5");
}

TEST_F(CheckpointRun, CheckpointBeforeTheLastStepResumesForOneStep) {
  const std::uint64_t last = model_.report.steps - 1;
  EXPECT_EQ(run_and_cancel(model_, dir_ / "a.h5", dir_ / "last.ckpt", last).code(),
            StatusCode::kCancelled);
  Recording observer;
  RunRequest r = request_for(model_, dir_ / "resumed.h5");
  r.resume_from = dir_ / "last.ckpt";
  r.checkpoint = {dir_ / "again.ckpt", 1e-12};
  Result<RunOutcome> out = run(r, observer);
  ASSERT_TRUE(out.ok()) << out.status().to_string();
  EXPECT_EQ(observer.progress_steps, std::vector<std::uint64_t>{model_.report.steps});
  // No checkpoint after the last step: the run is finishing anyway.
  EXPECT_TRUE(observer.checkpoints.empty());
  expect_identical(dir_ / "whole.h5", dir_ / "resumed.h5");
}

TEST_F(CheckpointRun, CheckpointWrittenWithOneThreadResumesWithTwo) {
  EXPECT_EQ(run_and_cancel(model_, dir_ / "a.h5", dir_ / "run.ckpt", 80).code(),
            StatusCode::kCancelled);
  NoOp observer;
  RunRequest r = request_for(model_, dir_ / "resumed.h5", 2);
  r.resume_from = dir_ / "run.ckpt";
  Result<RunOutcome> out = run(r, observer);
  ASSERT_TRUE(out.ok()) << out.status().to_string();
  std::set<std::string> ignored = kRunDependent;
  ignored.insert("/run@threads");
  expect_identical(dir_ / "whole.h5", dir_ / "resumed.h5", ignored);
}

TEST_F(CheckpointRun, PeriodicCheckpointsDoNotChangeTheResult) {
  Recording observer;
  RunRequest r = request_for(model_, dir_ / "checkpointed.h5");
  r.checkpoint = {dir_ / "run.ckpt", 1e-12};
  Result<RunOutcome> out = run(r, observer);
  ASSERT_TRUE(out.ok()) << out.status().to_string();
  ASSERT_EQ(observer.checkpoints.size(), model_.report.steps - 1);
  EXPECT_EQ(observer.checkpoints.front(), 1u);
  EXPECT_EQ(observer.checkpoints.back(), model_.report.steps - 1);
  expect_identical(dir_ / "whole.h5", dir_ / "checkpointed.h5");
}

TEST_F(CheckpointRun, EachSnapshotIsArchivedOnceBesideTheCheckpoint) {
  const fs::path checkpoint = dir_ / "run.ckpt";
  const fs::path first = snapshot_archive_of(checkpoint) / "0.ckpt";
  // Holds the first snapshot's file open from the first checkpoint on, so a
  // rewritten file could not reuse its inode.
  struct Watch : RunObserver {
    void on_checkpoint(std::uint64_t, double, const fs::path&) override {
      struct stat now {};
      if (::stat(first.c_str(), &now) != 0) return;
      if (held < 0) {
        held = ::open(first.c_str(), O_RDONLY | O_CLOEXEC);
        inode = now.st_ino;
      }
      same_file += now.st_ino == inode ? 1 : 0;
      ++seen;
    }
    fs::path first;
    int held = -1;
    ino_t inode = 0;
    std::size_t seen = 0, same_file = 0;
  } watch;
  watch.first = first;
  RunRequest r = request_for(model_, dir_ / "checkpointed.h5");
  r.checkpoint = {checkpoint, 1e-12};  // after every step
  ASSERT_TRUE(run(r, watch).ok());
  if (watch.held >= 0) ::close(watch.held);
  // The snapshot of t = 0 is there from the first checkpoint (after step 1) on.
  EXPECT_EQ(watch.seen, model_.report.steps - 1);
  EXPECT_EQ(watch.same_file, watch.seen);

  // Snapshots at t = 0, 0.03 and 0.06 precede the last checkpoint; t = 0.15 follows it.
  std::size_t files = 0;
  for (const auto& entry : fs::directory_iterator(snapshot_archive_of(checkpoint))) {
    files += entry.path().extension() == ".ckpt" ? 1 : 0;
  }
  EXPECT_EQ(files, 3u);
  auto opened = CheckpointReader::open(checkpoint);
  ASSERT_TRUE(opened.ok()) << opened.status().to_string();
  EXPECT_EQ(opened->read_scalar<std::uint64_t>("snapshots/count"), 3u);
  EXPECT_FALSE(opened->has("snapshots/0/time"));  // named by hash, not copied in

  remove_run_checkpoint(checkpoint);
  EXPECT_FALSE(fs::exists(checkpoint));
  EXPECT_FALSE(fs::exists(snapshot_archive_of(checkpoint)));
}

TEST_F(CheckpointRun, NoCheckpointWithoutPathOrInterval) {
  for (const CheckpointOptions& options :
       {CheckpointOptions{dir_ / "a.ckpt", 0}, CheckpointOptions{{}, 1e-12}}) {
    std::stop_source stop;
    stop.request_stop();
    Recording observer;
    RunRequest r = request_for(model_, dir_ / "a.h5");
    r.checkpoint = options;
    EXPECT_EQ(run(r, observer, stop.get_token()).status().code(), StatusCode::kCancelled);
    EXPECT_TRUE(observer.checkpoints.empty());
    EXPECT_FALSE(fs::exists(dir_ / "a.ckpt"));
  }
}

// --- Bad checkpoints ----------------------------------------------------------

class BadCheckpoint : public CheckpointRun {
 protected:
  void SetUp() override {
    CheckpointRun::SetUp();
    if (HasFatalFailure()) return;
    ASSERT_EQ(run_and_cancel(model_, dir_ / "a.h5", good_, 50).code(), StatusCode::kCancelled);
  }
  /// Resumes from `checkpoint`; the result file must not appear.
  Status resume(const fs::path& checkpoint, const Model* model = nullptr) {
    NoOp observer;
    RunRequest r = request_for(model ? *model : model_, dir_ / "resumed.h5");
    r.resume_from = checkpoint;
    Result<RunOutcome> out = run(r, observer);
    EXPECT_FALSE(fs::exists(dir_ / "resumed.h5"));
    return out.ok() ? Status{} : out.status();
  }
  fs::path copy_of_good(const std::string& name) {
    const fs::path to = dir_ / name;
    fs::copy_file(good_, to);
    return to;
  }
  fs::path good_ = dir_ / "good.ckpt";
};

TEST_F(BadCheckpoint, MissingFileIsNotFound) {
  const Status s = resume(dir_ / "nowhere.ckpt");
  EXPECT_EQ(s.code(), StatusCode::kNotFound);
  EXPECT_NE(s.message().find("nowhere.ckpt does not exist"), std::string::npos) << s.message();
}

TEST_F(BadCheckpoint, TruncatedFileIsDataLoss) {
  const fs::path cut = copy_of_good("cut.ckpt");
  const auto size = fs::file_size(cut);
  for (std::uintmax_t keep : {size - 1, size / 2, std::uintmax_t{10}, std::uintmax_t{0}}) {
    fs::resize_file(cut, keep);
    const Status s = resume(cut);
    EXPECT_EQ(s.code(), StatusCode::kDataLoss) << keep;
    EXPECT_EQ(s.reason(), "CHECKPOINT_CORRUPT");
    EXPECT_NE(s.message().find("truncated"), std::string::npos) << s.message();
  }
}

TEST_F(BadCheckpoint, CorruptPayloadIsDataLoss) {
  const fs::path bad = copy_of_good("bad.ckpt");
  {
    std::fstream f(bad, std::ios::in | std::ios::out | std::ios::binary);
    f.seekg(std::streamoff(fs::file_size(bad) / 2));
    char byte = 0;
    f.read(&byte, 1);
    f.seekp(std::streamoff(fs::file_size(bad) / 2));
    byte = char(byte ^ 0x01);
    f.write(&byte, 1);
  }
  const Status s = resume(bad);
  EXPECT_EQ(s.code(), StatusCode::kDataLoss);
  EXPECT_NE(s.message().find("SHA-256"), std::string::npos) << s.message();
}

TEST_F(BadCheckpoint, MissingOrSwappedArchivedSnapshotIsDataLoss) {
  const fs::path archive = snapshot_archive_of(good_);
  ASSERT_TRUE(fs::exists(archive / "1.ckpt"));  // t = 0 and 0.03 precede step 50
  fs::copy_file(archive / "0.ckpt", archive / "1.ckpt", fs::copy_options::overwrite_existing);
  Status s = resume(good_);
  EXPECT_EQ(s.code(), StatusCode::kDataLoss);
  EXPECT_EQ(s.reason(), "CHECKPOINT_CORRUPT");
  EXPECT_NE(s.message().find("1.ckpt has SHA-256"), std::string::npos) << s.message();

  fs::remove(archive / "0.ckpt");
  s = resume(good_);
  EXPECT_EQ(s.code(), StatusCode::kDataLoss);
  EXPECT_EQ(s.reason(), "CHECKPOINT_CORRUPT");
  EXPECT_NE(s.message().find("0.ckpt cannot be used"), std::string::npos) << s.message();
}

TEST_F(BadCheckpoint, OtherFileIsDataLoss) {
  const fs::path other = dir_ / "other.ckpt";
  std::ofstream(other) << std::string(200, 'x');
  const Status s = resume(other);
  EXPECT_EQ(s.code(), StatusCode::kDataLoss);
  EXPECT_NE(s.message().find("not an ldem checkpoint"), std::string::npos) << s.message();
}

TEST_F(BadCheckpoint, OtherFormatVersionIsFailedPrecondition) {
  const fs::path future = copy_of_good("future.ckpt");
  {
    std::fstream f(future, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(8);  // the u32 version after the 8-byte magic
    const std::uint32_t version = kCheckpointFormatVersion + 1;
    f.write(reinterpret_cast<const char*>(&version), sizeof version);
  }
  const Status s = resume(future);
  EXPECT_EQ(s.code(), StatusCode::kFailedPrecondition);
  EXPECT_EQ(s.reason(), "CHECKPOINT_VERSION");
  EXPECT_NE(
      s.message().find("format version " + std::to_string(kCheckpointFormatVersion + 1) +
                       "; this build reads version " + std::to_string(kCheckpointFormatVersion)),
      std::string::npos)
      << s.message();
}

TEST_F(BadCheckpoint, CheckpointOfAnotherScenarioIsFailedPrecondition) {
  struct Case {
    std::string from, to, named;
  };
  const std::vector<Case> cases = {
      {"name: \"checkpoint_small\"", "name: \"other\"", "the scenario name"},
      {"cells_x: 12", "cells_x: 14", "the lattice is 12 x 2 x 6 cells in the checkpoint"},
      {"amplitude: 1e5", "amplitude: 2e5", "the scenario was changed"},
  };
  for (const Case& c : cases) {
    std::string text = kScenario;
    const auto at = text.find(c.from);
    ASSERT_NE(at, std::string::npos) << c.from;
    text.replace(at, c.from.size(), c.to);
    const Model other = model_of(text);
    const Status s = resume(good_, &other);
    EXPECT_EQ(s.code(), StatusCode::kFailedPrecondition) << c.to;
    EXPECT_EQ(s.reason(), "CHECKPOINT_MISMATCH");
    EXPECT_NE(s.message().find(c.named), std::string::npos) << s.message();
  }
}

TEST_F(CheckpointRun, UnwritableCheckpointPathFailsTheRun) {
  NoOp observer;
  RunRequest r = request_for(model_, dir_ / "a.h5");
  r.checkpoint = {dir_ / "missing_dir" / "run.ckpt", 1e-12};
  Result<RunOutcome> out = run(r, observer);
  ASSERT_FALSE(out.ok());
  EXPECT_EQ(out.status().code(), StatusCode::kUnavailable);
  EXPECT_NE(out.status().message().find("missing_dir/run.ckpt"), std::string::npos)
      << out.status().message();
  EXPECT_FALSE(fs::exists(dir_ / "a.h5"));
}

TEST_F(CheckpointRun, ResultWriterReadsBackOnlySnapshotsItWrote) {
  const Lattice lattice = assemble(model_);
  Result<std::unique_ptr<ResultWriter>> writer =
      ResultWriter::create(dir_ / "w.h5", model_, lattice);
  ASSERT_TRUE(writer.ok()) << writer.status().to_string();
  Snapshot snapshot;
  snapshot.time = 0.25;
  snapshot.step = 3;
  auto fill = [](std::vector<double>& v, std::size_t n, double base) {
    for (std::size_t i = 0; i < n; ++i) v.push_back(base + double(i));
  };
  fill(snapshot.corner_displacement, 3 * lattice.grid.corner_count(), 0.5);
  fill(snapshot.corner_velocity, 3 * lattice.grid.corner_count(), -7);
  fill(snapshot.centre_displacement, 3 * lattice.grid.centre_count(), 1e-3);
  fill(snapshot.centre_velocity, 3 * lattice.grid.centre_count(), 42);
  ASSERT_TRUE(writer.value()->write_snapshot(snapshot).ok());
  Result<Snapshot> back = writer.value()->read_snapshot(0);
  ASSERT_TRUE(back.ok()) << back.status().to_string();
  EXPECT_EQ(back->time, snapshot.time);
  EXPECT_EQ(back->step, snapshot.step);
  EXPECT_EQ(back->corner_displacement, snapshot.corner_displacement);
  EXPECT_EQ(back->corner_velocity, snapshot.corner_velocity);
  EXPECT_EQ(back->centre_displacement, snapshot.centre_displacement);
  EXPECT_EQ(back->centre_velocity, snapshot.centre_velocity);
  Result<Snapshot> missing = writer.value()->read_snapshot(1);
  EXPECT_EQ(missing.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(missing.status().message().find("no snapshot 1 to read back (1 written"),
            std::string::npos)
      << missing.status().message();
}

// --- The file format ------------------------------------------------------------

TEST(CheckpointFile, ArraysOfEveryTypeReadBackEqual) {
  Dir dir;
  const fs::path path = dir / "types.ckpt";
  const std::vector<double> f64{1.5, -0.0, 1e300};
  const std::vector<float> f32{2.5f};
  const std::vector<std::uint16_t> u16{1, 65535};
  const std::vector<std::int64_t> i64{-5, 7};
  const std::vector<std::array<double, 3>> rows{{1, 2, 3}, {4, 5, 6}};
  {
    Result<CheckpointWriter> w = CheckpointWriter::create(path);
    ASSERT_TRUE(w.ok()) << w.status().to_string();
    w->put("f64", f64);
    w->put("f32", f32);
    w->put("u16", u16);
    w->put("i64", i64);
    w->put("rows", rows);
    w->put("empty", std::vector<double>{});
    w->put_scalar("u32", std::uint32_t{42});
    w->put_string("text", "hello");
    ASSERT_TRUE(w->finish().ok());
  }
  Result<CheckpointReader> r = CheckpointReader::open(path);
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  std::vector<double> f64_back, empty_back{9};
  std::vector<float> f32_back;
  std::vector<std::uint16_t> u16_back;
  std::vector<std::int64_t> i64_back;
  std::vector<std::array<double, 3>> rows_back;
  r->read("f64", f64_back);
  r->read("f32", f32_back);
  r->read("u16", u16_back);
  r->read("i64", i64_back);
  r->read("rows", rows_back);
  r->read("empty", empty_back);
  EXPECT_EQ(r->read_scalar<std::uint32_t>("u32"), 42u);
  EXPECT_EQ(r->read_string("text"), "hello");
  ASSERT_TRUE(r->status().ok()) << r->status().to_string();
  EXPECT_EQ(f64_back, f64);
  EXPECT_TRUE(std::signbit(f64_back[1]));
  EXPECT_EQ(f32_back, f32);
  EXPECT_EQ(u16_back, u16);
  EXPECT_EQ(i64_back, i64);
  EXPECT_EQ(rows_back, rows);
  EXPECT_TRUE(empty_back.empty());
}

TEST(CheckpointFile, MissingNameWrongTypeOrLengthAreNamed) {
  Dir dir;
  const fs::path path = dir / "small.ckpt";
  {
    Result<CheckpointWriter> w = CheckpointWriter::create(path);
    ASSERT_TRUE(w.ok());
    w->put("values", std::vector<double>{1, 2, 3});
    ASSERT_TRUE(w->finish().ok());
  }
  auto first_error = [&](auto&& read) {
    Result<CheckpointReader> r = CheckpointReader::open(path);
    EXPECT_TRUE(r.ok());
    read(r.value());
    read(r.value());  // a second failure keeps the first message
    return r->status();
  };
  Status s = first_error([](CheckpointReader& r) { (void)r.read_scalar<double>("nothing"); });
  EXPECT_EQ(s.code(), StatusCode::kDataLoss);
  EXPECT_NE(s.message().find("has no 'nothing'"), std::string::npos) << s.message();
  s = first_error([](CheckpointReader& r) { (void)r.read_scalar<float>("values"); });
  EXPECT_NE(s.message().find("'values' holds f64, expected f32"), std::string::npos) << s.message();
  s = first_error([](CheckpointReader& r) {
    std::array<double, 2> two{};
    r.read("values", std::span<double>(two));
  });
  EXPECT_NE(s.message().find("'values' has 3 values, expected 2"), std::string::npos)
      << s.message();
}

TEST(CheckpointFile, UnfinishedWriteLeavesThePreviousCheckpointIntact) {
  Dir dir;
  const fs::path path = dir / "run.ckpt";
  {
    Result<CheckpointWriter> w = CheckpointWriter::create(path);
    ASSERT_TRUE(w.ok());
    w->put_scalar("generation", std::uint64_t{1});
    ASSERT_TRUE(w->finish().ok());
  }
  {
    // A write that never finishes (the process dies, or an error): the
    // temporary file is what it touches, never the checkpoint.
    Result<CheckpointWriter> w = CheckpointWriter::create(path);
    ASSERT_TRUE(w.ok());
    w->put_scalar("generation", std::uint64_t{2});
    EXPECT_TRUE(fs::exists(dir / "run.ckpt.partial"));
    Result<CheckpointReader> r = CheckpointReader::open(path);
    ASSERT_TRUE(r.ok()) << r.status().to_string();
    EXPECT_EQ(r->read_scalar<std::uint64_t>("generation"), 1u);
  }
  EXPECT_FALSE(fs::exists(dir / "run.ckpt.partial"));
  Result<CheckpointReader> r = CheckpointReader::open(path);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->read_scalar<std::uint64_t>("generation"), 1u);
}

TEST(CheckpointFile, WriterIntoAMissingDirectoryIsUnavailable) {
  Dir dir;
  Result<CheckpointWriter> w = CheckpointWriter::create(dir / "no" / "run.ckpt");
  ASSERT_FALSE(w.ok());
  EXPECT_EQ(w.status().code(), StatusCode::kUnavailable);
  EXPECT_NE(w.status().message().find("No such file or directory"), std::string::npos)
      << w.status().message();
}

}  // namespace
}  // namespace ldem
