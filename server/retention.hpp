// SPDX-License-Identifier: Apache-2.0
// The retention policy as a pure function: which finished jobs' results to
// remove now. The scheduler marks them expired and removes the files.
#pragma once

#include <google/protobuf/timestamp.pb.h>

#include <string>
#include <vector>

#include "ldem/v1/daemon_config.pb.h"
#include "ldem/v1/service.pb.h"

namespace ldem::server {

struct Expiry {
  std::string job_id;
  bool too_old = false;  // else: over max_total_bytes
};

/// Of the SUCCEEDED jobs `succeeded`, those whose result the policy removes
/// at `now`: results older than max_age_days, and, oldest first, as many as
/// it takes for the rest to fit in max_total_bytes. Already expired results
/// count for nothing. An empty policy removes nothing.
std::vector<Expiry> results_to_expire(const std::vector<v1::Job>& succeeded,
                                      const v1::RetentionPolicy& policy,
                                      const google::protobuf::Timestamp& now);

/// Of the ended jobs `ended`, those whose whole record (events, scenario,
/// result) the policy deletes at `now`: ended more than
/// job_record_max_age_days ago. None when that is not positive.
std::vector<std::string> records_to_delete(const std::vector<v1::Job>& ended,
                                           const v1::RetentionPolicy& policy,
                                           const google::protobuf::Timestamp& now);

}  // namespace ldem::server
