// SPDX-License-Identifier: Apache-2.0
#include "remote/connection.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "exit_codes.hpp"

namespace ldem::cli {
namespace {

// Result chunks are up to the daemon's fetch_chunk_bytes (1 MiB by default);
// leave room for larger settings.
constexpr int kMaxReceiveBytes = 64 << 20;
// Keepalive on open calls: a ping after 20 s without data, answered within 10 s.
constexpr int kKeepaliveMs = 20000;
constexpr int kKeepaliveTimeoutMs = 10000;

std::chrono::system_clock::time_point deadline_after(std::chrono::milliseconds timeout) {
  return std::chrono::system_clock::now() + timeout;
}

std::string format_seconds(std::chrono::milliseconds d) {
  std::ostringstream out;
  out << static_cast<double>(d.count()) / 1000 << " s";
  return out.str();
}

/// The value of a binary trailer, if the server sent one.
std::optional<std::string> trailer(const grpc::ClientContext& context, const std::string& key) {
  const auto& trailers = context.GetServerTrailingMetadata();
  const auto it = trailers.find(key);
  if (it == trailers.end()) return std::nullopt;
  return std::string(it->second.data(), it->second.size());
}

}  // namespace

std::string grpc_code_name(grpc::StatusCode code) {
  switch (code) {
    case grpc::StatusCode::OK:
      return "OK";
    case grpc::StatusCode::CANCELLED:
      return "CANCELLED";
    case grpc::StatusCode::UNKNOWN:
      return "UNKNOWN";
    case grpc::StatusCode::INVALID_ARGUMENT:
      return "INVALID_ARGUMENT";
    case grpc::StatusCode::DEADLINE_EXCEEDED:
      return "DEADLINE_EXCEEDED";
    case grpc::StatusCode::NOT_FOUND:
      return "NOT_FOUND";
    case grpc::StatusCode::ALREADY_EXISTS:
      return "ALREADY_EXISTS";
    case grpc::StatusCode::PERMISSION_DENIED:
      return "PERMISSION_DENIED";
    case grpc::StatusCode::RESOURCE_EXHAUSTED:
      return "RESOURCE_EXHAUSTED";
    case grpc::StatusCode::FAILED_PRECONDITION:
      return "FAILED_PRECONDITION";
    case grpc::StatusCode::ABORTED:
      return "ABORTED";
    case grpc::StatusCode::OUT_OF_RANGE:
      return "OUT_OF_RANGE";
    case grpc::StatusCode::UNIMPLEMENTED:
      return "UNIMPLEMENTED";
    case grpc::StatusCode::INTERNAL:
      return "INTERNAL";
    case grpc::StatusCode::UNAVAILABLE:
      return "UNAVAILABLE";
    case grpc::StatusCode::DATA_LOSS:
      return "DATA_LOSS";
    case grpc::StatusCode::UNAUTHENTICATED:
      return "UNAUTHENTICATED";
    default:
      return "UNKNOWN";
  }
}

Result<std::unique_ptr<Connection>> Connection::open(ConnectionSettings settings) {
  std::shared_ptr<grpc::ChannelCredentials> credentials;
  if (settings.tls) {
    grpc::SslCredentialsOptions ssl;
    if (!settings.ca_cert.empty()) {
      std::ifstream in(settings.ca_cert);
      if (!in) {
        return Status(errno == ENOENT ? StatusCode::kNotFound : StatusCode::kUnavailable,
                      settings.ca_cert + " (CA certificate): cannot read: " + std::strerror(errno));
      }
      std::ostringstream pem;
      pem << in.rdbuf();
      ssl.pem_root_certs = pem.str();
    }
    credentials = grpc::SslCredentials(ssl);
  } else {
    credentials = grpc::InsecureChannelCredentials();
  }
  return std::unique_ptr<Connection>(new Connection(std::move(settings), std::move(credentials)));
}

Connection::Connection(ConnectionSettings settings,
                       std::shared_ptr<grpc::ChannelCredentials> credentials)
    : settings_(std::move(settings)) {
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(kMaxReceiveBytes);
  // gRPC's own reconnect backoff (1 s growing to 120 s) would make a call
  // fail at once while the channel waits; keep it as short as the
  // follower's, so that a restarted daemon is found within seconds.
  args.SetInt(GRPC_ARG_INITIAL_RECONNECT_BACKOFF_MS, 250);
  args.SetInt(GRPC_ARG_MIN_RECONNECT_BACKOFF_MS, 250);
  args.SetInt(GRPC_ARG_MAX_RECONNECT_BACKOFF_MS, 5000);
  // A watch of a queued job may be silent for hours: keepalive pings tell a
  // silent stream from a dead daemon or a cut network (the call then fails
  // UNAVAILABLE and the follower reconnects), within kKeepalive + timeout.
  args.SetInt(GRPC_ARG_KEEPALIVE_TIME_MS, kKeepaliveMs);
  args.SetInt(GRPC_ARG_KEEPALIVE_TIMEOUT_MS, kKeepaliveTimeoutMs);
  args.SetInt(GRPC_ARG_KEEPALIVE_PERMIT_WITHOUT_CALLS, 0);
  if (!settings_.tls_server_name.empty()) args.SetSslTargetNameOverride(settings_.tls_server_name);
  channel_ = grpc::CreateCustomChannel(settings_.server, credentials, args);
  stub_ = v1::JobService::NewStub(channel_);
}

std::string Connection::describe_server() const {
  return settings_.server + " (from " + settings_.server_origin.where + ")";
}

std::unique_ptr<grpc::ClientContext> Connection::stream_context() const {
  auto context = std::make_unique<grpc::ClientContext>();
  if (!settings_.token.empty()) context->AddMetadata("authorization", "Bearer " + settings_.token);
  return context;
}

std::unique_ptr<grpc::ClientContext> Connection::unary_context() const {
  auto context = stream_context();
  context->set_deadline(deadline_after(settings_.timeout));
  return context;
}

bool Connection::wait_until_connected() const {
  return channel_->WaitForConnected(deadline_after(settings_.timeout));
}

bool Connection::wait_for_connection(std::chrono::milliseconds limit) const {
  return channel_->WaitForConnected(deadline_after(limit));
}

RemoteError Connection::explain(const grpc::Status& status, const grpc::ClientContext& context,
                                bool scenario_call) const {
  RemoteError e;
  e.code = grpc_code_name(status.error_code());
  e.message = status.error_message();
  if (const auto detail = trailer(context, "ldem-error-bin")) {
    v1::ErrorDetail parsed;
    if (parsed.ParseFromString(*detail)) e.reason = parsed.reason();
  }
  if (const auto report = trailer(context, "ldem-validation-report-bin")) {
    v1::ValidationReport parsed;
    if (parsed.ParseFromString(*report)) {
      for (const v1::FieldViolation& v : parsed.problems()) {
        e.violations.push_back({v.field(), v.reason()});
      }
    }
  }
  // The message lists the problems too; shown once, from the report.
  if (!e.violations.empty()) e.message = e.message.substr(0, e.message.find('\n'));
  const std::string where = describe_server();
  const std::string how_to_set =
      "set the address with --server, LDEM_SERVER or `server = host:port` in " +
      settings_.config_file.string();
  switch (status.error_code()) {
    case grpc::StatusCode::UNAVAILABLE:
      e.exit_code = kExitUnreachable;
      e.message = "cannot reach the ldem server at " + where + ": " + status.error_message() +
                  "\n  is ldemd running there? " + how_to_set;
      break;
    case grpc::StatusCode::DEADLINE_EXCEEDED:
      if (channel_->GetState(false) != GRPC_CHANNEL_READY) {
        e.exit_code = kExitUnreachable;
        e.message = "no connection to the ldem server at " + where + " within " +
                    format_seconds(settings_.timeout) + " (--timeout)\n  " + how_to_set;
      } else {
        e.message = "the ldem server at " + where + " did not answer within " +
                    format_seconds(settings_.timeout) + " (--timeout)";
      }
      break;
    case grpc::StatusCode::UNAUTHENTICATED:
      e.message = "the ldem server at " + where + " wants a valid token (token from " +
                  settings_.token_origin.where + "): " + status.error_message() +
                  "\n  give one with --token-file, LDEM_TOKEN or `token_file =` in " +
                  settings_.config_file.string();
      break;
    case grpc::StatusCode::NOT_FOUND:
      e.exit_code = kExitNotFound;
      break;
    case grpc::StatusCode::INVALID_ARGUMENT:
      e.exit_code = scenario_call ? kExitInvalidScenario : kExitUsage;
      break;
    case grpc::StatusCode::RESOURCE_EXHAUSTED:
      // As for a local run: the scenario cannot run here (exit_code_for).
      e.exit_code = kExitJobFailed;
      break;
    case grpc::StatusCode::CANCELLED:
      // ldemctl never cancels a unary call (a stream it cancels itself is
      // reported otherwise): the server ended it, as it does to calls that
      // arrive while it stops. Nothing was done; running again is safe.
      e.exit_code = kExitUnreachable;
      e.message = "the ldem server at " + where + " ended the call as it was stopping (" +
                  (e.message.empty() ? "CANCELLED" : e.message) +
                  "); nothing was done: run the command again once it is back";
      break;
    default:
      e.exit_code = kExitError;
  }
  return e;
}

}  // namespace ldem::cli
