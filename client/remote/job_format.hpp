// SPDX-License-Identifier: Apache-2.0
// Jobs for people: the `list` table, the `get` details, and the small
// pieces (state names, sizes, times) the other commands print.
#pragma once

#include <google/protobuf/timestamp.pb.h>

#include <string>
#include <vector>

#include "ldem/v1/service.pb.h"

namespace ldem::cli {

/// "QUEUED", "RUNNING", ...
std::string state_name(v1::Job::State state);

/// The state for a `--state` value, case-insensitive; false when unknown.
bool parse_state(const std::string& text, v1::Job::State& state);

/// "2026-12-14T04:12:59Z"; "-" when unset.
std::string format_time(const google::protobuf::Timestamp& time);

/// "3s", "5m", "2h", "4d" since `time`; "-" when unset.
std::string format_age(const google::protobuf::Timestamp& time);

/// "12.3 MiB".
std::string format_bytes(double bytes);

/// One line per job under a header: ID, STATE, NAME, PRIORITY, PROGRESS,
/// AGE, LABELS.
std::string format_job_table(const std::vector<v1::Job>& jobs);

/// Every field of a job, one `key: value` line each.
std::string format_job_details(const v1::Job& job);

/// The job's end in one line: "job X SUCCEEDED: ...", "job X FAILED: ...".
std::string format_outcome(const std::string& job_id, const v1::Outcome& outcome);

}  // namespace ldem::cli
