// SPDX-License-Identifier: Apache-2.0
#include "malformed_request.hpp"

#include <atomic>
#include <string>

#include "status_mapping.hpp"

namespace ldem::server {
namespace {

using grpc::experimental::InterceptionHookPoints;

class MalformedRequestInterceptor final : public grpc::experimental::Interceptor {
 public:
  explicit MalformedRequestInterceptor(std::string method) : method_(std::move(method)) {}

  void Intercept(grpc::experimental::InterceptorBatchMethods* methods) override {
    // The request's bytes arrived but did not become a message.
    if (methods->QueryInterceptionHookPoint(InterceptionHookPoints::POST_RECV_MESSAGE) &&
        methods->GetRecvMessage() == nullptr) {
      malformed_ = true;
    }
    if (malformed_ &&
        methods->QueryInterceptionHookPoint(InterceptionHookPoints::PRE_SEND_STATUS)) {
      const grpc::Status sent = methods->GetSendStatus();
      if (sent.error_code() == grpc::StatusCode::UNIMPLEMENTED && sent.error_message().empty()) {
        methods->ModifySendStatus(grpc::Status(
            grpc::StatusCode::INVALID_ARGUMENT,
            "the request to " + method_ +
                " does not parse as its protobuf message (a client built from another schema, "
                "or damaged bytes)"));
        methods->GetSendTrailingMetadata()->emplace(
            kErrorTrailer, error_detail_bytes("MALFORMED_REQUEST", {{"method", method_}}));
      }
    }
    methods->Proceed();
  }

 private:
  const std::string method_;
  std::atomic<bool> malformed_{false};  // the hook points may run on different threads
};

}  // namespace

grpc::experimental::Interceptor* MalformedRequestInterceptorFactory::CreateServerInterceptor(
    grpc::experimental::ServerRpcInfo* info) {
  return new MalformedRequestInterceptor(info->method());
}

}  // namespace ldem::server
