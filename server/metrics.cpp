// SPDX-License-Identifier: Apache-2.0
#include "metrics.hpp"

namespace ldem::server {
namespace {

const char* state_label(v1::Job::State state) {
  switch (state) {
    case v1::Job::QUEUED:
      return "queued";
    case v1::Job::RUNNING:
      return "running";
    case v1::Job::SUCCEEDED:
      return "succeeded";
    case v1::Job::FAILED:
      return "failed";
    case v1::Job::CANCELLED:
      return "cancelled";
    default:
      return "unspecified";
  }
}

}  // namespace

Metrics::Metrics()
    : registry_(std::make_shared<prometheus::Registry>()),
      jobs_(prometheus::BuildGauge().Name("ldem_jobs").Help("Jobs by state").Register(*registry_)),
      queue_length_(prometheus::BuildGauge()
                        .Name("ldem_queue_length")
                        .Help("Jobs waiting for a worker")
                        .Register(*registry_)
                        .Add({})),
      running_(prometheus::BuildGauge()
                   .Name("ldem_running_jobs")
                   .Help("Jobs running now")
                   .Register(*registry_)
                   .Add({})),
      steps_per_second_(prometheus::BuildGauge()
                            .Name("ldem_steps_per_second")
                            .Help("Simulated steps per second over all running jobs")
                            .Register(*registry_)
                            .Add({})),
      bar_updates_per_second_(prometheus::BuildGauge()
                                  .Name("ldem_bar_updates_per_second")
                                  .Help("Bar updates per second over all running jobs")
                                  .Register(*registry_)
                                  .Add({})),
      steps_total_(prometheus::BuildCounter()
                       .Name("ldem_simulated_steps_total")
                       .Help("Time steps simulated by all jobs")
                       .Register(*registry_)
                       .Add({})),
      durations_(prometheus::BuildHistogram()
                     .Name("ldem_job_duration_seconds")
                     .Help("Wall time from start to end of finished jobs, by final state")
                     .Register(*registry_)) {
  for (auto s : {v1::Job::QUEUED, v1::Job::RUNNING, v1::Job::SUCCEEDED, v1::Job::FAILED,
                 v1::Job::CANCELLED}) {
    jobs_.Add({{"state", state_label(s)}});
  }
}

void Metrics::expose(const std::string& bind_address) {
  exposer_ = std::make_unique<prometheus::Exposer>(bind_address);
  exposer_->RegisterCollectable(registry_);
}

void Metrics::set_jobs_by_state(const std::map<v1::Job::State, std::uint64_t>& counts) {
  for (auto s : {v1::Job::QUEUED, v1::Job::RUNNING, v1::Job::SUCCEEDED, v1::Job::FAILED,
                 v1::Job::CANCELLED}) {
    const auto it = counts.find(s);
    jobs_.Add({{"state", state_label(s)}}).Set(it == counts.end() ? 0 : double(it->second));
  }
  const auto queued = counts.find(v1::Job::QUEUED);
  queue_length_.Set(queued == counts.end() ? 0 : double(queued->second));
}

void Metrics::set_running(double jobs, double steps_per_second, double bar_updates_per_second) {
  running_.Set(jobs);
  steps_per_second_.Set(steps_per_second);
  bar_updates_per_second_.Set(bar_updates_per_second);
}

void Metrics::job_finished(v1::Job::State state, double seconds) {
  static const prometheus::Histogram::BucketBoundaries kBuckets = {1,   5,    15,    60,   300,
                                                                   900, 3600, 14400, 86400};
  durations_.Add({{"state", state_label(state)}}, kBuckets).Observe(seconds);
}

void Metrics::steps_done(double steps) { steps_total_.Increment(steps); }

}  // namespace ldem::server
