// SPDX-License-Identifier: Apache-2.0
// `ldemctl fetch JOB [-o FILE]`: download a job's result, resumable, checked.
#include "commands/watch.hpp"
#include "exit_codes.hpp"
#include "remote/job_id.hpp"
#include "remote/remote_command.hpp"

namespace ldem::cli {
namespace {

struct FetchOptions {
  std::string job_id;
  std::string output;
  std::string retry_for = "5m";
};

}  // namespace

void add_fetch_command(CLI::App& app, const GlobalOptions& global, int& exit_code) {
  auto options = std::make_shared<FetchOptions>();
  CLI::App* cmd = app.add_subcommand("fetch", "Download a job's result file (HDF5)");
  cmd->footer(
      "The file is written as FILE.partial and renamed to FILE only once complete and its\n"
      "SHA-256 matches the server's; an interrupted fetch resumes from the .partial bytes.\n"
      "-o names the file here: give the output format as --format json.\n\n"
      "Examples:\n"
      "  ldemctl fetch 7f3c2a1e                  # ./<scenario name>.h5\n"
      "  ldemctl fetch 7f3c2a1e -o results/\n"
      "  ldemctl fetch 7f3c2a1e -o results/sim1.h5");
  cmd->add_option("job", options->job_id, "Job id, or any unique prefix of it")->required();
  cmd->add_option("-o,--output", options->output,
                  "File to write, or a directory to write <scenario name>.h5 into")
      ->type_name("FILE|DIR");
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
    auto connection = connect(global, exit_code);
    if (!connection) return;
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
