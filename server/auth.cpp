// SPDX-License-Identifier: Apache-2.0
#include "auth.hpp"

#include <openssl/crypto.h>

#include <fstream>
#include <sstream>

namespace ldem::server {

Result<Authenticator> Authenticator::from_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) return Status(StatusCode::kNotFound, "cannot read the tokens file " + path.string());
  Authenticator auth;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    std::istringstream words(line);
    std::string token, owner, extra;
    if (!(words >> token)) continue;
    const std::string where = path.string() + ":" + std::to_string(number);
    if (!(words >> owner) || (words >> extra)) {
      return Status(StatusCode::kInvalidArgument,
                    where + ": expected `<token> <owner>`, two words");
    }
    if (!auth.owners_.emplace(token, owner).second) {
      return Status(StatusCode::kInvalidArgument, where + ": this token is already listed");
    }
  }
  if (auth.owners_.empty()) {
    return Status(StatusCode::kInvalidArgument, path.string() + ": no tokens in the file");
  }
  return auth;
}

std::optional<std::string> Authenticator::owner(const grpc::ServerContextBase& context,
                                                grpc::Status* error) const {
  if (!enabled()) return std::string();
  const auto& metadata = context.client_metadata();
  const auto it = metadata.find("authorization");
  if (it == metadata.end()) {
    *error = grpc::Status(grpc::StatusCode::UNAUTHENTICATED,
                          "missing `authorization: Bearer <token>` metadata");
    return std::nullopt;
  }
  const std::string value(it->second.data(), it->second.size());
  constexpr std::string_view kScheme = "Bearer ";
  if (value.rfind(kScheme, 0) != 0) {
    *error = grpc::Status(grpc::StatusCode::UNAUTHENTICATED,
                          "the authorization metadata must be `Bearer <token>`");
    return std::nullopt;
  }
  const std::string token = value.substr(kScheme.size());
  // Every token is compared, in constant time, so that timing does not tell
  // how much of a guess was right.
  std::optional<std::string> found;
  for (const auto& [known, owner] : owners_) {
    if (known.size() == token.size() &&
        CRYPTO_memcmp(known.data(), token.data(), token.size()) == 0) {
      found = owner;
    }
  }
  if (!found) *error = grpc::Status(grpc::StatusCode::UNAUTHENTICATED, "unknown token");
  return found;
}

}  // namespace ldem::server
