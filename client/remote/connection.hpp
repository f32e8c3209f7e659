// SPDX-License-Identifier: Apache-2.0
// The gRPC channel to ldemd: credentials, per-call deadlines and the bearer
// token, and the one place where a failed call becomes a message a person can
// act on and one of ldemctl's exit codes.
#pragma once

#include <grpcpp/grpcpp.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/status.hpp"
#include "ldem/v1/service.grpc.pb.h"
#include "remote/client_config.hpp"

namespace ldem::cli {

/// A failed remote call as ldemctl reports it.
struct RemoteError {
  int exit_code = 1;
  std::string code;     // gRPC's canonical name: "UNAVAILABLE", "NOT_FOUND", ...
  std::string message;  // for people; says where ldemctl tried to connect when it could not
  std::string reason;   // ErrorDetail.reason from the `ldem-error-bin` trailer, if any
  std::vector<FieldViolation> violations;  // from the `ldem-validation-report-bin` trailer
};

class Connection {
 public:
  /// The channel for `settings`; kNotFound / kUnavailable when the CA
  /// certificate file cannot be read. Connecting itself happens lazily.
  static Result<std::unique_ptr<Connection>> open(ConnectionSettings settings);

  v1::JobService::Stub& jobs() { return *stub_; }
  const ConnectionSettings& settings() const { return settings_; }

  /// "127.0.0.1:50551 (from LDEM_SERVER)".
  std::string describe_server() const;

  /// A context for a unary call: the token, and the --timeout as deadline.
  std::unique_ptr<grpc::ClientContext> unary_context() const;
  /// A context for a stream (watch, fetch): the token; no deadline, so that a
  /// long job can be followed to its end.
  std::unique_ptr<grpc::ClientContext> stream_context() const;

  /// Waits up to the --timeout for the channel to connect; false when it
  /// cannot (then calls would fail with UNAVAILABLE).
  bool wait_until_connected() const;
  /// Tries to (re)connect for up to `limit`; true as soon as it is connected.
  bool wait_for_connection(std::chrono::milliseconds limit) const;

  /// Explains a failed call. `scenario_call`: INVALID_ARGUMENT means an
  /// invalid scenario (exit 3) rather than a bad request (exit 2).
  RemoteError explain(const grpc::Status& status, const grpc::ClientContext& context,
                      bool scenario_call = false) const;

 private:
  Connection(ConnectionSettings settings, std::shared_ptr<grpc::ChannelCredentials> credentials);

  ConnectionSettings settings_;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::JobService::Stub> stub_;
};

/// The canonical upper-case name of a gRPC status code.
std::string grpc_code_name(grpc::StatusCode code);

}  // namespace ldem::cli
