// SPDX-License-Identifier: Apache-2.0
// ldem::Status -> grpc::Status (AIP-193), the only place codes are mapped:
// the canonical code, a message for people, and an ErrorDetail in the
// `ldem-error-bin` trailer for programs.
#pragma once

#include <grpcpp/grpcpp.h>

#include <map>
#include <string>

#include "common/status.hpp"

namespace ldem::server {

inline constexpr const char* kErrorTrailer = "ldem-error-bin";
inline constexpr const char* kValidationReportTrailer = "ldem-validation-report-bin";

grpc::StatusCode to_grpc_code(StatusCode code);

/// The bytes of the `ldem-error-bin` trailer: an ErrorDetail.
std::string error_detail_bytes(const std::string& reason,
                               const std::map<std::string, std::string>& metadata = {});

/// An error status whose ErrorDetail (reason, metadata) is added to the
/// call's trailing metadata.
grpc::Status error_status(grpc::ServerContextBase& context, grpc::StatusCode code,
                          const std::string& message, const std::string& reason,
                          const std::map<std::string, std::string>& metadata = {});

/// The core's Status as a gRPC one: its message with one line per field
/// violation, and its reason (or one derived from the code).
grpc::Status to_grpc(grpc::ServerContextBase& context, const Status& status);

}  // namespace ldem::server
