// SPDX-License-Identifier: Apache-2.0
#include "common/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <system_error>

namespace ldem {
namespace {

namespace fs = std::filesystem;

Status os_error(const std::string& what, int error) {
  return Status(StatusCode::kUnavailable,
                "cannot " + what + ": " + std::generic_category().message(error));
}

}  // namespace

Status fsync_path(const fs::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    return os_error("open " + path.string() + " to fsync it", errno);
  }
  const int rc = ::fsync(fd);
  const int error = errno;
  ::close(fd);
  return rc == 0 ? Status{} : os_error("fsync " + path.string(), error);
}

Status rename_durably(const fs::path& from, const fs::path& to) {
  if (::rename(from.c_str(), to.c_str()) != 0) {
    return os_error("rename " + from.string() + " to " + to.filename().string(), errno);
  }
  return fsync_path(to.has_parent_path() ? to.parent_path() : fs::path("."));
}

Status write_file_atomically(const fs::path& path, const std::string& text) {
  const fs::path temporary = path.string() + ".tmp." + std::to_string(::getpid());
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    return os_error("create " + temporary.string(), errno);
  }
  std::size_t written = 0;
  while (written < text.size()) {
    const ssize_t n = ::write(fd, text.data() + written, text.size() - written);
    if (n < 0 && errno == EINTR) {
      continue;
    }
    if (n < 0) {
      const int error = errno;
      (void)::close(fd);
      (void)::unlink(temporary.c_str());
      return os_error("write " + temporary.string(), error);
    }
    written += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    const int error = errno;
    (void)::unlink(temporary.c_str());
    return os_error("write " + temporary.string(), error);
  }
  Status renamed = rename_durably(temporary, path);
  if (!renamed.ok() && ::access(temporary.c_str(), F_OK) == 0) {
    (void)::unlink(temporary.c_str());
  }
  return renamed;
}

}  // namespace ldem
