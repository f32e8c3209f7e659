// SPDX-License-Identifier: Apache-2.0
// `ldemctl delete JOB`: remove a job, its events and its result file.
#include <cstdio>

#include "commands/scenario_input.hpp"
#include "common/json.hpp"
#include "exit_codes.hpp"
#include "remote/job_id.hpp"
#include "remote/remote_command.hpp"

namespace ldem::cli {

void add_delete_command(CLI::App& app, const GlobalOptions& global, int& exit_code) {
  auto job_id = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "delete", "Delete a job and its result file from the server (cancels it first)");
  cmd->alias("rm");
  cmd->footer("Example:\n  ldemctl delete 7f3c2a1e");
  cmd->add_option("job", *job_id, "Job id, or any unique prefix of it")->required();
  cmd->callback([job_id, &global, &exit_code] {
    auto connection = connect(global, exit_code);
    if (!connection) return;
    if (!resolve_job_id(*connection, *job_id, global, exit_code)) return;
    auto context = connection->unary_context();
    v1::DeleteJobRequest request;
    request.set_job_id(*job_id);
    v1::DeleteJobResponse response;
    const grpc::Status status = connection->jobs().DeleteJob(context.get(), request, &response);
    if (!status.ok()) {
      report(connection->explain(status, *context), global, exit_code);
      return;
    }
    if (global.json()) {
      std::printf("%s\n",
                  JsonObject().boolean("ok", true).string("deleted", *job_id).str().c_str());
    } else if (!global.quiet) {
      std::printf("deleted job %s\n", job_id->c_str());
    }
    exit_code = kExitOk;
  });
}

}  // namespace ldem::cli
