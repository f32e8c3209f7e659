// SPDX-License-Identifier: Apache-2.0
// Worker mode (`ldemd worker --fd N --events-fd M`): runs one job in this
// process and appends its events to the job's spool file (framed
// proto/ldem/v1/worker.proto messages, server/README.md), which the daemon
// tails; the worker does not depend on the daemon staying up.
#pragma once

namespace ldem::server {

/// Reads one WorkerStart from the socket `start_fd`, runs it with ldem::run
/// and appends WorkerEvents to `events_fd`, the last one a WorkerOutcome.
/// SIGTERM cancels the run. Returns the process exit code (0 when an outcome
/// was written).
int worker_main(int start_fd, int events_fd);

}  // namespace ldem::server
