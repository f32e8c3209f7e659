// SPDX-License-Identifier: Apache-2.0
// `ldemctl cancel JOB`: stop a queued or running job (best-effort; the job and
// its record stay, unlike `delete`).
#include <cstdio>

#include "commands/watch.hpp"
#include "exit_codes.hpp"
#include "remote/job_format.hpp"
#include "remote/job_id.hpp"
#include "remote/remote_command.hpp"

namespace ldem::cli {
namespace {

struct CancelOptions {
  std::string job_id;
  bool wait = false;
};

}  // namespace

void add_cancel_command(CLI::App& app, const GlobalOptions& global, int& exit_code) {
  auto options = std::make_shared<CancelOptions>();
  CLI::App* cmd = app.add_subcommand("cancel", "Cancel a queued or running job");
  cmd->footer(
      "A queued job is CANCELLED at once; a running one stops within about a second.\n"
      "Cancelling a job that has already ended is an error (exit 1).\n\n"
      "Examples:\n  ldemctl cancel 7f3c2a1e\n  ldemctl cancel 7f3c2a1e --wait");
  cmd->add_option("job", options->job_id, "Job id, or any unique prefix of it")->required();
  cmd->add_flag("--wait", options->wait, "Wait until the job has stopped");
  cmd->callback([options, &global, &exit_code] {
    auto connection = connect(global, exit_code);
    if (!connection) return;
    if (!resolve_job_id(*connection, options->job_id, global, exit_code)) return;
    auto context = connection->unary_context();
    v1::CancelJobRequest request;
    request.set_job_id(options->job_id);
    v1::Job job;
    const grpc::Status status = connection->jobs().CancelJob(context.get(), request, &job);
    if (!status.ok()) {
      report(connection->explain(status, *context), global, exit_code);
      return;
    }
    exit_code = kExitOk;
    if (options->wait && job.state() != v1::Job::CANCELLED) {
      GlobalOptions quiet = global;
      quiet.quiet = true;
      quiet.format = "table";
      WatchOptions watch;
      watch.job_id = job.job_id();
      const int watched = watch_job(*connection, watch, quiet);
      if (watched != kExitCancelled && watched != kExitOk && watched != kExitJobFailed) {
        exit_code = watched;
        return;
      }
      auto again = connection->unary_context();
      v1::GetJobRequest get;
      get.set_job_id(job.job_id());
      const grpc::Status got = connection->jobs().GetJob(again.get(), get, &job);
      if (!got.ok()) {
        report(connection->explain(got, *again), global, exit_code);
        return;
      }
    }
    if (global.json()) {
      std::printf("%s\n", to_json_line(job).c_str());
    } else if (!global.quiet) {
      const bool stopping = job.state() != v1::Job::CANCELLED;
      std::printf(
          "job %s %s\n", job.job_id().c_str(),
          stopping ? "is stopping (cancel requested)" : ("is " + state_name(job.state())).c_str());
    }
  });
}

}  // namespace ldem::cli
