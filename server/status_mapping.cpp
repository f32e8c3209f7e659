// SPDX-License-Identifier: Apache-2.0
#include "status_mapping.hpp"

#include "ldem/v1/service.pb.h"

namespace ldem::server {

grpc::StatusCode to_grpc_code(StatusCode code) {
  switch (code) {
    case StatusCode::kOk:
      return grpc::StatusCode::OK;
    case StatusCode::kCancelled:
      return grpc::StatusCode::CANCELLED;
    case StatusCode::kInvalidArgument:
      return grpc::StatusCode::INVALID_ARGUMENT;
    case StatusCode::kNotFound:
      return grpc::StatusCode::NOT_FOUND;
    case StatusCode::kResourceExhausted:
      return grpc::StatusCode::RESOURCE_EXHAUSTED;
    case StatusCode::kFailedPrecondition:
      return grpc::StatusCode::FAILED_PRECONDITION;
    case StatusCode::kInternal:
      return grpc::StatusCode::INTERNAL;
    case StatusCode::kUnavailable:
      return grpc::StatusCode::UNAVAILABLE;
    case StatusCode::kDataLoss:
      return grpc::StatusCode::DATA_LOSS;
  }
  return grpc::StatusCode::UNKNOWN;
}

std::string error_detail_bytes(const std::string& reason,
                               const std::map<std::string, std::string>& metadata) {
  v1::ErrorDetail detail;
  detail.set_reason(reason);
  detail.set_domain("ldem.v1");
  for (const auto& [key, value] : metadata) (*detail.mutable_metadata())[key] = value;
  return detail.SerializeAsString();
}

grpc::Status error_status(grpc::ServerContextBase& context, grpc::StatusCode code,
                          const std::string& message, const std::string& reason,
                          const std::map<std::string, std::string>& metadata) {
  context.AddTrailingMetadata(kErrorTrailer, error_detail_bytes(reason, metadata));
  return {code, message};
}

grpc::Status to_grpc(grpc::ServerContextBase& context, const Status& status) {
  if (status.ok()) return grpc::Status::OK;
  std::string message = status.message();
  for (const FieldViolation& v : status.violations()) message += "\n  " + v.field + ": " + v.reason;
  std::string reason = status.reason();
  if (reason.empty()) reason = status_code_name(status.code());
  return error_status(context, to_grpc_code(status.code()), message, reason);
}

}  // namespace ldem::server
