// SPDX-License-Identifier: Apache-2.0
// `ldemctl watch JOB`: the job's progress, energies and end, live; reconnects
// by itself when the daemon restarts.
#include "commands/watch.hpp"

#include <cstdio>

#include "commands/scenario_input.hpp"
#include "common/json.hpp"
#include "exit_codes.hpp"
#include "io/xdmf_sidecar.hpp"
#include "remote/job_follower.hpp"
#include "remote/job_format.hpp"
#include "remote/job_id.hpp"
#include "remote/remote_command.hpp"
#include "remote/result_download.hpp"
#include "render/job_event_display.hpp"

namespace ldem::cli {
namespace {

int exit_code_for_state(v1::Job::State state) {
  switch (state) {
    case v1::Job::SUCCEEDED:
      return kExitOk;
    case v1::Job::FAILED:
      return kExitJobFailed;
    case v1::Job::CANCELLED:
      return kExitCancelled;
    default:
      return kExitError;
  }
}

}  // namespace

void add_watch_options(CLI::App& cmd, WatchOptions& options) {
  cmd.add_option("--fetch", options.fetch,
                 "When the job succeeds, download its result to FILE, or into DIR as "
                 "<scenario name>.h5")
      ->type_name("FILE|DIR")
      ->each([&options](const std::string&) { options.fetch_requested = true; });
  cmd.add_option("--retry-for", options.retry_for,
                 "Keep reconnecting this long when the connection drops (e.g. 30s, 10m)")
      ->capture_default_str();
}

int watch_job(Connection& connection, const WatchOptions& options, const GlobalOptions& global) {
  int exit_code = kExitOk;
  const auto retry_for = parse_duration(options.retry_for);
  if (!retry_for.ok()) {
    std::fprintf(stderr, "error: --retry-for: %s\n", retry_for.status().message().c_str());
    return kExitUsage;
  }
  JobEventDisplay display(options.job_id, stderr, global.quiet, global.json());
  FollowOptions follow;
  follow.from_sequence = options.from_sequence;
  follow.retry_for = retry_for.value();
  const FollowResult result = follow_job(connection, options.job_id, display, follow);
  display.finish();
  if (!result.outcome) {
    report(*result.error, global, exit_code);
    return exit_code;
  }
  if (options.fetch_requested && result.outcome->state() == v1::Job::SUCCEEDED) {
    auto context = connection.unary_context();
    v1::GetJobRequest request;
    request.set_job_id(options.job_id);
    v1::Job job;
    const grpc::Status status = connection.jobs().GetJob(context.get(), request, &job);
    if (!status.ok()) {
      report(connection.explain(status, *context), global, exit_code);
      return exit_code;
    }
    return fetch_result(connection, job, options.fetch, retry_for.value(), global);
  }
  return exit_code_for_state(result.outcome->state());
}

int fetch_result(Connection& connection, const v1::Job& job, const std::string& given,
                 std::chrono::milliseconds retry_for, const GlobalOptions& global) {
  int exit_code = kExitOk;
  RemoteError not_ready;
  not_ready.code = "FAILED_PRECONDITION";
  switch (job.state()) {
    case v1::Job::SUCCEEDED:
      if (!job.result().expired()) break;
      not_ready.exit_code = kExitNotFound;
      not_ready.message =
          "the result of job " + job.job_id() + " was removed by the server's retention policy";
      report(not_ready, global, exit_code);
      return exit_code;
    case v1::Job::FAILED:
      not_ready.exit_code = kExitJobFailed;
      not_ready.message = "job " + job.job_id() +
                          " FAILED, so it has no result: " + job.failure().reason() + ": " +
                          job.failure().message();
      report(not_ready, global, exit_code);
      return exit_code;
    case v1::Job::CANCELLED:
      not_ready.exit_code = kExitCancelled;
      not_ready.message = "job " + job.job_id() + " was CANCELLED, so it has no result";
      report(not_ready, global, exit_code);
      return exit_code;
    default:
      not_ready.exit_code = kExitError;
      not_ready.message = "job " + job.job_id() + " is " + state_name(job.state()) +
                          "; its result is not ready yet (`ldemctl watch " + job.job_id() +
                          " --fetch DIR` waits for it)";
      report(not_ready, global, exit_code);
      return exit_code;
  }
  const auto target = result_path_for(job, given);
  TransferDisplay display(stderr, global.quiet || global.json(), target.filename().string());
  const DownloadResult result = download_result(connection, job, target, display, retry_for);
  if (!result.download) {
    report(result.error, global, exit_code);
    return exit_code;
  }
  const Download& d = *result.download;
  // The sidecar that opens the result in ParaView, written here from the
  // verified file (the server's copy names its own directory's file).
  const Status sidecar = write_xdmf_sidecar(d.path);
  if (!sidecar.ok()) {
    std::fprintf(stderr, "warning: no XDMF sidecar: %s\n", sidecar.message().c_str());
  }
  if (global.json()) {
    const std::string json =
        JsonObject()
            .boolean("ok", true)
            .string("job_id", job.job_id())
            .string("path", d.path.string())
            .integer("size_bytes", d.size_bytes)
            .string("sha256", d.sha256)
            .integer("resumed_from", d.resumed_from)
            .number("wall_seconds", d.wall_seconds, "%.6g")
            .string("xdmf", sidecar.ok() ? xdmf_sidecar_path(d.path).string() : "")
            .str();
    std::printf("%s\n", json.c_str());
  } else if (!global.quiet) {
    std::fprintf(
        stderr, "wrote %s (%s, SHA-256 verified%s%s)\n", d.path.c_str(),
        format_bytes(double(d.size_bytes)).c_str(),
        d.resumed_from ? (", resumed at byte " + std::to_string(d.resumed_from)).c_str() : "",
        d.replaced ? ", replacing the file that was there" : "");
    if (sidecar.ok()) {
      std::fprintf(stderr, "wrote %s (open it in ParaView)\n", xdmf_sidecar_path(d.path).c_str());
    }
  }
  return kExitOk;
}

void add_watch_command(CLI::App& app, const GlobalOptions& global, int& exit_code) {
  auto options = std::make_shared<WatchOptions>();
  CLI::App* cmd = app.add_subcommand(
      "watch", "Follow a job live: progress, ETA and energies, to its end (exit 0/5/6)");
  cmd->footer(
      "Shows a progress bar on a terminal, plain timestamped lines otherwise; -o json prints\n"
      "each event as one line of JSON. Reconnects by itself when the daemon restarts, without\n"
      "losing events. Exit 0 when the job SUCCEEDED, 5 FAILED, 6 CANCELLED.\n\n"
      "Example:\n  ldemctl watch 7f3c2a1e --fetch results/");
  cmd->add_option("job", options->job_id, "Job id, or any unique prefix of it")->required();
  add_watch_options(*cmd, *options);
  cmd->add_option("--from-sequence", options->from_sequence,
                  "Start at this event (events are numbered 1, 2, ...)")
      ->capture_default_str();
  cmd->callback([options, &global, &exit_code] {
    auto connection = connect(global, exit_code);
    if (!connection) return;
    if (!resolve_job_id(*connection, options->job_id, global, exit_code)) return;
    exit_code = watch_job(*connection, *options, global);
  });
}

}  // namespace ldem::cli
