// SPDX-License-Identifier: Apache-2.0
// Making a file visible whole or not at all: the one implementation behind
// the result file, checkpoints, sidecars and the client's downloads. A file
// is built under a temporary name in its final directory, fsynced, renamed
// over the final name, and the directory fsynced, so that a reader (or a
// crash) sees the old file or the new one, never a part.
#pragma once

#include <filesystem>
#include <string>

#include "common/status.hpp"

namespace ldem {

/// fsync of a file or a directory, so that its data (or a rename into it)
/// survives a crash; kUnavailable naming the path and the system's reason.
Status fsync_path(const std::filesystem::path& path);

/// Renames the complete, fsynced file `from` over `to` (same directory) and
/// fsyncs the directory. kUnavailable naming the file and the system's
/// reason; `from` stays when the rename fails.
Status rename_durably(const std::filesystem::path& from, const std::filesystem::path& to);

/// Writes `text` to `path` through a temporary file in the same directory
/// (written, fsynced, rename_durably). On failure the temporary is removed and
/// the status (kUnavailable) names the file and the system's reason.
Status write_file_atomically(const std::filesystem::path& path, const std::string& text);

}  // namespace ldem
