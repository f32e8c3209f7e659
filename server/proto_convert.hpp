// SPDX-License-Identifier: Apache-2.0
// The one place where the core's plain structs become service messages.
#pragma once

#include <google/protobuf/timestamp.pb.h>

#include <chrono>

#include "common/status.hpp"
#include "ldem/v1/service.pb.h"
#include "model/model.hpp"
#include "run/run.hpp"

namespace ldem::server {

v1::Progress to_proto(const Progress& progress);
v1::EnergySample to_proto(const EnergySample& sample);

/// The validator's verdict as a report: problems from a failed validation,
/// or warnings, derived quantities and the human summary from a model.
v1::ValidationReport validation_report(const Result<Model>& validated);

/// Why a run failed, for the user: the core's reason token when it gave one
/// (NUMERICAL_INSTABILITY), otherwise one chosen from the status code.
v1::Failure failure_from(const Status& status);

v1::Failure make_failure(std::string reason, std::string message);

google::protobuf::Timestamp now_timestamp();
/// Seconds from `from` to `to`.
double seconds_between(const google::protobuf::Timestamp& from,
                       const google::protobuf::Timestamp& to);

}  // namespace ldem::server
