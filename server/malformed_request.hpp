// SPDX-License-Identifier: Apache-2.0
// A request whose bytes do not parse as its protobuf message. gRPC 1.51's
// callback handlers answer it UNIMPLEMENTED with an empty message (a TODO in
// grpcpp/impl/codegen/server_callback_handlers.h), which reads as "no such
// method"; this interceptor turns that answer into INVALID_ARGUMENT,
// reason MALFORMED_REQUEST, naming the method.
#pragma once

#include <grpcpp/support/server_interceptor.h>

namespace ldem::server {

class MalformedRequestInterceptorFactory final
    : public grpc::experimental::ServerInterceptorFactoryInterface {
 public:
  grpc::experimental::Interceptor* CreateServerInterceptor(
      grpc::experimental::ServerRpcInfo* info) override;
};

}  // namespace ldem::server
