// SPDX-License-Identifier: Apache-2.0
#include "common/status.hpp"

namespace ldem {

Status Status::invalid_argument(std::vector<FieldViolation> violations) {
  std::string message = "invalid scenario: " + std::to_string(violations.size()) +
                        (violations.size() == 1 ? " problem" : " problems");
  return {StatusCode::kInvalidArgument, std::move(message), "INVALID_SCENARIO",
          std::move(violations)};
}

std::string Status::to_string() const {
  std::string out = std::string(status_code_name(code_)) + ": " + message_;
  for (const FieldViolation& v : violations_) {
    out += "\n  " + v.field + ": " + v.reason;
  }
  return out;
}

const char* status_code_name(StatusCode code) {
  switch (code) {
    case StatusCode::kOk:
      return "OK";
    case StatusCode::kCancelled:
      return "CANCELLED";
    case StatusCode::kInvalidArgument:
      return "INVALID_ARGUMENT";
    case StatusCode::kNotFound:
      return "NOT_FOUND";
    case StatusCode::kResourceExhausted:
      return "RESOURCE_EXHAUSTED";
    case StatusCode::kFailedPrecondition:
      return "FAILED_PRECONDITION";
    case StatusCode::kInternal:
      return "INTERNAL";
    case StatusCode::kUnavailable:
      return "UNAVAILABLE";
    case StatusCode::kDataLoss:
      return "DATA_LOSS";
  }
  return "UNKNOWN";
}

}  // namespace ldem
