// SPDX-License-Identifier: Apache-2.0
// Bearer tokens mapped to owners (the tokens file of DaemonConfig).
#pragma once

#include <grpcpp/grpcpp.h>

#include <filesystem>
#include <map>
#include <optional>
#include <string>

#include "common/status.hpp"

namespace ldem::server {

class Authenticator {
 public:
  /// No tokens: every caller is the anonymous owner "".
  Authenticator() = default;
  /// Reads lines `<token> <owner>`; blank lines and '#' comments are skipped.
  /// A malformed line or a repeated token is kInvalidArgument naming the line.
  static Result<Authenticator> from_file(const std::filesystem::path& path);

  bool enabled() const { return !owners_.empty(); }
  /// The caller's owner from its `authorization: Bearer <token>` metadata, or
  /// UNAUTHENTICATED saying what is missing or wrong.
  std::optional<std::string> owner(const grpc::ServerContextBase& context,
                                   grpc::Status* error) const;

 private:
  std::map<std::string, std::string> owners_;  // token -> owner
};

}  // namespace ldem::server
