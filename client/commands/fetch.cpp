// SPDX-License-Identifier: Apache-2.0
// `ldemctl fetch JOB [FILE|DIR]`: download a job's result, resumable, checked.
#include <map>
#include <utility>
#include <vector>

#include "commands/watch.hpp"
#include "exit_codes.hpp"
#include "remote/job_id.hpp"
#include "remote/job_listing.hpp"
#include "remote/remote_command.hpp"

namespace ldem::cli {
namespace {

struct FetchOptions {
  std::string job_id;
  std::string output;
  std::string retry_for = "5m";
  std::vector<std::string> labels;
};

// `fetch --label k=v DIR`: each matching result into DIR, as <scenario
// name>.h5, or <scenario name>-<8 digits of the id>.h5 where names repeat.
int fetch_labelled(Connection& connection, const FetchOptions& o,
                   std::chrono::milliseconds retry_for, const GlobalOptions& global) {
  int exit_code = kExitOk;
  v1::ListJobsRequest request;
  request.set_state(v1::Job::SUCCEEDED);
  request.set_page_size(1000);
  if (!parse_labels(o.labels, *request.mutable_labels())) return kExitUsage;
  const auto listed = list_jobs(connection, request, 0, global, exit_code);
  if (!listed) return exit_code;
  const std::vector<v1::Job>& jobs = *listed;
  if (jobs.empty()) {
    RemoteError none;
    none.exit_code = kExitNotFound;
    none.code = "NOT_FOUND";
    none.message = "no SUCCEEDED job of yours has the labels asked for";
    report(none, global, exit_code);
    return exit_code;
  }
  std::map<std::string, int> uses;
  for (const v1::Job& job : jobs) ++uses[job.scenario_name()];
  std::string dir = o.output.empty() ? std::string(".") : o.output;
  if (dir.back() != '/') dir += '/';
  for (const v1::Job& job : jobs) {
    const std::string path = uses[job.scenario_name()] > 1 ? dir + job.scenario_name() + "-" +
                                                                 job.job_id().substr(0, 8) + ".h5"
                                                           : dir;
    const int code = fetch_result(connection, job, path, retry_for, global);
    if (code != kExitOk && exit_code == kExitOk) exit_code = code;
  }
  return exit_code;
}

}  // namespace

void add_fetch_command(CLI::App& app, const GlobalOptions& global, int& exit_code) {
  auto options = std::make_shared<FetchOptions>();
  CLI::App* cmd = app.add_subcommand("fetch", "Download a job's result file (HDF5)");
  cmd->footer(
      "The file is written as FILE.partial and renamed to FILE only once complete and its\n"
      "SHA-256 matches the server's; an interrupted fetch resumes from the .partial bytes.\n"
      "The XDMF sidecar <name>.xmf (for ParaView) is written beside it.\n\n"
      "Examples:\n"
      "  ldemctl fetch 7f3c2a1e                  # ./<scenario name>.h5\n"
      "  ldemctl fetch 7f3c results/\n"
      "  ldemctl -o json fetch 7f3c2a1e --out results/sim1.h5\n"
      "  ldemctl fetch --label study=wall results/wall/  # every SUCCEEDED job labelled so");
  cmd->add_option("job", options->job_id, "Job id, or any unique prefix of it");
  cmd->add_option("--label", options->labels,
                  "Fetch every SUCCEEDED job with this label (key=value; repeat for all of "
                  "several) into the directory PATH")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);  // each --label one pair: the directory follows
  CLI::Option* positional =
      cmd->add_option("path", options->output,
                      "File to write, or a directory to write <scenario name>.h5 into")
          ->type_name("FILE|DIR");
  cmd->add_option("--out", options->output, "The same as PATH")
      ->type_name("FILE|DIR")
      ->excludes(positional);
  cmd->add_option("--retry-for", options->retry_for,
                  "Keep resuming a broken download this long (e.g. 30s, 10m)")
      ->capture_default_str();
  cmd->callback([options, &global, &exit_code] {
    const auto retry_for = parse_duration(options->retry_for);
    if (!retry_for.ok()) {
      std::fprintf(stderr, "error: --retry-for: %s\n", retry_for.status().message().c_str());
      exit_code = kExitUsage;
      return;
    }
    // With --label the one positional argument is the directory.
    if (!options->labels.empty() && options->output.empty())
      std::swap(options->job_id, options->output);
    if (options->job_id.empty() == options->labels.empty()) {
      std::fprintf(stderr,
                   "error: fetch takes a job id or --label KEY=VALUE, one of the two\nRun ldemctl "
                   "fetch --help for more information.\n");
      exit_code = kExitUsage;
      return;
    }
    auto connection = connect(global, exit_code);
    if (!connection) return;
    if (!options->labels.empty()) {
      exit_code = fetch_labelled(*connection, *options, retry_for.value(), global);
      return;
    }
    if (!resolve_job_id(*connection, options->job_id, global, exit_code)) return;
    auto context = connection->unary_context();
    v1::GetJobRequest request;
    request.set_job_id(options->job_id);
    v1::Job job;
    const grpc::Status status = connection->jobs().GetJob(context.get(), request, &job);
    if (!status.ok()) {
      report(connection->explain(status, *context), global, exit_code);
      return;
    }
    exit_code = fetch_result(*connection, job, options->output, retry_for.value(), global);
  });
}

}  // namespace ldem::cli
