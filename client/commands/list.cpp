// SPDX-License-Identifier: Apache-2.0
// `ldemctl list`: the caller's jobs, newest first, every page.
#include <algorithm>
#include <cstdio>

#include "common/json.hpp"
#include "exit_codes.hpp"
#include "remote/job_format.hpp"
#include "remote/job_listing.hpp"
#include "remote/remote_command.hpp"

namespace ldem::cli {
namespace {

struct ListOptions {
  std::string state;
  std::vector<std::string> labels;
  int limit = 0;
  int page_size = 0;
};

}  // namespace

void add_list_command(CLI::App& app, const GlobalOptions& global, int& exit_code) {
  auto options = std::make_shared<ListOptions>();
  CLI::App* cmd = app.add_subcommand("list", "List jobs, newest first");
  cmd->alias("ls");
  cmd->footer(
      "Examples:\n"
      "  ldemctl list\n"
      "  ldemctl list --state running --label study=sim2\n"
      "  ldemctl list -o json --limit 10");
  cmd->add_option("--state", options->state,
                  "Only jobs in this state: queued, running, succeeded, failed, cancelled")
      ->type_name("queued|running|succeeded|failed|cancelled");
  cmd->add_option("--label", options->labels,
                  "Only jobs with this label (repeatable: all must match)")
      ->type_name("KEY=VALUE");
  cmd->add_option("--limit", options->limit, "At most this many jobs (default: all)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--page-size", options->page_size, "Jobs per request (default: the server's)")
      ->check(CLI::NonNegativeNumber);
  cmd->callback([options, &global, &exit_code] {
    v1::ListJobsRequest request;
    if (!options->state.empty()) {
      v1::Job::State state;
      if (!parse_state(options->state, state)) {
        std::fprintf(stderr,
                     "error: --state %s: expected queued, running, succeeded, failed or "
                     "cancelled\n",
                     options->state.c_str());
        exit_code = kExitUsage;
        return;
      }
      request.set_state(state);
    }
    if (!parse_labels(options->labels, *request.mutable_labels())) {
      exit_code = kExitUsage;
      return;
    }
    request.set_page_size(options->page_size);
    auto connection = connect(global, exit_code);
    if (!connection) return;
    const auto listed = list_jobs(*connection, request, std::size_t(std::max(options->limit, 0)),
                                  global, exit_code);
    if (!listed) return;
    const std::vector<v1::Job>& jobs = *listed;
    if (global.json()) {
      const std::string out =
          JsonObject()
              .raw("jobs", json_array(jobs, [](const v1::Job& job) { return to_json_line(job); }))
              .str();
      std::printf("%s\n", out.c_str());
    } else if (jobs.empty()) {
      if (!global.quiet) std::fprintf(stderr, "no jobs\n");
    } else {
      std::printf("%s", format_job_table(jobs).c_str());
    }
    exit_code = kExitOk;
  });
}

}  // namespace ldem::cli
