// SPDX-License-Identifier: Apache-2.0
// The daemon's life: open the data directory, recover, serve gRPC (the job
// service, health, reflection) and metrics, and stop gracefully on SIGTERM
// or SIGINT.
#pragma once

#include "ldem/v1/daemon_config.pb.h"

namespace ldem::server {

/// Blocks SIGTERM and SIGINT in the calling thread, so that every thread
/// started later inherits the mask and run_daemon() takes them with sigwait.
/// Call first thing in main().
void block_stop_signals();

/// Runs until SIGTERM or SIGINT. `config` has its defaults applied and was
/// checked. Returns the process exit code (0 after a clean stop).
int run_daemon(const v1::DaemonConfig& config);

}  // namespace ldem::server
