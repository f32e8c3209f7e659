// SPDX-License-Identifier: Apache-2.0
// Follows a job's WatchJob stream to its Outcome, reconnecting with
// from_sequence = the last event received + 1 when the connection drops (a
// daemon restart, a network blip), so that no event is lost or repeated.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

#include "ldem/v1/service.pb.h"
#include "remote/connection.hpp"

namespace ldem::cli {

/// What the follower tells its caller, on the calling thread.
class JobEventSink {
 public:
  virtual ~JobEventSink() = default;
  virtual void on_event(const v1::JobEvent& event) = 0;
  /// The stream broke; the follower keeps trying to reconnect.
  virtual void on_connection_lost(const RemoteError& why) = 0;
  /// A new stream is open again, resuming at `from_sequence`.
  virtual void on_reconnected(std::uint64_t from_sequence) = 0;
};

struct FollowOptions {
  std::uint64_t from_sequence = 1;
  /// How long to keep trying to reconnect after the connection is lost.
  std::chrono::milliseconds retry_for{std::chrono::minutes(5)};
};

struct FollowResult {
  std::optional<v1::Outcome> outcome;  // set when the job ended
  std::optional<RemoteError> error;    // set otherwise
  std::uint64_t last_sequence = 0;     // the last event received (0: none)
};

/// Streams `job_id`'s events into `sink` until its Outcome event. Before the
/// first stream it waits up to --timeout for a connection, and gives up at
/// once (exit 4) when there is none; later, transient failures (UNAVAILABLE,
/// a stream that ends without an Outcome) are retried for `retry_for`: each
/// try waits for the connection up to 0.25 s doubling to 5 s, and goes on as
/// soon as the daemon is back. A stream whose sequence skips ahead is
/// dropped and resumed from the missing event; five such streams in a row end
/// it with a DATA_LOSS error. Other errors (NOT_FOUND, UNAUTHENTICATED, ...)
/// end it at once.
FollowResult follow_job(Connection& connection, const std::string& job_id, JobEventSink& sink,
                        const FollowOptions& options);

}  // namespace ldem::cli
