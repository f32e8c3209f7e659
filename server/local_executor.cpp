// SPDX-License-Identifier: Apache-2.0
#include "local_executor.hpp"

#include "worker_process.hpp"

namespace ldem::server {

Result<std::unique_ptr<Worker>> LocalExecutor::launch(const std::string& job_id) {
  auto spawned = WorkerProcess::spawn(binary_, memory_limit_bytes_, paths_.events_spool(job_id),
                                      paths_.worker_log(job_id));
  if (!spawned.ok()) return spawned.status();
  return std::unique_ptr<Worker>(std::move(spawned).value());
}

Result<std::unique_ptr<Worker>> LocalExecutor::adopt(const std::string& job_id,
                                                     const v1::WorkerRecord& record) {
  auto adopted =
      WorkerProcess::adopt(record, paths_.events_spool(job_id), paths_.worker_log(job_id));
  if (!adopted.ok()) return adopted.status();
  return std::unique_ptr<Worker>(std::move(adopted).value());
}

}  // namespace ldem::server
