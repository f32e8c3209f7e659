// SPDX-License-Identifier: Apache-2.0
#include "remote/job_follower.hpp"

#include <algorithm>
#include <thread>

#include "exit_codes.hpp"

namespace ldem::cli {
namespace {

using Clock = std::chrono::steady_clock;

constexpr std::chrono::milliseconds kFirstDelay{250};
constexpr std::chrono::milliseconds kLongestDelay{5000};
// Streams in a row that skipped events before the follower gives up: a
// daemon that keeps sending a log with a hole has lost events, and saying so
// beats showing an incomplete history.
constexpr int kMaxGaps = 5;

bool transient(grpc::StatusCode code) {
  // UNAVAILABLE: the daemon is down or restarting, or the connection broke.
  // ABORTED and a server-side CANCELLED: the daemon ended the stream while
  // shutting down.
  return code == grpc::StatusCode::UNAVAILABLE || code == grpc::StatusCode::ABORTED ||
         code == grpc::StatusCode::CANCELLED;
}

}  // namespace

FollowResult follow_job(Connection& connection, const std::string& job_id, JobEventSink& sink,
                        const FollowOptions& options) {
  FollowResult result;
  std::uint64_t next = std::max<std::uint64_t>(options.from_sequence, 1);
  if (!connection.wait_until_connected()) {
    // Ask once anyway, so that the error says what gRPC saw.
    auto context = connection.unary_context();
    v1::GetJobRequest request;
    request.set_job_id(job_id);
    v1::Job job;
    const grpc::Status status = connection.jobs().GetJob(context.get(), request, &job);
    if (!status.ok()) {
      result.error = connection.explain(status, *context);
      return result;
    }
  }
  // When the connection was lost; unset (min) while it is up.
  Clock::time_point lost_since = Clock::time_point::min();
  std::chrono::milliseconds delay = kFirstDelay;
  int gaps = 0;
  for (;;) {
    auto context = connection.stream_context();
    v1::WatchJobRequest request;
    request.set_job_id(job_id);
    request.set_from_sequence(next);
    auto reader = connection.jobs().WatchJob(context.get(), request);
    v1::JobEvent event;
    bool announced = lost_since == Clock::time_point::min();
    std::optional<std::uint64_t> skipped_to;  // set when the stream jumped past `next`
    while (reader->Read(&event)) {
      if (skipped_to) continue;  // cancelled: drain what is in flight
      if (!announced) {
        sink.on_reconnected(next);
        announced = true;
      }
      lost_since = Clock::time_point::min();
      delay = kFirstDelay;
      if (event.sequence() < next) continue;  // already seen before a reconnect
      if (event.sequence() > next) {
        skipped_to = event.sequence();
        context->TryCancel();
        continue;
      }
      gaps = 0;
      next = event.sequence() + 1;
      result.last_sequence = event.sequence();
      sink.on_event(event);
      if (event.has_outcome()) result.outcome = event.outcome();
    }
    const grpc::Status status = reader->Finish();
    if (result.outcome) return result;
    RemoteError why = connection.explain(status, *context);
    if (skipped_to) {
      why.code = "DATA_LOSS";
      why.exit_code = kExitError;
      why.message = "the event stream of job " + job_id + " skipped from sequence " +
                    std::to_string(next) + " to " + std::to_string(*skipped_to);
      if (++gaps >= kMaxGaps) {
        why.message += ", " + std::to_string(gaps) + " times in a row; the daemon has lost events";
        result.error = why;
        return result;
      }
      why.message += "; reconnecting from " + std::to_string(next);
    } else if (status.ok()) {
      why.code = "UNAVAILABLE";
      why.exit_code = kExitUnreachable;
      why.message = "the stream from " + connection.describe_server() + " ended before the job did";
    } else if (!transient(status.error_code())) {
      result.error = why;
      return result;
    }
    const auto now = Clock::now();
    if (lost_since == Clock::time_point::min()) lost_since = now;
    if (now - lost_since > options.retry_for) {
      why.exit_code = kExitUnreachable;
      why.message += "\n  gave up reconnecting; the job may still be running: `ldemctl watch " +
                     job_id + "` resumes";
      result.error = why;
      return result;
    }
    sink.on_connection_lost(why);
    // Not faster than the first delay, and on as soon as the daemon is back.
    std::this_thread::sleep_for(kFirstDelay);
    (void)connection.wait_for_connection(delay);
    delay = std::min(delay * 2, kLongestDelay);
  }
}

}  // namespace ldem::cli
