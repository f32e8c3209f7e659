// SPDX-License-Identifier: Apache-2.0
// The SHA-256 of a file, to check a downloaded result against the daemon's.
#pragma once

#include <filesystem>
#include <string>

#include "common/status.hpp"

namespace ldem::cli {

/// Lower-case hex SHA-256 of the whole file (OpenSSL's libcrypto);
/// kUnavailable naming the file when it cannot be read.
Result<std::string> file_sha256(const std::filesystem::path& path);

}  // namespace ldem::cli
