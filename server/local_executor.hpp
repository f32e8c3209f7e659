// SPDX-License-Identifier: Apache-2.0
// `executor: "local"`: each worker is a process on this machine
// (WorkerProcess), its spool and log under the data directory.
#pragma once

#include <cstdint>
#include <filesystem>

#include "executor.hpp"
#include "job_paths.hpp"

namespace ldem::server {

class LocalExecutor final : public Executor {
 public:
  /// Workers run `binary worker ...` with an address-space limit of
  /// `memory_limit_bytes` (0: none); their files go where `paths` says.
  LocalExecutor(std::filesystem::path binary, std::uint64_t memory_limit_bytes, JobPaths paths)
      : binary_(std::move(binary)),
        memory_limit_bytes_(memory_limit_bytes),
        paths_(std::move(paths)) {}
  Result<std::unique_ptr<Worker>> launch(const std::string& job_id) override;
  Result<std::unique_ptr<Worker>> adopt(const std::string& job_id,
                                        const v1::WorkerRecord& record) override;

 private:
  const std::filesystem::path binary_;
  const std::uint64_t memory_limit_bytes_;
  const JobPaths paths_;
};

}  // namespace ldem::server
