// SPDX-License-Identifier: Apache-2.0
// SHA-256 (OpenSSL's libcrypto): checkpoint identities and integrity, and the
// hash of a result file that the daemon publishes and the client checks.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>

#include "common/status.hpp"

namespace ldem {

using Sha256Digest = std::array<std::uint8_t, 32>;

/// An incremental SHA-256. Not thread-safe; movable, not copyable.
class Sha256 {
 public:
  Sha256();
  ~Sha256();
  Sha256(Sha256&&) noexcept;
  Sha256& operator=(Sha256&&) noexcept;

  void update(const void* data, std::size_t bytes);
  /// The digest of everything given so far; the hash then starts afresh.
  Sha256Digest finish();

 private:
  struct Context;
  std::unique_ptr<Context> context_;
};

/// The SHA-256 of `bytes`.
Sha256Digest sha256(std::string_view bytes);
/// The SHA-256 of a whole file; kUnavailable naming the file and the OS
/// reason when it cannot be read.
Result<Sha256Digest> sha256_of_file(const std::filesystem::path& path);
/// Lower-case hexadecimal, 64 characters.
std::string to_hex(const Sha256Digest& digest);

}  // namespace ldem
