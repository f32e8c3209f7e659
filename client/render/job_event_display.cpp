// SPDX-License-Identifier: Apache-2.0
#include "render/job_event_display.hpp"

#include "remote/job_format.hpp"
#include "remote/remote_command.hpp"

namespace ldem::cli {
namespace {

double seconds_of(const google::protobuf::Timestamp& time) {
  if (time.seconds() == 0 && time.nanos() == 0) return wall_clock_now();
  return double(time.seconds()) + 1e-9 * time.nanos();
}

Progress from_proto(const v1::Progress& p) {
  Progress out;
  out.step = p.step();
  out.total_steps = p.total_steps();
  out.time = p.time();
  out.end_time = p.end_time();
  out.fraction = p.fraction();
  out.steps_per_second = p.steps_per_second();
  out.bar_updates_per_second = p.bar_updates_per_second();
  out.eta_seconds = p.eta_seconds();
  return out;
}

EnergySample from_proto(const v1::EnergySample& e) {
  EnergySample out;
  out.time = e.time();
  out.kinetic = e.kinetic();
  out.elastic = e.elastic();
  out.damping = e.damping();
  out.absorbed = e.absorbed();
  out.external_work = e.external_work();
  out.residual = e.residual();
  return out;
}

std::string state_line(const std::string& job_id, const v1::StateChange& change) {
  std::string line = "job " + job_id + ": " + state_name(change.state());
  if (!change.message().empty()) line += " (" + change.message() + ")";
  return line;
}

bool terminal(v1::Job::State state) {
  return state == v1::Job::SUCCEEDED || state == v1::Job::FAILED || state == v1::Job::CANCELLED;
}

}  // namespace

JobEventDisplay::JobEventDisplay(std::string job_id, std::FILE* out, bool quiet, bool json)
    : job_id_(std::move(job_id)), quiet_(quiet), json_(json), progress_(out, quiet || json) {}

void JobEventDisplay::on_event(const v1::JobEvent& event) {
  if (json_) {
    std::printf("%s\n", to_json_line(event).c_str());
    std::fflush(stdout);
    return;
  }
  const double when = seconds_of(event.time());
  switch (event.kind_case()) {
    case v1::JobEvent::kStateChange:
      // The Outcome event that follows a terminal state says it all.
      if (!terminal(event.state_change().state())) {
        progress_.note(state_line(job_id_, event.state_change()), when);
      }
      break;
    case v1::JobEvent::kProgress:
      progress_.show(from_proto(event.progress()), when);
      break;
    case v1::JobEvent::kEnergy:
      progress_.on_energy(from_proto(event.energy()));
      break;
    case v1::JobEvent::kWarning:
      progress_.note("warning: " + event.warning(), when);
      break;
    case v1::JobEvent::kCheckpoint:
      if (!progress_.terminal()) {
        char text[96];
        std::snprintf(text, sizeof text, "checkpoint at step %llu (t = %.4g s)",
                      static_cast<unsigned long long>(event.checkpoint().step()),
                      event.checkpoint().time());
        progress_.note(text, when);
      }
      break;
    case v1::JobEvent::kOutcome:
      progress_.note(format_outcome(job_id_, event.outcome()), when);
      break;
    case v1::JobEvent::KIND_NOT_SET:
      break;
  }
}

void JobEventDisplay::on_connection_lost(const RemoteError& why) {
  if (quiet_ || reported_loss_) return;
  reported_loss_ = true;
  progress_.finish();
  // To stderr even under -o json: stdout stays one JSON event per line.
  std::fprintf(stderr, "%s connection lost (%s); reconnecting\n",
               utc_timestamp(wall_clock_now()).c_str(), why.code.c_str());
  std::fflush(stderr);
}

void JobEventDisplay::on_reconnected(std::uint64_t from_sequence) {
  if (!reported_loss_) return;
  reported_loss_ = false;
  if (quiet_) return;
  std::fprintf(stderr, "%s reconnected; resuming at event %llu\n",
               utc_timestamp(wall_clock_now()).c_str(),
               static_cast<unsigned long long>(from_sequence));
  std::fflush(stderr);
}

}  // namespace ldem::cli
