// SPDX-License-Identifier: Apache-2.0
// Bearer tokens mapped to owners (the tokens file of DaemonConfig), replaced
// whole on SIGHUP.
#pragma once

#include <grpcpp/grpcpp.h>

#include <cstddef>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "common/status.hpp"

namespace ldem::server {

using TokenTable = std::map<std::string, std::string>;  // token -> owner

/// Tokens shorter than this are refused: a token is a password that every
/// call carries, and a short one can be guessed.
inline constexpr std::size_t kMinTokenBytes = 16;

/// Reads lines `<token> <owner>`; blank lines and '#' comments are skipped.
/// A malformed line, a repeated or short token is kInvalidArgument naming the
/// line (never the token); a file that others than its owner and group may
/// read is kFailedPrecondition with the chmod that fixes it.
Result<TokenTable> read_tokens_file(const std::filesystem::path& path);

class Authenticator {
 public:
  /// No tokens: every caller is the anonymous owner "".
  Authenticator() = default;
  explicit Authenticator(TokenTable tokens);

  /// Replaces the tokens (SIGHUP). Calls in flight finish with the table they
  /// started with; an empty table is refused (it would open the daemon to
  /// every caller), so auth cannot be turned off by a reload.
  Status replace(TokenTable tokens);

  bool enabled() const;
  /// The caller's owner from its `authorization: Bearer <token>` metadata, or
  /// UNAUTHENTICATED saying what is missing or wrong.
  std::optional<std::string> owner(const grpc::ServerContextBase& context,
                                   grpc::Status* error) const;

 private:
  std::shared_ptr<const TokenTable> tokens() const;

  mutable std::mutex mutex_;
  std::shared_ptr<const TokenTable> tokens_;  // null: no auth
};

}  // namespace ldem::server
