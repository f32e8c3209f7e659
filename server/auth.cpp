// SPDX-License-Identifier: Apache-2.0
#include "auth.hpp"

#include <openssl/crypto.h>
#include <sys/stat.h>

#include <fstream>
#include <sstream>

namespace ldem::server {

Result<TokenTable> read_tokens_file(const std::filesystem::path& path) {
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0) {
    return Status(StatusCode::kNotFound, "cannot read the tokens file " + path.string());
  }
  if ((info.st_mode & S_IROTH) != 0) {
    return Status(StatusCode::kFailedPrecondition,
                  "the tokens file " + path.string() +
                      " is readable by every user of this machine; run `chmod o-rwx " +
                      path.string() + "` (or chmod 600) and start again");
  }
  std::ifstream in(path);
  if (!in) return Status(StatusCode::kNotFound, "cannot read the tokens file " + path.string());
  TokenTable tokens;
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
    if (token.size() < kMinTokenBytes) {
      return Status(StatusCode::kInvalidArgument,
                    where + ": the token has " + std::to_string(token.size()) +
                        " characters; use at least " + std::to_string(kMinTokenBytes) +
                        " (e.g. `openssl rand -hex 24`)");
    }
    if (!tokens.emplace(token, owner).second) {
      return Status(StatusCode::kInvalidArgument, where + ": this token is already listed");
    }
  }
  if (tokens.empty()) {
    return Status(StatusCode::kInvalidArgument, path.string() + ": no tokens in the file");
  }
  return tokens;
}

Authenticator::Authenticator(TokenTable tokens)
    : tokens_(std::make_shared<const TokenTable>(std::move(tokens))) {}

Status Authenticator::replace(TokenTable tokens) {
  if (tokens.empty()) return Status(StatusCode::kInvalidArgument, "no tokens to replace with");
  auto table = std::make_shared<const TokenTable>(std::move(tokens));
  std::lock_guard lock(mutex_);
  if (!tokens_) {
    return Status(StatusCode::kFailedPrecondition,
                  "the daemon started without a tokens file; restart it to enable auth");
  }
  tokens_ = std::move(table);
  return {};
}

std::shared_ptr<const TokenTable> Authenticator::tokens() const {
  std::lock_guard lock(mutex_);
  return tokens_;
}

bool Authenticator::enabled() const { return tokens() != nullptr; }

std::optional<std::string> Authenticator::owner(const grpc::ServerContextBase& context,
                                                grpc::Status* error) const {
  const std::shared_ptr<const TokenTable> table = tokens();
  if (!table) return std::string();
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
  for (const auto& [known, known_owner] : *table) {
    if (known.size() == token.size() &&
        CRYPTO_memcmp(known.data(), token.data(), token.size()) == 0) {
      found = known_owner;
    }
  }
  if (!found) *error = grpc::Status(grpc::StatusCode::UNAUTHENTICATED, "unknown token");
  return found;
}

}  // namespace ldem::server
