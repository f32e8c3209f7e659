// SPDX-License-Identifier: Apache-2.0
// Writing a small text file whole or not at all (sidecars, reports).
#pragma once

#include <filesystem>
#include <string>

#include "common/status.hpp"

namespace ldem {

/// Writes `text` to `path` through a temporary file in the same directory:
/// written, fsynced, renamed over `path`, and the directory fsynced, so that
/// a reader sees the old file or the new one, never a part. On failure the
/// temporary is removed and the status (kUnavailable) names the file and the
/// system's reason.
Status write_file_atomically(const std::filesystem::path& path, const std::string& text);

}  // namespace ldem
