// SPDX-License-Identifier: Apache-2.0
#include "remote/job_id.hpp"

#include <vector>

#include "exit_codes.hpp"
#include "remote/job_listing.hpp"
#include "remote/remote_command.hpp"

namespace ldem::cli {

bool resolve_job_id(Connection& connection, std::string& job_id, const GlobalOptions& global,
                    int& exit_code) {
  if (job_id.size() >= kJobIdLength || job_id.empty()) return true;
  v1::ListJobsRequest request;
  request.set_page_size(1000);
  const auto jobs = list_jobs(connection, request, 0, global, exit_code);
  if (!jobs) return false;
  std::vector<std::string> matches;
  for (const v1::Job& job : *jobs) {
    if (job.job_id().rfind(job_id, 0) == 0) matches.push_back(job.job_id());
  }
  if (matches.size() == 1) {
    job_id = matches.front();
    return true;
  }
  RemoteError error;
  if (matches.empty()) {
    error.exit_code = kExitNotFound;
    error.code = "NOT_FOUND";
    error.message = "no job of yours has an id starting with " + job_id;
  } else {
    error.exit_code = kExitUsage;
    error.code = "INVALID_ARGUMENT";
    error.message =
        "job id prefix " + job_id + " is ambiguous: it starts " +
        (matches.size() > 10 ? "more than 10 ids" : std::to_string(matches.size()) + " ids") + " (";
    for (std::size_t i = 0; i < matches.size() && i < 10; ++i)
      error.message += (i ? ", " : "") + matches[i];
    error.message += "); give more of it";
  }
  report(error, global, exit_code);
  return false;
}

}  // namespace ldem::cli
