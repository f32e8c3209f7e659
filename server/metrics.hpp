// SPDX-License-Identifier: Apache-2.0
// Prometheus metrics (prometheus-cpp): jobs by state, queue length, running
// jobs, job durations, simulated steps and bar updates per second.
#pragma once

#include <prometheus/counter.h>
#include <prometheus/exposer.h>
#include <prometheus/gauge.h>
#include <prometheus/histogram.h>
#include <prometheus/registry.h>

#include <map>
#include <memory>
#include <string>

#include "ldem/v1/service.pb.h"

namespace ldem::server {

class Metrics {
 public:
  Metrics();
  /// Serves http://<bind_address>/metrics ("127.0.0.1:9464").
  void expose(const std::string& bind_address);

  void set_jobs_by_state(const std::map<v1::Job::State, std::uint64_t>& counts);
  void set_running(double jobs, double steps_per_second, double bar_updates_per_second);
  void job_finished(v1::Job::State state, double seconds);
  void steps_done(double steps);

 private:
  std::shared_ptr<prometheus::Registry> registry_;
  std::unique_ptr<prometheus::Exposer> exposer_;
  prometheus::Family<prometheus::Gauge>& jobs_;
  prometheus::Gauge& queue_length_;
  prometheus::Gauge& running_;
  prometheus::Gauge& steps_per_second_;
  prometheus::Gauge& bar_updates_per_second_;
  prometheus::Counter& steps_total_;
  prometheus::Family<prometheus::Histogram>& durations_;
};

}  // namespace ldem::server
