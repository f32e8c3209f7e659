// SPDX-License-Identifier: Apache-2.0
#include "proto_convert.hpp"

#include <google/protobuf/util/time_util.h>

#include <type_traits>

#include "model/report.hpp"

namespace ldem::server {
namespace {

// EnergySample gains fields as the core grows (fracture with damage): copy
// the ones this build's core has.
template <typename Sample>
void copy_fracture(const Sample& from, v1::EnergySample& to) {
  if constexpr (requires { from.fracture; }) to.set_fracture(from.fracture);
}

}  // namespace

v1::Progress to_proto(const Progress& p) {
  v1::Progress out;
  out.set_step(p.step);
  out.set_total_steps(p.total_steps);
  out.set_time(p.time);
  out.set_end_time(p.end_time);
  out.set_fraction(p.fraction);
  out.set_steps_per_second(p.steps_per_second);
  out.set_bar_updates_per_second(p.bar_updates_per_second);
  out.set_eta_seconds(p.eta_seconds);
  return out;
}

v1::EnergySample to_proto(const EnergySample& s) {
  v1::EnergySample out;
  out.set_time(s.time);
  out.set_kinetic(s.kinetic);
  out.set_elastic(s.elastic);
  out.set_damping(s.damping);
  out.set_absorbed(s.absorbed);
  out.set_external_work(s.external_work);
  out.set_residual(s.residual);
  copy_fracture(s, out);
  return out;
}

v1::ValidationReport validation_report(const Result<Model>& validated) {
  v1::ValidationReport report;
  if (!validated.ok()) {
    const Status& status = validated.status();
    for (const FieldViolation& v : status.violations()) {
      auto* problem = report.add_problems();
      problem->set_field(v.field);
      problem->set_reason(v.reason);
    }
    if (status.violations().empty()) {
      auto* problem = report.add_problems();
      problem->set_field("");
      problem->set_reason(status.message());
    }
    return report;
  }
  const ModelReport& r = validated->report;
  report.set_valid(true);
  for (const std::string& w : r.warnings) report.add_warnings(w);
  auto* d = report.mutable_derived();
  d->set_cells(r.cells);
  d->set_nodes(r.nodes);
  d->set_bars(r.bars);
  d->set_memory_estimate_bytes(r.memory_estimate_bytes);
  d->set_result_estimate_bytes(r.result_estimate_bytes);
  d->set_dt(r.dt);
  d->set_dt_limit(r.dt_limit);
  d->set_steps(r.steps);
  d->set_lambda_min(r.lambda_min);
  d->set_cells_per_wavelength(r.cells_per_wavelength);
  d->set_highest_frequency(r.highest_frequency);
  report.set_summary(format_report(validated.value()));
  return report;
}

v1::Failure make_failure(std::string reason, std::string message) {
  v1::Failure f;
  f.set_reason(std::move(reason));
  f.set_message(std::move(message));
  return f;
}

v1::Failure failure_from(const Status& status) {
  std::string reason = status.reason();
  if (reason.empty()) {
    switch (status.code()) {
      case StatusCode::kInvalidArgument:
        reason = "INVALID_SCENARIO";
        break;
      case StatusCode::kResourceExhausted:
        reason = "OUT_OF_MEMORY";
        break;
      case StatusCode::kUnavailable:
      case StatusCode::kDataLoss:
        reason = "IO_ERROR";
        break;
      case StatusCode::kNotFound:
      case StatusCode::kFailedPrecondition:
        reason = "FAILED_PRECONDITION";
        break;
      case StatusCode::kOk:
      case StatusCode::kCancelled:
      case StatusCode::kInternal:
        reason = "INTERNAL";
        break;
    }
  }
  // The core's message as is ("unstable: ..."), without the code name.
  std::string message = status.message();
  for (const FieldViolation& v : status.violations()) message += "\n  " + v.field + ": " + v.reason;
  return make_failure(std::move(reason), std::move(message));
}

google::protobuf::Timestamp now_timestamp() {
  // Not TimeUtil::GetCurrentTime(): protobuf 3.21's has whole seconds only.
  const auto since_epoch = std::chrono::system_clock::now().time_since_epoch();
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(since_epoch).count();
  google::protobuf::Timestamp t;
  t.set_seconds(ns / 1000000000);
  t.set_nanos(int(ns % 1000000000));
  return t;
}

double seconds_between(const google::protobuf::Timestamp& from,
                       const google::protobuf::Timestamp& to) {
  using google::protobuf::util::TimeUtil;
  return double(TimeUtil::TimestampToMicroseconds(to) - TimeUtil::TimestampToMicroseconds(from)) /
         1e6;
}

}  // namespace ldem::server
