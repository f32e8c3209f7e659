// SPDX-License-Identifier: Apache-2.0
// The daemon-worker seam: framing over a socket pair, a real worker process
// run through it, and how core failures become job failures.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <filesystem>
#include <random>
#include <thread>

#include "framing.hpp"
#include "io/scenario_file.hpp"
#include "ldem/v1/worker.pb.h"
#include "proto_convert.hpp"
#include "worker_process.hpp"

namespace ldem::server {
namespace {

namespace fs = std::filesystem;

TEST(Framing, MessagesRoundTripThroughASocketInOrderAndEndCleanly) {
  int fds[2];
  ASSERT_EQ(socketpair(AF_UNIX, SOCK_STREAM, 0, fds), 0);
  // More bytes than a socket buffer holds: the writer runs beside the reader.
  std::thread writer([fd = fds[0]] {
    for (int i = 0; i < 100; ++i) {
      v1::WorkerEvent e;
      e.set_warning(std::string(std::size_t(i) * 37, 'x'));
      EXPECT_TRUE(write_message(fd, e));
    }
    close(fd);
  });
  MessageReader reader(fds[1]);
  for (int i = 0; i < 100; ++i) {
    v1::WorkerEvent e;
    ASSERT_EQ(reader.read(e), MessageReader::Result::Message);
    EXPECT_EQ(e.warning().size(), std::size_t(i) * 37);
  }
  v1::WorkerEvent end;
  EXPECT_EQ(reader.read(end), MessageReader::Result::EndOfStream);
  writer.join();
  close(fds[1]);
}

TEST(Framing, ATruncatedFrameIsAnErrorNotAMessage) {
  int fds[2];
  ASSERT_EQ(socketpair(AF_UNIX, SOCK_STREAM, 0, fds), 0);
  const char partial[] = {10, 'a', 'b'};  // announces 10 bytes, sends 2
  ASSERT_EQ(write(fds[0], partial, sizeof partial), ssize_t(sizeof partial));
  close(fds[0]);
  MessageReader reader(fds[1]);
  v1::WorkerEvent e;
  EXPECT_EQ(reader.read(e), MessageReader::Result::Error);
  close(fds[1]);
}

TEST(FailureMapping, TheCoresInstabilityBecomesAFailureThatSaysUnstable) {
  const Status core(StatusCode::kFailedPrecondition,
                    "unstable: the energy became non-finite at t = 0.01 s",
                    "NUMERICAL_INSTABILITY");
  const v1::Failure f = failure_from(core);
  EXPECT_EQ(f.reason(), "NUMERICAL_INSTABILITY");
  EXPECT_EQ(f.message().rfind("unstable: ", 0), 0u) << f.message();
  EXPECT_EQ(failure_from(Status(StatusCode::kUnavailable, "disk full")).reason(), "IO_ERROR");
  EXPECT_EQ(failure_from(Status::invalid_argument({{"domain.cell_size", "bad"}})).reason(),
            "INVALID_SCENARIO");
}

class WorkerRun : public ::testing::Test {
 protected:
  WorkerRun() {
    std::random_device rd;
    dir_ = fs::temp_directory_path() / ("ldem-worker-" + std::to_string(rd()));
    fs::create_directories(dir_);
  }
  ~WorkerRun() override { fs::remove_all(dir_); }
  v1::WorkerStart start_for(double end_time) {
    v1::WorkerStart start;
    start.set_job_id("seam");
    start.set_attempt(1);
    auto scenario = load_scenario(fs::path(LDEM_TEST_DATA_DIR) / "small_valid.textproto");
    EXPECT_TRUE(scenario.ok());
    *start.mutable_scenario() = scenario.value();
    start.mutable_scenario()->mutable_time()->set_end_time(end_time);
    start.set_result_path((dir_ / "result.h5").string());
    start.set_threads(1);
    start.set_progress_interval_seconds(0.01);
    return start;
  }
  fs::path dir_;
};

TEST_F(WorkerRun, AWorkerRunsAJobAndEndsWithItsOutcomeAndTheResultFile) {
  auto worker = WorkerProcess::spawn(LDEMD_PATH, start_for(0.05), 0, dir_ / "worker.log");
  ASSERT_TRUE(worker.ok()) << worker.status().to_string();
  int progress = 0, energy = 0;
  std::optional<v1::WorkerOutcome> outcome;
  while (auto e = worker.value()->next_event()) {
    EXPECT_FALSE(outcome) << "an event after the outcome";
    if (e->has_progress()) ++progress;
    if (e->has_energy()) ++energy;
    if (e->has_outcome()) outcome = e->outcome();
  }
  const WorkerExit exit = worker.value()->wait();
  EXPECT_EQ(exit.exit_code, 0);
  ASSERT_TRUE(outcome);
  EXPECT_EQ(outcome->state(), v1::Job::SUCCEEDED);
  EXPECT_GE(progress, 1);
  EXPECT_GT(energy, 10);
  EXPECT_TRUE(fs::exists(dir_ / "result.h5"));
}

TEST_F(WorkerRun, SigtermCancelsTheRunAndLeavesNoResult) {
  auto worker = WorkerProcess::spawn(LDEMD_PATH, start_for(50), 0, dir_ / "worker.log");
  ASSERT_TRUE(worker.ok());
  std::optional<v1::WorkerOutcome> outcome;
  bool signalled = false;
  while (auto e = worker.value()->next_event()) {
    if (e->has_progress() && !signalled) {
      worker.value()->signal(SIGTERM);
      signalled = true;
    }
    if (e->has_outcome()) outcome = e->outcome();
  }
  worker.value()->wait();
  ASSERT_TRUE(outcome);
  EXPECT_EQ(outcome->state(), v1::Job::CANCELLED);
  EXPECT_FALSE(fs::exists(dir_ / "result.h5"));
}

TEST_F(WorkerRun, AnInvalidScenarioComesBackAsAFailedOutcome) {
  v1::WorkerStart start = start_for(0.05);
  start.mutable_scenario()->mutable_domain()->set_cell_size(0);
  auto worker = WorkerProcess::spawn(LDEMD_PATH, start, 0, dir_ / "worker.log");
  ASSERT_TRUE(worker.ok());
  std::optional<v1::WorkerOutcome> outcome;
  while (auto e = worker.value()->next_event()) {
    if (e->has_outcome()) outcome = e->outcome();
  }
  worker.value()->wait();
  ASSERT_TRUE(outcome);
  EXPECT_EQ(outcome->state(), v1::Job::FAILED);
  EXPECT_EQ(outcome->failure().reason(), "INVALID_SCENARIO");
  EXPECT_NE(outcome->failure().message().find("domain.cell_size"), std::string::npos);
}

}  // namespace
}  // namespace ldem::server
