// SPDX-License-Identifier: Apache-2.0
// Worker mode (`ldemd worker --fd N`): runs one job in this process and
// reports over the socket `fd` (proto/ldem/v1/worker.proto, server/README.md).
#pragma once

namespace ldem::server {

/// Reads one WorkerStart from `fd`, runs it with ldem::run and writes
/// WorkerEvents, the last one a WorkerOutcome. SIGTERM cancels the run.
/// Returns the process exit code (0 when an outcome was sent).
int worker_main(int fd);

}  // namespace ldem::server
