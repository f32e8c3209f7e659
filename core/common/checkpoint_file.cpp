// SPDX-License-Identifier: Apache-2.0
// The checkpoint container (docs/checkpoints.md).
#include "common/checkpoint_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <system_error>
#include <utility>

#include "common/atomic_file.hpp"

namespace ldem {
namespace {

namespace fs = std::filesystem;

constexpr char kMagic[8] = {'L', 'D', 'E', 'M', 'C', 'K', 'P', 'T'};
constexpr std::size_t kBufferBytes = std::size_t{1} << 16;
constexpr std::size_t kHashChunkBytes = std::size_t{1} << 20;
constexpr const char* kCorrupt = "CHECKPOINT_CORRUPT";

// Header layout: magic[8], u32 version, u32 header bytes, u64 body bytes,
// SHA-256 of the body [32], u64 reserved (0).
struct Header {
  char magic[8];
  std::uint32_t version;
  std::uint32_t header_bytes;
  std::uint64_t body_bytes;
  std::uint8_t body_sha256[32];
  std::uint64_t reserved;
};
static_assert(sizeof(Header) == CheckpointWriter::kHeaderBytes, "the header is 64 bytes on disk");
static_assert(std::is_trivially_copyable_v<Header>);

std::size_t element_bytes(CheckpointType type) {
  switch (type) {
    case CheckpointType::kF64:
    case CheckpointType::kU64:
    case CheckpointType::kI64:
      return 8;
    case CheckpointType::kF32:
    case CheckpointType::kU32:
    case CheckpointType::kI32:
      return 4;
    case CheckpointType::kU16:
      return 2;
    case CheckpointType::kU8:
      return 1;
  }
  return 0;  // an unknown code read from a file
}

const char* type_name(CheckpointType type) {
  switch (type) {
    case CheckpointType::kF64:
      return "f64";
    case CheckpointType::kF32:
      return "f32";
    case CheckpointType::kU8:
      return "u8";
    case CheckpointType::kU16:
      return "u16";
    case CheckpointType::kU32:
      return "u32";
    case CheckpointType::kU64:
      return "u64";
    case CheckpointType::kI32:
      return "i32";
    case CheckpointType::kI64:
      return "i64";
  }
  return "unknown";
}

std::string os_reason(int error) { return std::generic_category().message(error); }

/// Reads exactly `bytes` at `offset`; false on an I/O error or end of file.
bool read_at(int fd, void* into, std::size_t bytes, std::uint64_t offset, int& error) {
  auto* out = static_cast<std::uint8_t*>(into);
  while (bytes > 0) {
    const ssize_t got = ::pread(fd, out, bytes, off_t(offset));
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) {
      error = got < 0 ? errno : 0;
      return false;
    }
    out += got;
    bytes -= std::size_t(got);
    offset += std::uint64_t(got);
  }
  return true;
}

/// 'name', in single quotes.
std::string quoted(std::string_view name) {
  std::string text(1, '\'');
  text.append(name);
  text.push_back('\'');
  return text;
}

Status corrupt_status(const fs::path& path, const std::string& what) {
  return Status(StatusCode::kDataLoss, "checkpoint " + path.string() + ": " + what, kCorrupt);
}

}  // namespace

// --- CheckpointWriter --------------------------------------------------------

Result<CheckpointWriter> CheckpointWriter::create(const fs::path& path) {
  fs::path partial = path;
  partial += ".partial";
  const int fd = ::open(partial.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    return Status(StatusCode::kUnavailable, "checkpoint " + path.string() + ": cannot create " +
                                                partial.string() + ": " + os_reason(errno));
  }
  CheckpointWriter writer(path, std::move(partial), fd);
  // The header is written last, once the body's length and checksum are known.
  const Header placeholder{};
  writer.append(&placeholder, sizeof placeholder);
  writer.body_bytes_ = 0;
  writer.body_hash_ = Sha256();
  return writer;
}

CheckpointWriter::CheckpointWriter(fs::path path, fs::path partial, int fd)
    : path_(std::move(path)), partial_(std::move(partial)), fd_(fd) {
  buffer_.reserve(kBufferBytes);
}

CheckpointWriter::CheckpointWriter(CheckpointWriter&& other) noexcept
    : path_(std::move(other.path_)),
      partial_(std::move(other.partial_)),
      fd_(std::exchange(other.fd_, -1)),
      buffer_(std::move(other.buffer_)),
      body_bytes_(other.body_bytes_),
      body_hash_(std::move(other.body_hash_)),
      body_digest_(other.body_digest_),
      error_(std::move(other.error_)),
      finished_(std::exchange(other.finished_, true)) {}

CheckpointWriter::~CheckpointWriter() {
  if (!finished_) discard();
}

void CheckpointWriter::discard() {
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
  std::error_code ec;
  fs::remove(partial_, ec);
}

void CheckpointWriter::fail(const std::string& what, int error) {
  if (!error_.ok()) return;
  error_ = Status(StatusCode::kUnavailable,
                  "checkpoint " + path_.string() + ": " + what + ": " + os_reason(error));
}

void CheckpointWriter::flush_buffer() {
  const std::uint8_t* data = buffer_.data();
  std::size_t left = buffer_.size();
  while (left > 0 && error_.ok()) {
    const ssize_t put = ::write(fd_, data, left);
    if (put < 0 && errno == EINTR) continue;
    if (put < 0) {
      fail("cannot write " + partial_.string(), errno);
      break;
    }
    data += put;
    left -= std::size_t(put);
  }
  buffer_.clear();
}

void CheckpointWriter::append(const void* data, std::size_t bytes) {
  if (!error_.ok() || bytes == 0) return;
  body_hash_.update(data, bytes);
  body_bytes_ += bytes;
  const auto* in = static_cast<const std::uint8_t*>(data);
  if (buffer_.size() + bytes <= kBufferBytes) {
    buffer_.insert(buffer_.end(), in, in + bytes);
    return;
  }
  flush_buffer();
  if (bytes <= kBufferBytes) {
    buffer_.insert(buffer_.end(), in, in + bytes);
    return;
  }
  // Large arrays go straight from the caller's memory.
  while (bytes > 0 && error_.ok()) {
    const ssize_t put = ::write(fd_, in, bytes);
    if (put < 0 && errno == EINTR) continue;
    if (put < 0) {
      fail("cannot write " + partial_.string(), errno);
      break;
    }
    in += put;
    bytes -= std::size_t(put);
  }
}

// Record layout: u16 name length, name, u8 type, u64 count, count elements.
void CheckpointWriter::put_raw(std::string_view name, CheckpointType type, std::uint64_t count,
                               const void* data, std::size_t bytes) {
  if (finished_) {
    if (error_.ok()) {
      error_ = Status(StatusCode::kFailedPrecondition,
                      "checkpoint " + path_.string() + ": put after finish()");
    }
    return;
  }
  const auto name_length = std::uint16_t(std::min<std::size_t>(name.size(), 0xFFFF));
  const auto type_code = static_cast<std::uint8_t>(type);
  append(&name_length, sizeof name_length);
  append(name.data(), name_length);
  append(&type_code, sizeof type_code);
  append(&count, sizeof count);
  append(data, bytes);
}

void CheckpointWriter::put_string(std::string_view name, std::string_view text) {
  put(name, std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(text.data()),
                                          text.size()));
}

Status CheckpointWriter::finish() {
  if (finished_) {
    return error_.ok() ? Status(StatusCode::kFailedPrecondition,
                                "checkpoint " + path_.string() + ": finish() called twice")
                       : error_;
  }
  flush_buffer();
  if (error_.ok()) {
    Header header{};
    std::memcpy(header.magic, kMagic, sizeof kMagic);
    header.version = kCheckpointFormatVersion;
    header.header_bytes = kHeaderBytes;
    header.body_bytes = body_bytes_;
    body_digest_ = body_hash_.finish();
    std::memcpy(header.body_sha256, body_digest_.data(), body_digest_.size());
    if (::pwrite(fd_, &header, sizeof header, 0) != ssize_t(sizeof header)) {
      fail("cannot write the header of " + partial_.string(), errno);
    }
  }
  if (error_.ok() && ::fsync(fd_) != 0) fail("cannot fsync " + partial_.string(), errno);
  if (error_.ok()) {
    const int rc = ::close(fd_);
    fd_ = -1;
    if (rc != 0) fail("cannot close " + partial_.string(), errno);
  }
  if (error_.ok()) {
    Status renamed = rename_durably(partial_, path_);
    if (!renamed.ok()) {
      error_ = Status(StatusCode::kUnavailable,
                      "checkpoint " + path_.string() + ": " + renamed.message());
    }
  }
  if (!error_.ok()) discard();
  finished_ = true;
  return error_;
}

// --- CheckpointReader --------------------------------------------------------

Result<CheckpointReader> CheckpointReader::open(const fs::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    const int error = errno;
    if (error == ENOENT) {
      return Status(StatusCode::kNotFound, "checkpoint " + path.string() + " does not exist");
    }
    return Status(StatusCode::kUnavailable,
                  "checkpoint " + path.string() + " cannot be opened: " + os_reason(error));
  }
  CheckpointReader reader(path, fd);
  struct stat info {};
  if (::fstat(fd, &info) != 0) {
    return Status(StatusCode::kUnavailable,
                  "checkpoint " + path.string() + " cannot be read: " + os_reason(errno));
  }
  if (!S_ISREG(info.st_mode)) {
    return Status(StatusCode::kUnavailable, "checkpoint " + path.string() + " is not a file");
  }
  const auto file_bytes = std::uint64_t(info.st_size);
  Header header{};
  int error = 0;
  if (file_bytes < sizeof header) {
    return corrupt_status(path, "truncated: " + std::to_string(file_bytes) +
                                    " bytes, less than the " + std::to_string(sizeof header) +
                                    "-byte header");
  }
  if (!read_at(fd, &header, sizeof header, 0, error)) {
    return Status(StatusCode::kUnavailable,
                  "checkpoint " + path.string() + " cannot be read: " + os_reason(error));
  }
  if (std::memcmp(header.magic, kMagic, sizeof kMagic) != 0) {
    return corrupt_status(path, "not an ldem checkpoint (no LDEMCKPT magic)");
  }
  if (header.version != kCheckpointFormatVersion) {
    return Status(StatusCode::kFailedPrecondition,
                  "checkpoint " + path.string() + " has format version " +
                      std::to_string(header.version) + "; this build reads version " +
                      std::to_string(kCheckpointFormatVersion),
                  "CHECKPOINT_VERSION");
  }
  if (header.header_bytes != sizeof header) {
    return corrupt_status(path, "header size " + std::to_string(header.header_bytes) +
                                    ", expected " + std::to_string(sizeof header));
  }
  const std::uint64_t expected_bytes = sizeof header + header.body_bytes;
  if (file_bytes != expected_bytes) {
    return corrupt_status(path, (file_bytes < expected_bytes ? "truncated: " : "trailing bytes: ") +
                                    std::to_string(file_bytes) + " bytes, the header says " +
                                    std::to_string(expected_bytes));
  }

  // The checksum first: nothing of a damaged body is interpreted.
  {
    Sha256 hash;
    std::vector<std::uint8_t> chunk(std::min<std::uint64_t>(kHashChunkBytes, header.body_bytes));
    for (std::uint64_t done = 0; done < header.body_bytes;) {
      const std::size_t n =
          std::size_t(std::min<std::uint64_t>(chunk.size(), header.body_bytes - done));
      if (!read_at(fd, chunk.data(), n, sizeof header + done, error)) {
        return Status(StatusCode::kUnavailable,
                      "checkpoint " + path.string() + " cannot be read: " + os_reason(error));
      }
      hash.update(chunk.data(), n);
      done += n;
    }
    const Sha256Digest digest = hash.finish();
    reader.body_digest_ = digest;
    if (std::memcmp(digest.data(), header.body_sha256, digest.size()) != 0) {
      Sha256Digest stored;
      std::memcpy(stored.data(), header.body_sha256, stored.size());
      return corrupt_status(
          path, "the body's SHA-256 is " + to_hex(digest) + ", the header says " + to_hex(stored));
    }
  }

  // Index the records.
  std::uint64_t at = sizeof header;
  while (at < expected_bytes) {
    std::uint16_t name_length = 0;
    std::uint8_t type_code = 0;
    std::uint64_t count = 0;
    std::string name;
    bool ok = expected_bytes - at >= sizeof name_length &&
              read_at(fd, &name_length, sizeof name_length, at, error);
    at += sizeof name_length;
    if (ok) {
      ok = expected_bytes - at >= name_length + sizeof type_code + sizeof count;
      name.resize(name_length);
    }
    ok = ok && read_at(fd, name.data(), name_length, at, error) &&
         read_at(fd, &type_code, sizeof type_code, at + name_length, error) &&
         read_at(fd, &count, sizeof count, at + name_length + sizeof type_code, error);
    if (!ok) return corrupt_status(path, "a record header runs past the end of the file");
    at += name_length + sizeof type_code + sizeof count;
    const auto type = static_cast<CheckpointType>(type_code);
    const std::size_t size = element_bytes(type);
    if (size == 0) {
      return corrupt_status(
          path, "record '" + name + "' has unknown type code " + std::to_string(type_code));
    }
    if (count > (expected_bytes - at) / size) {
      return corrupt_status(path, "record '" + name + "' runs past the end of the file");
    }
    if (!reader.index_.emplace(name, Entry{type, count, at}).second) {
      return corrupt_status(path, "record '" + name + "' appears twice");
    }
    at += count * size;
  }
  return reader;
}

CheckpointReader::CheckpointReader(fs::path path, int fd) : path_(std::move(path)), fd_(fd) {}

CheckpointReader::CheckpointReader(CheckpointReader&& other) noexcept
    : path_(std::move(other.path_)),
      fd_(std::exchange(other.fd_, -1)),
      index_(std::move(other.index_)),
      body_digest_(other.body_digest_),
      error_(std::move(other.error_)) {}

CheckpointReader::~CheckpointReader() {
  if (fd_ >= 0) ::close(fd_);
}

void CheckpointReader::fail(Status status) {
  if (error_.ok()) error_ = std::move(status);
}

Status CheckpointReader::corrupt(const std::string& what) const {
  return corrupt_status(path_, what);
}

const CheckpointReader::Entry* CheckpointReader::find(std::string_view name, CheckpointType type) {
  if (!error_.ok()) return nullptr;
  const auto it = index_.find(name);
  if (it == index_.end()) {
    fail(corrupt("has no " + quoted(name)));
    return nullptr;
  }
  if (it->second.type != type) {
    fail(corrupt(quoted(name) + " holds " + type_name(it->second.type) + ", expected " +
                 type_name(type)));
    return nullptr;
  }
  return &it->second;
}

std::size_t CheckpointReader::stored_count(std::string_view name, CheckpointType type,
                                           std::size_t row) {
  const Entry* entry = find(name, type);
  if (entry == nullptr) return 0;
  if (entry->count % row != 0) {
    fail(corrupt(quoted(name) + " has " + std::to_string(entry->count) +
                 " values, not a multiple of " + std::to_string(row)));
    return 0;
  }
  return std::size_t(entry->count);
}

void CheckpointReader::read_raw(std::string_view name, CheckpointType type, std::uint64_t count,
                                void* into, std::size_t bytes) {
  const Entry* entry = find(name, type);
  if (entry == nullptr) return;
  if (entry->count != count) {
    fail(corrupt(quoted(name) + " has " + std::to_string(entry->count) + " values, expected " +
                 std::to_string(count)));
    return;
  }
  int error = 0;
  if (bytes > 0 && !read_at(fd_, into, bytes, entry->offset, error)) {
    fail(Status(StatusCode::kUnavailable,
                "checkpoint " + path_.string() + " cannot be read: " + os_reason(error)));
  }
}

std::string CheckpointReader::read_string(std::string_view name) {
  std::vector<std::uint8_t> bytes;
  read(name, bytes);
  return std::string(bytes.begin(), bytes.end());
}

}  // namespace ldem
