// SPDX-License-Identifier: Apache-2.0
// The job service end to end against a real ldemd: submit, watch, fetch,
// idempotent submit, pagination, cancel, delete, validation and the error
// cases (bad and oversize scenarios, unknown ids).
#include "daemon_harness.hpp"

namespace ldem::testing {
namespace {

TEST(JobLifecycle, SubmitWatchFetchGivesTheServersFileByteForByteAndItOpensInH5pyAndH5dump) {
  Daemon daemon;
  auto stub = daemon.stub();
  const v1::Job job = submit(*stub, small_scenario());
  ASSERT_FALSE(job.job_id().empty());
  EXPECT_EQ(job.state(), v1::Job::QUEUED);
  EXPECT_EQ(job.nodes(), 351u);
  EXPECT_EQ(job.bars(), 1790u);

  const Watched w = watch(*stub, job.job_id());
  ASSERT_TRUE(w.status.ok()) << w.status.error_message();
  ASSERT_GE(w.events.size(), 4u);
  // Sequences 1, 2, ... without gaps; QUEUED, RUNNING, ..., SUCCEEDED, outcome last.
  for (std::size_t i = 0; i < w.events.size(); ++i) EXPECT_EQ(w.events[i].sequence(), i + 1);
  EXPECT_EQ(w.events[0].state_change().state(), v1::Job::QUEUED);
  EXPECT_EQ(w.events[1].state_change().state(), v1::Job::RUNNING);
  EXPECT_EQ(w.events[1].state_change().attempt(), 1);
  ASSERT_TRUE(w.events.back().has_outcome());
  EXPECT_EQ(w.events.back().outcome().state(), v1::Job::SUCCEEDED);
  int progress = 0, energy = 0;
  std::uint64_t last_step = 0;
  for (const auto& e : w.events) {
    if (e.has_progress()) {
      ++progress;
      EXPECT_GT(e.progress().step(), last_step);
      last_step = e.progress().step();
    }
    if (e.has_energy()) ++energy;
  }
  EXPECT_GE(progress, 1);
  EXPECT_EQ(last_step, 79u);  // the final progress report is the last step
  EXPECT_GT(energy, 10);

  const auto done = get_job(*stub, job.job_id());
  ASSERT_TRUE(done);
  EXPECT_EQ(done->state(), v1::Job::SUCCEEDED);
  EXPECT_EQ(done->attempt(), 1);
  EXPECT_TRUE(done->has_start_time() && done->has_end_time());
  const std::string on_server_hash =
      to_hex(sha256_of_file(daemon.data_dir() / "results" / (job.job_id() + ".h5")).value());
  EXPECT_EQ(done->result().sha256(), on_server_hash);

  const Fetched f = fetch(*stub, job.job_id());
  ASSERT_TRUE(f.status.ok()) << f.status.error_message();
  EXPECT_EQ(f.data.size(), done->result().size_bytes());
  EXPECT_EQ(f.total_size, done->result().size_bytes());
  EXPECT_EQ(f.sha256, on_server_hash);
  const fs::path local = daemon.data_dir() / "fetched.h5";
  EXPECT_EQ(write_file(local, f.data), on_server_hash);
  EXPECT_EQ(shell("/usr/bin/python3 -c \"import h5py, sys; f = h5py.File(sys.argv[1], 'r'); "
                  "assert f['probes/A/displacement'].shape[0] > 10; "
                  "assert f['run'].attrs['steps'] == 79\" " +
                  local.string()),
            0);
  EXPECT_EQ(shell("h5dump -H " + local.string() + " > /dev/null"), 0);
}

TEST(JobLifecycle, TheSameRequestIdTwiceGivesTheSameJob) {
  Daemon daemon;
  auto stub = daemon.stub();
  v1::SubmitJobRequest request;
  *request.mutable_scenario() = small_scenario();
  request.set_request_id("0b7e0c1e-5f0e-4a55-9a0e-3f1b2b7c9d11");
  v1::Job first, second;
  ASSERT_TRUE(stub->SubmitJob(context().get(), request, &first).ok());
  ASSERT_TRUE(stub->SubmitJob(context().get(), request, &second).ok());
  EXPECT_EQ(first.job_id(), second.job_id());
  request.set_request_id("another");
  v1::Job third;
  ASSERT_TRUE(stub->SubmitJob(context().get(), request, &third).ok());
  EXPECT_NE(third.job_id(), first.job_id());
  v1::ListJobsRequest list;
  v1::ListJobsResponse all;
  ASSERT_TRUE(stub->ListJobs(context().get(), list, &all).ok());
  EXPECT_EQ(all.jobs_size(), 2);
}

TEST(JobLifecycle, ListPagesThroughMoreJobsThanAPageNewestFirstWithFilters) {
  Daemon daemon({"--concurrency", "1"});
  auto stub = daemon.stub();
  // A long job holds the only worker so that the others stay QUEUED.
  const v1::Job blocker = submit(*stub, long_scenario());
  std::vector<std::string> ids;
  for (int i = 0; i < 7; ++i) {
    v1::SubmitJobRequest request;
    *request.mutable_scenario() = small_scenario();
    (*request.mutable_labels())["parity"] = i % 2 ? "odd" : "even";
    v1::Job job;
    ASSERT_TRUE(stub->SubmitJob(context().get(), request, &job).ok());
    ids.push_back(job.job_id());
  }
  std::vector<std::string> seen;
  std::string token;
  int pages = 0;
  do {
    v1::ListJobsRequest request;
    request.set_page_size(3);
    request.set_page_token(token);
    v1::ListJobsResponse page;
    ASSERT_TRUE(stub->ListJobs(context().get(), request, &page).ok());
    EXPECT_LE(page.jobs_size(), 3);
    for (const auto& j : page.jobs()) seen.push_back(j.job_id());
    token = page.next_page_token();
    ++pages;
  } while (!token.empty() && pages < 10);
  EXPECT_EQ(pages, 3);  // 8 jobs, 3 per page
  std::vector<std::string> expected(ids.rbegin(), ids.rend());
  expected.push_back(blocker.job_id());
  EXPECT_EQ(seen, expected);

  v1::ListJobsRequest odd;
  (*odd.mutable_labels())["parity"] = "odd";
  odd.set_page_size(2);
  v1::ListJobsResponse odd_page;
  ASSERT_TRUE(stub->ListJobs(context().get(), odd, &odd_page).ok());
  ASSERT_EQ(odd_page.jobs_size(), 2);
  EXPECT_EQ(odd_page.jobs(0).job_id(), ids[5]);
  EXPECT_EQ(odd_page.jobs(1).job_id(), ids[3]);
  // The token belongs to the label filter: used without it, it is refused.
  v1::ListJobsRequest mismatched;
  mismatched.set_page_token(odd_page.next_page_token());
  v1::ListJobsResponse ignored;
  auto ctx = context();
  const grpc::Status refused = stub->ListJobs(ctx.get(), mismatched, &ignored);
  EXPECT_EQ(refused.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(refused.error_message().find("page_token"), std::string::npos);

  v1::ListJobsRequest queued;
  queued.set_state(v1::Job::QUEUED);
  v1::ListJobsResponse queued_page;
  ASSERT_TRUE(stub->ListJobs(context().get(), queued, &queued_page).ok());
  EXPECT_EQ(queued_page.jobs_size(), 7);
  v1::CancelJobRequest cancel;
  cancel.set_job_id(blocker.job_id());
  v1::Job cancelled;
  EXPECT_TRUE(stub->CancelJob(context().get(), cancel, &cancelled).ok());
}

TEST(JobLifecycle, CancelOfAQueuedJobIsImmediateAndOfARunningJobStopsItWithinASecond) {
  Daemon daemon({"--concurrency", "1"});
  auto stub = daemon.stub();
  const v1::Job running = submit(*stub, long_scenario(20));
  const v1::Job queued = submit(*stub, small_scenario());
  wait_for_step(*stub, running.job_id(), 10);

  v1::CancelJobRequest request;
  request.set_job_id(queued.job_id());
  v1::Job after;
  ASSERT_TRUE(stub->CancelJob(context().get(), request, &after).ok());
  EXPECT_EQ(after.state(), v1::Job::CANCELLED);

  request.set_job_id(running.job_id());
  const auto asked = std::chrono::steady_clock::now();
  ASSERT_TRUE(stub->CancelJob(context().get(), request, &after).ok());
  EXPECT_TRUE(after.cancel_requested());
  const v1::Job stopped = wait_for_state(*stub, running.job_id(), v1::Job::CANCELLED, 10s);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - asked).count();
  EXPECT_LT(seconds, (kUnderTsan ? 5.0 : 1.0) * time_scale());
  EXPECT_LT(stopped.progress().step(), stopped.progress().total_steps());
  const Watched w = watch(*stub, running.job_id());
  ASSERT_TRUE(w.status.ok()) << w.status.error_code() << " " << w.status.error_message();
  ASSERT_FALSE(w.events.empty());
  ASSERT_TRUE(w.events.back().has_outcome());
  EXPECT_EQ(w.events.back().outcome().state(), v1::Job::CANCELLED);

  // A job already ended cannot be cancelled again.
  auto ctx = context();
  const grpc::Status again = stub->CancelJob(ctx.get(), request, &after);
  EXPECT_EQ(again.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_NE(again.error_message().find("CANCELLED"), std::string::npos);
  // No result, and no file left behind.
  EXPECT_FALSE(fs::exists(daemon.data_dir() / "results" / (running.job_id() + ".h5")));
  const Fetched f = fetch(*stub, running.job_id());
  EXPECT_EQ(f.status.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
}

TEST(JobLifecycle, DeleteRemovesTheJobItsEventsAndItsResult) {
  Daemon daemon;
  auto stub = daemon.stub();
  const v1::Job job = submit(*stub, small_scenario());
  wait_for_state(*stub, job.job_id(), v1::Job::SUCCEEDED);
  const fs::path result = daemon.data_dir() / "results" / (job.job_id() + ".h5");
  EXPECT_TRUE(fs::exists(result));
  v1::DeleteJobRequest request;
  request.set_job_id(job.job_id());
  v1::DeleteJobResponse response;
  ASSERT_TRUE(stub->DeleteJob(context().get(), request, &response).ok());
  EXPECT_FALSE(fs::exists(result));
  EXPECT_FALSE(get_job(*stub, job.job_id()));
  EXPECT_EQ(watch(*stub, job.job_id()).status.error_code(), grpc::StatusCode::NOT_FOUND);
  auto ctx = context();
  EXPECT_EQ(stub->DeleteJob(ctx.get(), request, &response).error_code(),
            grpc::StatusCode::NOT_FOUND);

  // A running job is stopped first.
  const v1::Job running = submit(*stub, long_scenario(20));
  wait_for_step(*stub, running.job_id(), 10);
  request.set_job_id(running.job_id());
  ASSERT_TRUE(stub->DeleteJob(context().get(), request, &response).ok());
  EXPECT_FALSE(get_job(*stub, running.job_id()));
}

TEST(JobLifecycle, ABadScenarioIsInvalidArgumentWithEveryFieldPathAndAReportInTheTrailer) {
  Daemon daemon;
  auto stub = daemon.stub();
  v1::Scenario bad = small_scenario();
  bad.mutable_domain()->set_cell_size(-0.5);
  bad.mutable_materials(0)->set_density(0);
  v1::SubmitJobRequest request;
  *request.mutable_scenario() = bad;
  v1::Job job;
  auto ctx = context();
  const grpc::Status status = stub->SubmitJob(ctx.get(), request, &job);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(status.error_message().find("domain.cell_size"), std::string::npos);
  EXPECT_NE(status.error_message().find("materials[0].density"), std::string::npos);
  EXPECT_EQ(error_reason(*ctx), "INVALID_SCENARIO");
  const auto& trailers = ctx->GetServerTrailingMetadata();
  const auto it = trailers.find("ldem-validation-report-bin");
  ASSERT_NE(it, trailers.end());
  v1::ValidationReport report;
  ASSERT_TRUE(report.ParseFromArray(it->second.data(), int(it->second.size())));
  EXPECT_FALSE(report.valid());
  std::vector<std::string> fields;
  for (const auto& p : report.problems()) fields.push_back(p.field());
  EXPECT_NE(std::find(fields.begin(), fields.end(), "domain.cell_size"), fields.end());
  EXPECT_NE(std::find(fields.begin(), fields.end(), "materials[0].density"), fields.end());

  // No scenario at all.
  auto empty_ctx = context();
  const grpc::Status empty = stub->SubmitJob(empty_ctx.get(), v1::SubmitJobRequest{}, &job);
  EXPECT_EQ(empty.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(empty.error_message().find("scenario"), std::string::npos);

  // Nothing was stored.
  v1::ListJobsResponse all;
  ASSERT_TRUE(stub->ListJobs(context().get(), v1::ListJobsRequest{}, &all).ok());
  EXPECT_EQ(all.jobs_size(), 0);
}

TEST(JobLifecycle, AScenarioOverTheServersLimitsIsResourceExhaustedWithEstimateAndLimit) {
  Daemon daemon({"--max-nodes", "300", "--max-queued-per-owner", "1"});
  auto stub = daemon.stub();
  v1::SubmitJobRequest request;
  *request.mutable_scenario() = small_scenario();  // 351 nodes
  v1::Job job;
  auto ctx = context();
  const grpc::Status status = stub->SubmitJob(ctx.get(), request, &job);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_NE(status.error_message().find("351"), std::string::npos) << status.error_message();
  EXPECT_NE(status.error_message().find("300"), std::string::npos) << status.error_message();
  EXPECT_EQ(error_reason(*ctx), "OVER_LIMIT");

  Daemon memory({"--max-memory-bytes", "1000"});
  auto memory_stub = memory.stub();
  auto memory_ctx = context();
  const grpc::Status memory_status = memory_stub->SubmitJob(memory_ctx.get(), request, &job);
  EXPECT_EQ(memory_status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_NE(memory_status.error_message().find("limit is 1000 bytes"), std::string::npos)
      << memory_status.error_message();

  // The per-owner queue limit.
  Daemon queue({"--max-queued-per-owner", "1", "--concurrency", "1"});
  auto queue_stub = queue.stub();
  // The first job must have left the queue before the second comes, or the
  // second meets the limit itself (seen on a loaded machine).
  const v1::Job running = submit(*queue_stub, long_scenario());
  wait_for_state(*queue_stub, running.job_id(), v1::Job::RUNNING);
  const v1::Job waiting = submit(*queue_stub, small_scenario());
  wait_for_state(*queue_stub, waiting.job_id(), v1::Job::QUEUED);
  auto queue_ctx = context();
  const grpc::Status full = queue_stub->SubmitJob(queue_ctx.get(), request, &job);
  EXPECT_EQ(full.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_EQ(error_reason(*queue_ctx), "QUEUE_LIMIT");
}

TEST(JobLifecycle, UnknownJobIdsAreNotFoundForEveryCall) {
  Daemon daemon;
  auto stub = daemon.stub();
  const std::string id = "00000000000000000000000000000000";
  v1::Job job;
  {
    v1::GetJobRequest r;
    r.set_job_id(id);
    auto ctx = context();
    const grpc::Status s = stub->GetJob(ctx.get(), r, &job);
    EXPECT_EQ(s.error_code(), grpc::StatusCode::NOT_FOUND);
    EXPECT_NE(s.error_message().find(id), std::string::npos);
    EXPECT_EQ(error_reason(*ctx), "JOB_NOT_FOUND");
  }
  {
    v1::CancelJobRequest r;
    r.set_job_id(id);
    EXPECT_EQ(stub->CancelJob(context().get(), r, &job).error_code(), grpc::StatusCode::NOT_FOUND);
  }
  {
    v1::DeleteJobRequest r;
    r.set_job_id(id);
    v1::DeleteJobResponse response;
    EXPECT_EQ(stub->DeleteJob(context().get(), r, &response).error_code(),
              grpc::StatusCode::NOT_FOUND);
  }
  EXPECT_EQ(watch(*stub, id).status.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_EQ(fetch(*stub, id).status.error_code(), grpc::StatusCode::NOT_FOUND);
  {
    v1::GetJobRequest r;  // empty id
    EXPECT_EQ(stub->GetJob(context().get(), r, &job).error_code(),
              grpc::StatusCode::INVALID_ARGUMENT);
  }
}

TEST(JobLifecycle, ValidateScenarioReportsDerivedQuantitiesOrProblemsAndStoresNothing) {
  Daemon daemon;
  auto stub = daemon.stub();
  v1::ValidateScenarioRequest request;
  *request.mutable_scenario() = small_scenario();
  v1::ValidationReport report;
  ASSERT_TRUE(stub->ValidateScenario(context().get(), request, &report).ok());
  EXPECT_TRUE(report.valid());
  EXPECT_EQ(report.derived().nodes(), 351u);
  EXPECT_EQ(report.derived().bars(), 1790u);
  EXPECT_EQ(report.derived().steps(), 79u);
  EXPECT_NE(report.summary().find("351"), std::string::npos);

  request.mutable_scenario()->mutable_time()->set_end_time(-1);
  ASSERT_TRUE(stub->ValidateScenario(context().get(), request, &report).ok());
  EXPECT_FALSE(report.valid());
  ASSERT_GE(report.problems_size(), 1);
  EXPECT_EQ(report.problems(0).field(), "time.end_time");
  v1::ListJobsResponse all;
  ASSERT_TRUE(stub->ListJobs(context().get(), v1::ListJobsRequest{}, &all).ok());
  EXPECT_EQ(all.jobs_size(), 0);
}

TEST(JobLifecycle, FetchInterruptedHalfWayAndResumedFromItsOffsetGivesTheIdenticalFile) {
  TempDir config_dir;
  const fs::path config = config_dir.path() / "ldemd.textproto";
  std::ofstream(config)
      << "# small chunks, so that a fetch has a half way\nfetch_chunk_bytes: 16384\n";
  Daemon daemon({"--config", config.string()});
  auto stub = daemon.stub();
  const v1::Job job = submit(*stub, small_scenario());
  const v1::Job done = wait_for_state(*stub, job.job_id(), v1::Job::SUCCEEDED);
  const std::uint64_t size = done.result().size_bytes();
  ASSERT_GT(size, 4 * 16384u);

  // Read chunks until half the file is here, then drop the stream.
  std::string first;
  {
    v1::FetchResultRequest request;
    request.set_job_id(job.job_id());
    auto ctx = context();
    auto reader = stub->FetchResult(ctx.get(), request);
    v1::ResultChunk chunk;
    while (first.size() < size / 2 && reader->Read(&chunk)) {
      EXPECT_LE(chunk.data().size(), 16384u);
      first += chunk.data();
    }
    ctx->TryCancel();
    while (reader->Read(&chunk)) {
    }
    EXPECT_EQ(reader->Finish().error_code(), grpc::StatusCode::CANCELLED);
  }
  ASSERT_LT(first.size(), size);
  const Fetched rest = fetch(*stub, job.job_id(), first.size());
  ASSERT_TRUE(rest.status.ok()) << rest.status.error_message();
  EXPECT_EQ(first.size() + rest.data.size(), size);
  EXPECT_EQ(write_file(daemon.data_dir() / "resumed.h5", first + rest.data),
            done.result().sha256());

  // Past the end is OUT_OF_RANGE; exactly at the end is an empty, successful fetch.
  EXPECT_EQ(fetch(*stub, job.job_id(), size + 1).status.error_code(),
            grpc::StatusCode::OUT_OF_RANGE);
  const Fetched at_end = fetch(*stub, job.job_id(), size);
  EXPECT_TRUE(at_end.status.ok());
  EXPECT_TRUE(at_end.data.empty());
  EXPECT_EQ(at_end.sha256, done.result().sha256());
}

TEST(JobLifecycle, HealthCheckingAnswersServing) {
  Daemon daemon;
  for (const std::string service : {"", "ldem.v1.JobService"}) {
    const auto [status, reply] = health_check(daemon.channel(), service);
    ASSERT_TRUE(status.ok()) << "service \"" << service << "\": " << status.error_message();
    EXPECT_EQ(reply, std::string("\x08\x01", 2)) << "service \"" << service << "\"";
  }
  EXPECT_EQ(health_check(daemon.channel(), "ldem.v1.NoSuchService").first.error_code(),
            grpc::StatusCode::NOT_FOUND);
}

TEST(JobLifecycle, ServerReflectionListsTheJobServiceAndHealth) {
  Daemon daemon;
  // A raw ServerReflectionRequest{list_services: ""} (field 7) from Python's
  // grpcio; the reply names every service.
  const std::string script =
      "import grpc, sys\n"
      "ch = grpc.insecure_channel('127.0.0.1:" +
      std::to_string(daemon.port()) +
      "')\n"
      "call = ch.stream_stream('/grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo',"
      " request_serializer=lambda x: x, response_deserializer=lambda x: x)\n"
      "reply = next(iter(call(iter([b'\\x3a\\x00']), timeout=10)))\n"
      "sys.exit(0 if b'ldem.v1.JobService' in reply and b'grpc.health.v1.Health' in reply else "
      "1)\n";
  const fs::path path = daemon.data_dir() / "reflection.py";
  std::ofstream(path) << script;
  EXPECT_EQ(shell("/usr/bin/python3 " + path.string()), 0);
}

TEST(JobLifecycle, TheMetricsEndpointCountsJobsByStateAndSteps) {
  std::random_device rd;
  const int port = 20000 + int(rd() % 30000);
  Daemon daemon({"--metrics-port", std::to_string(port)});
  auto stub = daemon.stub();
  const v1::Job job = submit(*stub, small_scenario());
  wait_for_state(*stub, job.job_id(), v1::Job::SUCCEEDED);
  // The gauges are refreshed about every second: read until they show the
  // job (or a deadline scaled by the machine's load passes).
  const fs::path out = daemon.data_dir() / "metrics.txt";
  std::string text;
  const auto deadline = std::chrono::steady_clock::now() + scaled(30s);
  do {
    std::this_thread::sleep_for(250ms);
    ASSERT_EQ(shell("/usr/bin/python3 -c \"import urllib.request, sys; "
                    "open(sys.argv[2], 'wb').write(urllib.request.urlopen("
                    "'http://127.0.0.1:' + sys.argv[1] + '/metrics', timeout=10).read())\" " +
                    std::to_string(port) + " " + out.string()),
              0);
    std::ifstream in(out);
    text.assign(std::istreambuf_iterator<char>(in), {});
  } while (text.find("ldem_jobs{state=\"succeeded\"} 1") == std::string::npos &&
           std::chrono::steady_clock::now() < deadline);
  EXPECT_NE(text.find("ldem_jobs{state=\"succeeded\"} 1"), std::string::npos) << text;
  EXPECT_NE(text.find("ldem_queue_length 0"), std::string::npos) << text;
  EXPECT_NE(text.find("ldem_simulated_steps_total 79"), std::string::npos) << text;
  EXPECT_NE(text.find("ldem_job_duration_seconds_count{state=\"succeeded\"} 1"), std::string::npos)
      << text;
}

}  // namespace
}  // namespace ldem::testing
