// SPDX-License-Identifier: Apache-2.0
// The daemon-worker seam: framing over a socket pair and in a spool file, a
// real worker process run through it (and re-adopted from its record, as a
// restarted daemon does), and how core failures become job failures.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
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

TEST(Framing, ASpoolFileIsReadAsFarAsItIsWrittenAndThenOnFromTheOffset) {
  char name[] = "/tmp/ldem-spool-XXXXXX";
  const int writer = mkstemp(name);
  ASSERT_GE(writer, 0);
  const int reader_fd = open(name, O_RDONLY);
  MessageReader reader(reader_fd);
  v1::WorkerEvent e;
  e.set_warning("first");
  ASSERT_TRUE(write_message(writer, e));
  const char torn[] = {20, 'p', 'a'};  // a frame still being written
  ASSERT_EQ(write(writer, torn, sizeof torn), ssize_t(sizeof torn));
  v1::WorkerEvent got;
  ASSERT_EQ(reader.read_available(got), MessageReader::Result::Message);
  EXPECT_EQ(got.warning(), "first");
  const std::uint64_t after_first = reader.consumed();
  EXPECT_EQ(reader.read_available(got), MessageReader::Result::NotYet);
  EXPECT_EQ(reader.consumed(), after_first);
  // A second reader, as a restarted daemon, from the recorded offset.
  ASSERT_EQ(ftruncate(writer, off_t(after_first)), 0);
  e.set_warning("second");
  ASSERT_EQ(lseek(writer, 0, SEEK_END), off_t(after_first));
  ASSERT_TRUE(write_message(writer, e));
  const int again_fd = open(name, O_RDONLY);
  ASSERT_EQ(lseek(again_fd, off_t(after_first), SEEK_SET), off_t(after_first));
  MessageReader again(again_fd, after_first);
  ASSERT_EQ(again.read_available(got), MessageReader::Result::Message);
  EXPECT_EQ(got.warning(), "second");
  EXPECT_GT(again.consumed(), after_first);
  EXPECT_EQ(again.read_available(got), MessageReader::Result::NotYet);
  close(writer);
  close(reader_fd);
  close(again_fd);
  unlink(name);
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
  // A worker started and sent its job, as the scheduler does.
  std::unique_ptr<WorkerProcess> start(const v1::WorkerStart& job) {
    auto worker = WorkerProcess::spawn(LDEMD_PATH, 0, dir_ / "events", dir_ / "worker.log");
    EXPECT_TRUE(worker.ok()) << worker.status().to_string();
    if (!worker.ok()) return nullptr;
    const Status sent = worker.value()->send_start(job);
    EXPECT_TRUE(sent.ok()) << sent.to_string();
    return std::move(worker).value();
  }
  fs::path dir_;
};

TEST_F(WorkerRun, AWorkerRunsAJobAndEndsWithItsOutcomeAndTheResultFile) {
  auto worker = start(start_for(0.05));
  ASSERT_TRUE(worker);
  int progress = 0, energy = 0;
  std::optional<v1::WorkerOutcome> outcome;
  while (auto e = worker->next_event()) {
    EXPECT_FALSE(outcome) << "an event after the outcome";
    if (e->has_progress()) ++progress;
    if (e->has_energy()) ++energy;
    if (e->has_outcome()) outcome = e->outcome();
  }
  const WorkerExit exit = worker->wait();
  EXPECT_EQ(exit.exit_code, 0);
  ASSERT_TRUE(outcome);
  EXPECT_EQ(outcome->state(), v1::Job::SUCCEEDED);
  EXPECT_GE(progress, 1);
  EXPECT_GT(energy, 10);
  EXPECT_TRUE(fs::exists(dir_ / "result.h5"));
}

TEST_F(WorkerRun, SigtermCancelsTheRunAndLeavesNoResult) {
  auto worker = start(start_for(50));
  ASSERT_TRUE(worker);
  std::optional<v1::WorkerOutcome> outcome;
  bool signalled = false;
  while (auto e = worker->next_event()) {
    if (e->has_progress() && !signalled) {
      worker->signal(SIGTERM);
      signalled = true;
    }
    if (e->has_outcome()) outcome = e->outcome();
  }
  worker->wait();
  ASSERT_TRUE(outcome);
  EXPECT_EQ(outcome->state(), v1::Job::CANCELLED);
  EXPECT_FALSE(fs::exists(dir_ / "result.h5"));
}

TEST_F(WorkerRun, AnInvalidScenarioComesBackAsAFailedOutcome) {
  v1::WorkerStart invalid = start_for(0.05);
  invalid.mutable_scenario()->mutable_domain()->set_cell_size(0);
  auto worker = start(invalid);
  ASSERT_TRUE(worker);
  std::optional<v1::WorkerOutcome> outcome;
  while (auto e = worker->next_event()) {
    if (e->has_outcome()) outcome = e->outcome();
  }
  worker->wait();
  ASSERT_TRUE(outcome);
  EXPECT_EQ(outcome->state(), v1::Job::FAILED);
  EXPECT_EQ(outcome->failure().reason(), "INVALID_SCENARIO");
  EXPECT_NE(outcome->failure().message().find("domain.cell_size"), std::string::npos);
}

}  // namespace
// What a restarted daemon does: the first reader leaves the worker running
// (detach), a second one adopts it from the recorded offset and reads the
// rest: every progress step once, in order, through to the outcome.
TEST_F(WorkerRun, AnAdoptedWorkerIsReadOnFromItsRecordedOffsetMissingNothing) {
  auto first = start(start_for(3));  // about a second: progress events after the adoption too
  ASSERT_TRUE(first);
  std::vector<std::uint64_t> steps;
  while (steps.size() < 3) {
    auto e = first->next_event();
    ASSERT_TRUE(e) << "the worker ended before three progress events";
    if (e->has_progress()) steps.push_back(e->progress().step());
  }
  const v1::WorkerRecord record = first->record();
  const pid_t pid = first->pid();
  first->detach();
  EXPECT_FALSE(first->next_event());
  first.reset();  // a detached worker is left running
  EXPECT_EQ(kill(pid, 0), 0);

  auto adopted = WorkerProcess::adopt(record, dir_ / "events", dir_ / "worker.log");
  ASSERT_TRUE(adopted.ok()) << adopted.status().to_string();
  EXPECT_TRUE(adopted.value()->alive_at_start());
  std::optional<v1::WorkerOutcome> outcome;
  while (auto e = adopted.value()->next_event()) {
    if (e->has_progress()) steps.push_back(e->progress().step());
    if (e->has_outcome()) outcome = e->outcome();
  }
  const WorkerExit exit = adopted.value()->wait();
  EXPECT_FALSE(exit.status_known);  // the test process, not the adopter, is its parent
  ASSERT_TRUE(outcome);
  EXPECT_EQ(outcome->state(), v1::Job::SUCCEEDED);
  EXPECT_TRUE(fs::exists(dir_ / "result.h5"));
  ASSERT_GT(steps.size(), 3u);
  for (std::size_t i = 1; i < steps.size(); ++i) {
    EXPECT_GT(steps[i], steps[i - 1]) << "progress event " << i << " repeated or out of order";
  }
  int status = 0;
  EXPECT_EQ(waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
}

// A record whose pid now belongs to another process (here: this test) is a
// worker that has ended: its spool is read to the end and nothing is
// signalled.
TEST_F(WorkerRun, ARecordWhosePidIsNowAnotherProcessIsAdoptedAsEnded) {
  auto worker = start(start_for(0.05));
  ASSERT_TRUE(worker);
  while (worker->next_event()) {
  }
  worker->wait();
  v1::WorkerRecord record = worker->record();
  record.set_events_offset(0);
  record.set_pid(getpid());
  auto adopted = WorkerProcess::adopt(record, dir_ / "events", dir_ / "worker.log");
  ASSERT_TRUE(adopted.ok()) << adopted.status().to_string();
  EXPECT_FALSE(adopted.value()->alive_at_start());
  std::optional<v1::WorkerOutcome> outcome;
  while (auto e = adopted.value()->next_event()) {
    if (e->has_outcome()) outcome = e->outcome();
  }
  ASSERT_TRUE(outcome);  // the spool holds the whole run, read again from 0
  EXPECT_EQ(outcome->state(), v1::Job::SUCCEEDED);
  adopted.value()->signal(SIGTERM);  // must not reach this test process
  adopted.value().reset();
  EXPECT_FALSE(WorkerProcess::adopt(record, dir_ / "no-such-spool", dir_ / "worker.log").ok());
}

// A worker whose spool is gone cannot be followed: adopting it fails and
// kills it, so that the job's next attempt is the only one writing its files.
TEST_F(WorkerRun, AWorkerWhoseSpoolIsGoneIsKilledNotLeftRunning) {
  auto worker = start(start_for(50));
  ASSERT_TRUE(worker);
  ASSERT_TRUE(worker->next_event());
  const v1::WorkerRecord record = worker->record();
  const pid_t pid = worker->pid();
  worker->detach();
  worker.reset();
  fs::remove(dir_ / "events");
  const auto adopted = WorkerProcess::adopt(record, dir_ / "events", dir_ / "worker.log");
  ASSERT_FALSE(adopted.ok());
  EXPECT_EQ(adopted.status().reason(), "WORKER_SPOOL_MISSING");
  EXPECT_NE(adopted.status().message().find("was killed"), std::string::npos)
      << adopted.status().message();
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
}

// A daemon that dies between starting a worker and sending it its job (the
// job record names the worker first) leaves a worker that exits at once.
TEST_F(WorkerRun, AWorkerThatNeverGetsItsJobExits) {
  auto worker = WorkerProcess::spawn(LDEMD_PATH, 0, dir_ / "events", dir_ / "worker.log");
  ASSERT_TRUE(worker.ok()) << worker.status().to_string();
  const pid_t pid = worker.value()->pid();
  worker.value()->detach();
  worker.value().reset();  // closes the socket the job would have come on
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);
}

}  // namespace ldem::server
