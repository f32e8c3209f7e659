// SPDX-License-Identifier: Apache-2.0
#include "remote/job_listing.hpp"

#include "remote/remote_command.hpp"

namespace ldem::cli {

std::optional<std::vector<v1::Job>> list_jobs(Connection& connection, v1::ListJobsRequest request,
                                              std::size_t limit, const GlobalOptions& global,
                                              int& exit_code) {
  std::vector<v1::Job> jobs;
  do {
    auto context = connection.unary_context();
    v1::ListJobsResponse page;
    const grpc::Status status = connection.jobs().ListJobs(context.get(), request, &page);
    if (!status.ok()) {
      report(connection.explain(status, *context), global, exit_code);
      return std::nullopt;
    }
    for (const v1::Job& job : page.jobs()) {
      if (limit == 0 || jobs.size() < limit) jobs.push_back(job);
    }
    request.set_page_token(page.next_page_token());
  } while (!request.page_token().empty() && (limit == 0 || jobs.size() < limit));
  return jobs;
}

}  // namespace ldem::cli
