// SPDX-License-Identifier: Apache-2.0
// SHA-256 (OpenSSL's libcrypto) for checkpoint identities and integrity.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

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
/// Lower-case hexadecimal, 64 characters.
std::string to_hex(const Sha256Digest& digest);

}  // namespace ldem
