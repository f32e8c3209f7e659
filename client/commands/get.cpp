// SPDX-License-Identifier: Apache-2.0
// `ldemctl get JOB`: everything the daemon knows about one job.
#include <cstdio>

#include "exit_codes.hpp"
#include "remote/job_format.hpp"
#include "remote/job_id.hpp"
#include "remote/remote_command.hpp"

namespace ldem::cli {

void add_get_command(CLI::App& app, const GlobalOptions& global, int& exit_code) {
  auto job_id = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand("get", "Show all the details of a job");
  cmd->footer("Examples:\n  ldemctl get 7f3c2a1e\n  ldemctl get 7f3c2a1e -o json");
  cmd->add_option("job", *job_id, "Job id, or any unique prefix of it")->required();
  cmd->callback([job_id, &global, &exit_code] {
    auto connection = connect(global, exit_code);
    if (!connection) return;
    if (!resolve_job_id(*connection, *job_id, global, exit_code)) return;
    auto context = connection->unary_context();
    v1::GetJobRequest request;
    request.set_job_id(*job_id);
    v1::Job job;
    const grpc::Status status = connection->jobs().GetJob(context.get(), request, &job);
    if (!status.ok()) {
      report(connection->explain(status, *context), global, exit_code);
      return;
    }
    std::printf(
        "%s", global.json() ? (to_json_line(job) + "\n").c_str() : format_job_details(job).c_str());
    exit_code = kExitOk;
  });
}

}  // namespace ldem::cli
