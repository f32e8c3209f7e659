// SPDX-License-Identifier: Apache-2.0
// Admission against a real ldemd (issue 13): a huge ValidateScenario runs on
// the admission pool, so every other call (health included) stays answered;
// it stops when its client leaves, at the server's deadline and at SIGTERM;
// the pool's queue is bounded; the result-size, label, stored-bytes and
// request-id rules; a request that does not parse; fair share across owners.
#include <google/protobuf/util/time_util.h>

#include <functional>

#include "daemon_harness.hpp"

namespace ldem::testing {
namespace {

// 100^3 cells, 2.03 million nodes: a second or two to assemble and tens of
// Lanczos sweeps of the whole lattice in release, minutes under TSan.
v1::Scenario huge_scenario() {
  v1::Scenario s = small_scenario();
  s.mutable_domain()->set_cells_x(100);
  s.mutable_domain()->set_cells_y(100);
  s.mutable_domain()->set_cells_z(100);
  s.mutable_outputs()->clear_snapshot_times();
  return s;
}

// A ValidateScenario in flight: its context can be cancelled, its status waited for.
class PendingValidation {
 public:
  PendingValidation(v1::JobService::Stub& stub, const v1::Scenario& scenario,
                    std::chrono::seconds deadline = std::chrono::seconds(600)) {
    *request_.mutable_scenario() = scenario;
    context_.set_deadline(std::chrono::system_clock::now() + scaled(deadline));
    stub.async()->ValidateScenario(&context_, &request_, &report_, [this](grpc::Status s) {
      std::lock_guard lock(mutex_);
      status_ = std::move(s);
      done_.notify_all();
    });
  }
  ~PendingValidation() {
    context_.TryCancel();
    wait();
  }
  void cancel() { context_.TryCancel(); }
  bool done() {
    std::lock_guard lock(mutex_);
    return status_.has_value();
  }
  const grpc::Status& wait() {
    std::unique_lock lock(mutex_);
    done_.wait(lock, [this] { return status_.has_value(); });
    return *status_;
  }
  const grpc::ClientContext& context() const { return context_; }

 private:
  v1::ValidateScenarioRequest request_;
  v1::ValidationReport report_;
  grpc::ClientContext context_;
  std::mutex mutex_;
  std::condition_variable done_;
  std::optional<grpc::Status> status_;
};

fs::path write_config(const fs::path& dir, const std::string& text) {
  const fs::path path = dir / "ldemd.textproto";
  std::ofstream(path) << text;
  return path;
}

// Every other call is answered within a few seconds while the admission
// thread works: ListJobs, GetJob (NOT_FOUND), health.
void expect_other_calls_answered(Daemon& daemon) {
  auto stub = daemon.stub();
  for (int i = 0; i < 5; ++i) {
    v1::ListJobsResponse listed;
    const grpc::Status list =
        stub->ListJobs(context("", std::chrono::seconds(5)).get(), v1::ListJobsRequest{}, &listed);
    EXPECT_TRUE(list.ok()) << list.error_message();
    v1::GetJobRequest get;
    get.set_job_id("none");
    v1::Job job;
    EXPECT_EQ(stub->GetJob(context("", std::chrono::seconds(5)).get(), get, &job).error_code(),
              grpc::StatusCode::NOT_FOUND);
    const auto [health, reply] = health_check(daemon.channel(), "", std::chrono::seconds(5));
    EXPECT_TRUE(health.ok()) << health.error_message();
    std::this_thread::sleep_for(100ms);
  }
}

// Waits (up to 10 s, scaled) for `text` in the daemon's log.
void expect_log_line(Daemon& daemon, const std::string& text) {
  const auto deadline = std::chrono::steady_clock::now() + scaled(10s);
  while (daemon.log_text().find(text) == std::string::npos) {
    if (std::chrono::steady_clock::now() > deadline) {
      ADD_FAILURE() << "no \"" << text << "\" in the log:\n" << daemon.log_text();
      return;
    }
    std::this_thread::sleep_for(20ms);
  }
}

TEST(Admission, AHugeValidationLeavesEveryOtherCallAnsweredAndStopsWhenItsClientLeaves) {
  Daemon daemon;
  auto stub = daemon.stub();
  PendingValidation huge(*stub, huge_scenario());
  expect_other_calls_answered(daemon);
  huge.cancel();
  EXPECT_EQ(huge.wait().error_code(), grpc::StatusCode::CANCELLED);
  // The stop reached the lattice's assembly or its Lanczos estimate (the
  // whole validation takes seconds in release, far longer under TSan).
  expect_log_line(daemon, "ValidateScenario of \"small_valid\" stopped after");
  // One admission thread: a small validation after it is answered only once
  // the huge one has stopped, which, cancelled, it does within a z layer of
  // cells or one Lanczos sweep, not after the whole estimate.
  v1::ValidateScenarioRequest small;
  *small.mutable_scenario() = small_scenario();
  v1::ValidationReport report;
  const grpc::Status status =
      stub->ValidateScenario(context("", std::chrono::seconds(10)).get(), small, &report);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_TRUE(report.valid());
  EXPECT_GT(report.derived().result_estimate_bytes(), 0u);
}

TEST(Admission, AValidationLongerThanTheServersLimitIsDeadlineExceeded) {
  TempDir dir;
  Daemon daemon(
      {"-c", write_config(dir.path(), "limits { validation_timeout_seconds: 0.2 }").string()});
  auto stub = daemon.stub();
  PendingValidation huge(*stub, huge_scenario());
  const grpc::Status status = huge.wait();
  EXPECT_EQ(status.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED) << status.error_message();
  EXPECT_EQ(error_reason(huge.context()), "VALIDATION_TIMEOUT");
  EXPECT_NE(status.error_message().find("limits.validation_timeout_seconds"), std::string::npos)
      << status.error_message();
}

TEST(Admission, ValidationsBeyondThePendingLimitAreResourceExhausted) {
  TempDir dir;
  Daemon daemon(
      {"-c", write_config(dir.path(), "limits { admission_threads: 1 max_pending_validations: 1 }")
                 .string()});
  auto stub = daemon.stub();
  std::vector<std::unique_ptr<PendingValidation>> calls;
  for (int i = 0; i < 3; ++i)
    calls.push_back(std::make_unique<PendingValidation>(*stub, huge_scenario()));
  // One runs, one may wait: a call that finds the queue full is answered at
  // once, before the others (which take seconds).
  const auto deadline = std::chrono::steady_clock::now() + scaled(30s);
  PendingValidation* first = nullptr;
  while (!first && std::chrono::steady_clock::now() < deadline) {
    for (auto& call : calls) {
      if (!first && call->done()) first = call.get();
    }
    std::this_thread::sleep_for(10ms);
  }
  ASSERT_NE(first, nullptr) << "no call answered";
  EXPECT_EQ(first->wait().error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED)
      << first->wait().error_message();
  EXPECT_EQ(error_reason(first->context()), "ADMISSION_BUSY");
  for (auto& call : calls) call->cancel();
  // One, or two when the second came before the first had left the queue;
  // never all three (one always runs).
  int busy = 0;
  for (auto& call : calls) {
    busy += call->wait().error_code() == grpc::StatusCode::RESOURCE_EXHAUSTED ? 1 : 0;
  }
  EXPECT_GE(busy, 1);
  EXPECT_LE(busy, 2);
}

TEST(Admission, SigtermDuringAHugeValidationStopsTheDaemonAtOnce) {
  Daemon daemon;
  auto stub = daemon.stub();
  PendingValidation huge(*stub, huge_scenario());
  expect_other_calls_answered(daemon);  // the validation is under way by now
  // The daemon cancels open calls after its 2 s grace; the cancelled
  // validation stops within a layer or a sweep (uncancelled, it would go on
  // for many seconds, minutes under TSan).
  const std::optional<int> code = daemon.stop_within(SIGTERM, 20s);
  ASSERT_TRUE(code.has_value()) << "ldemd still running 20 s (scaled) after SIGTERM:\n"
                                << daemon.log_text();
  EXPECT_EQ(*code, 0) << daemon.log_text();
  EXPECT_NE(huge.wait().error_code(), grpc::StatusCode::OK);
  EXPECT_NE(daemon.log_text().find("ValidateScenario of \"small_valid\" stopped after"),
            std::string::npos)
      << daemon.log_text();
}

TEST(Admission, AResultOverTheServersLimitIsRefusedWithItsEstimate) {
  Daemon daemon({"--max-result-bytes", "1000"});
  auto stub = daemon.stub();
  v1::SubmitJobRequest request;
  *request.mutable_scenario() = small_scenario();
  v1::Job job;
  auto ctx = context();
  const grpc::Status status = stub->SubmitJob(ctx.get(), request, &job);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_EQ(error_reason(*ctx), "OVER_LIMIT");
  EXPECT_NE(status.error_message().find("limits.max_result_bytes"), std::string::npos)
      << status.error_message();
  // The same in ValidateScenario, from the real step count.
  v1::ValidateScenarioRequest validate;
  *validate.mutable_scenario() = small_scenario();
  v1::ValidationReport report;
  auto validate_ctx = context();
  EXPECT_EQ(stub->ValidateScenario(validate_ctx.get(), validate, &report).error_code(),
            grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_EQ(error_reason(*validate_ctx), "OVER_LIMIT");
}

TEST(Admission, MoreThanSixtyFourLabelsAreInvalidArgument) {
  Daemon daemon;
  auto stub = daemon.stub();
  v1::SubmitJobRequest request;
  *request.mutable_scenario() = small_scenario();
  for (int i = 0; i < 65; ++i) (*request.mutable_labels())["k" + std::to_string(i)] = "v";
  v1::Job job;
  const grpc::Status status = stub->SubmitJob(context().get(), request, &job);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(status.error_message().find("labels: at most 64"), std::string::npos)
      << status.error_message();
}

TEST(Admission, AnOwnersStoredBytesAreCappedAndDeletingFreesThem) {
  TempDir dir;
  // The small scenario's records take about 1.5 kB: a few fit in 6 kB.
  Daemon daemon(
      {"-c", write_config(dir.path(), "limits { max_stored_bytes_per_owner: 6000 }").string()});
  auto stub = daemon.stub();
  v1::SubmitJobRequest request;
  *request.mutable_scenario() = small_scenario();
  std::vector<std::string> accepted;
  grpc::Status refused;
  std::string reason;
  for (int i = 0; i < 20; ++i) {
    v1::Job job;
    auto ctx = context();
    const grpc::Status status = stub->SubmitJob(ctx.get(), request, &job);
    if (!status.ok()) {
      refused = status;
      reason = error_reason(*ctx);
      break;
    }
    accepted.push_back(job.job_id());
  }
  ASSERT_FALSE(accepted.empty());
  ASSERT_LT(accepted.size(), 20u) << "never refused";
  EXPECT_EQ(refused.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_EQ(reason, "STORAGE_LIMIT");
  EXPECT_NE(refused.error_message().find("limits.max_stored_bytes_per_owner"), std::string::npos)
      << refused.error_message();
  // Once the first job has ended and is deleted, its bytes are free again.
  wait_for_state(*stub, accepted.front(), v1::Job::SUCCEEDED);
  v1::DeleteJobRequest remove;
  remove.set_job_id(accepted.front());
  v1::DeleteJobResponse removed;
  ASSERT_TRUE(stub->DeleteJob(context().get(), remove, &removed).ok());
  v1::Job again;
  const grpc::Status after = stub->SubmitJob(context().get(), request, &again);
  EXPECT_TRUE(after.ok()) << after.error_message();
}

// Bytes that do not parse as the request message are INVALID_ARGUMENT with
// the method's name (gRPC alone answers UNIMPLEMENTED with no message, as
// for a method that does not exist); a method that does not exist still is.
TEST(Admission, ARequestThatDoesNotParseIsInvalidArgumentNotUnimplemented) {
  Daemon daemon;
  const std::string garbage = "\xff\xff\xff\xff\x0f not protobuf";
  for (const std::string method :
       {"SubmitJob", "ValidateScenario", "GetJob", "ListJobs", "CancelJob", "DeleteJob"}) {
    const RawReply reply = raw_call(daemon.channel(), "/ldem.v1.JobService/" + method, garbage);
    EXPECT_EQ(reply.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << method;
    EXPECT_EQ(reply.reason, "MALFORMED_REQUEST") << method;
    EXPECT_NE(reply.status.error_message().find("/ldem.v1.JobService/" + method), std::string::npos)
        << reply.status.error_message();
  }
  EXPECT_EQ(raw_call(daemon.channel(), "/ldem.v1.JobService/NoSuchMethod", "").status.error_code(),
            grpc::StatusCode::UNIMPLEMENTED);
  // A well-formed request on the same server is answered as ever.
  EXPECT_EQ(raw_call(daemon.channel(), "/ldem.v1.JobService/ListJobs", "").status.error_code(),
            grpc::StatusCode::OK);
}

TEST(Admission, ARequestIdReusedForAnotherRequestIsAlreadyExists) {
  Daemon daemon;
  auto stub = daemon.stub();
  v1::SubmitJobRequest request;
  *request.mutable_scenario() = small_scenario();
  request.set_request_id("3c1f9a2e-reused");
  v1::Job first;  // (the same request again gives it back: job_lifecycle_test)
  ASSERT_TRUE(stub->SubmitJob(context().get(), request, &first).ok());
  for (const auto& change : std::vector<std::function<void(v1::SubmitJobRequest&)>>{
           [](v1::SubmitJobRequest& r) {
             r.mutable_scenario()->mutable_time()->set_end_time(0.04);
           },
           [](v1::SubmitJobRequest& r) { (*r.mutable_labels())["study"] = "x"; },
           [](v1::SubmitJobRequest& r) { r.set_priority(3); }}) {
    v1::SubmitJobRequest other = request;
    change(other);
    v1::Job job;
    auto ctx = context();
    const grpc::Status status = stub->SubmitJob(ctx.get(), other, &job);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::ALREADY_EXISTS) << status.error_message();
    EXPECT_EQ(error_reason(*ctx), "REQUEST_ID_REUSED");
    EXPECT_NE(status.error_message().find(first.job_id()), std::string::npos);
  }
}

TEST(Admission, PriorityOrdersAnOwnersOwnJobsAndOwnersTakeTurns) {
  TempDir dir;
  const fs::path tokens = dir.path() / "tokens";
  const std::string alice = "alice-token-4d2b8f10", bob = "bob-token-a7c3e915";
  std::ofstream(tokens) << alice << " alice\n" << bob << " bob\n";
  fs::permissions(tokens, fs::perms::owner_read | fs::perms::owner_write);
  Daemon daemon({"--tokens-file", tokens.string(), "--concurrency", "1"});
  auto stub = daemon.stub();
  // Alice holds the only slot and queues three jobs at the highest priority;
  // Bob queues one at the default, last.
  const v1::Job running = submit(*stub, long_scenario(), alice);
  wait_for_state(*stub, running.job_id(), v1::Job::RUNNING, 120s, alice);
  std::vector<std::string> alices;
  for (int i = 0; i < 3; ++i) {
    alices.push_back(submit(*stub, small_scenario(), alice, 2147483647).job_id());
  }
  const v1::Job bobs = submit(*stub, small_scenario(), bob);
  v1::CancelJobRequest cancel;
  cancel.set_job_id(running.job_id());
  v1::Job cancelled;
  ASSERT_TRUE(stub->CancelJob(context(alice).get(), cancel, &cancelled).ok());
  const v1::Job bob_done = wait_for_state(*stub, bobs.job_id(), v1::Job::SUCCEEDED, 120s, bob);
  // Alice was served last, so Bob's job goes first, before any of hers.
  for (const std::string& id : alices) {
    const v1::Job job = wait_for_state(*stub, id, v1::Job::SUCCEEDED, 120s, alice);
    EXPECT_GT(google::protobuf::util::TimeUtil::TimestampToNanoseconds(job.start_time()),
              google::protobuf::util::TimeUtil::TimestampToNanoseconds(bob_done.start_time()))
        << "alice's " << id << " started before bob's job";
  }
}

}  // namespace
}  // namespace ldem::testing
