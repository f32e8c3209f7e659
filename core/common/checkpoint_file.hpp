// SPDX-License-Identifier: Apache-2.0
// The checkpoint container (docs/checkpoints.md): a 64-byte header (magic,
// format version, body length, SHA-256 of the body) and a body of named,
// typed arrays. Written atomically; read back only after the checksum
// matched. It knows nothing of what it holds: the solver state's
// serialisation is solver/state_io, a run's checkpoint run/run_checkpoint.
#pragma once

#include <array>
#include <bit>
#include <cstdint>
#include <filesystem>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "common/sha256.hpp"
#include "common/status.hpp"

namespace ldem {

static_assert(std::endian::native == std::endian::little,
              "checkpoints store arrays in the host's byte order, which must be little-endian");

// 3: probes keep acceleration; 4: rows padded to whole vectors (LatticeGrid::row_stride)
inline constexpr std::uint32_t kCheckpointFormatVersion = 4;

/// The element type of a stored array (its code is on disk: never renumber).
enum class CheckpointType : std::uint8_t {
  kF64 = 1,
  kF32 = 2,
  kU8 = 3,
  kU16 = 4,
  kU32 = 5,
  kU64 = 6,
  kI32 = 7,
  kI64 = 8,
};

/// The stored type of each supported element type; others do not compile.
template <typename T>
struct CheckpointTypeOf;
template <>
struct CheckpointTypeOf<double> : std::integral_constant<CheckpointType, CheckpointType::kF64> {};
template <>
struct CheckpointTypeOf<float> : std::integral_constant<CheckpointType, CheckpointType::kF32> {};
template <>
struct CheckpointTypeOf<std::uint8_t>
    : std::integral_constant<CheckpointType, CheckpointType::kU8> {};
template <>
struct CheckpointTypeOf<std::uint16_t>
    : std::integral_constant<CheckpointType, CheckpointType::kU16> {};
template <>
struct CheckpointTypeOf<std::uint32_t>
    : std::integral_constant<CheckpointType, CheckpointType::kU32> {};
template <>
struct CheckpointTypeOf<std::uint64_t>
    : std::integral_constant<CheckpointType, CheckpointType::kU64> {};
template <>
struct CheckpointTypeOf<std::int32_t>
    : std::integral_constant<CheckpointType, CheckpointType::kI32> {};
template <>
struct CheckpointTypeOf<std::int64_t>
    : std::integral_constant<CheckpointType, CheckpointType::kI64> {};

template <typename T>
concept CheckpointElement = requires {
  CheckpointTypeOf<T>::value;
};

/// Writes one checkpoint. The file is built as `<path>.partial` in the same
/// directory; finish() fsyncs it, renames it over `<path>` and fsyncs the
/// directory, so `<path>` is always either the previous checkpoint or the new
/// one, complete. A writer destroyed before finish() removes its temporary file.
///
/// Errors are sticky: the first failed write is kept, later puts do nothing,
/// and finish() returns it (kUnavailable naming the file and the OS reason).
/// Not thread-safe.
class CheckpointWriter {
 public:
  /// Creates (truncates) `<path>.partial`; kUnavailable when that fails.
  static Result<CheckpointWriter> create(const std::filesystem::path& path);

  CheckpointWriter(CheckpointWriter&& other) noexcept;
  CheckpointWriter& operator=(CheckpointWriter&&) = delete;
  CheckpointWriter(const CheckpointWriter&) = delete;
  ~CheckpointWriter();

  /// Stores `values` under `name` (unique within the file; not checked here).
  template <CheckpointElement T>
  void put(std::string_view name, std::span<const T> values) {
    put_raw(name, CheckpointTypeOf<T>::value, values.size(), values.data(), values.size_bytes());
  }
  template <CheckpointElement T, typename Allocator>
  void put(std::string_view name, const std::vector<T, Allocator>& values) {
    put(name, std::span<const T>(values.data(), values.size()));
  }
  /// Rows of N values, stored flat (rows * N elements).
  template <CheckpointElement T, std::size_t N>
  void put(std::string_view name, const std::vector<std::array<T, N>>& rows) {
    static_assert(sizeof(std::array<T, N>) == N * sizeof(T));
    put(name, std::span<const T>(rows.empty() ? nullptr : rows.front().data(), rows.size() * N));
  }
  template <CheckpointElement T>
  void put_scalar(std::string_view name, T value) {
    put(name, std::span<const T>(&value, 1));
  }
  void put_string(std::string_view name, std::string_view text);

  /// Completes the file (header with length and checksum, fsync, rename, fsync
  /// of the directory). Returns the first error of any put, or of finishing.
  Status finish();

  /// The SHA-256 of the body, once finish() succeeded (what a reader's
  /// body_sha256() gives for the file).
  const Sha256Digest& body_sha256() const { return body_digest_; }
  /// Bytes written so far, header included.
  std::uint64_t bytes_written() const { return kHeaderBytes + body_bytes_; }
  const std::filesystem::path& path() const { return path_; }

  static constexpr std::size_t kHeaderBytes = 64;

 private:
  CheckpointWriter(std::filesystem::path path, std::filesystem::path partial, int fd);
  void put_raw(std::string_view name, CheckpointType type, std::uint64_t count, const void* data,
               std::size_t bytes);
  void append(const void* data, std::size_t bytes);
  void flush_buffer();
  void fail(const std::string& what, int error);
  void discard();

  std::filesystem::path path_, partial_;
  int fd_ = -1;
  std::vector<std::uint8_t> buffer_;  // small writes gathered into larger ones
  std::uint64_t body_bytes_ = 0;
  Sha256 body_hash_;
  Sha256Digest body_digest_{};
  Status error_;
  bool finished_ = false;
};

/// Reads one checkpoint. open() verifies everything about the file before
/// anything is used: kNotFound when it does not exist, kUnavailable when it
/// cannot be read, kDataLoss (reason CHECKPOINT_CORRUPT) when it is truncated,
/// not a checkpoint, or its checksum or layout does not match, and
/// kFailedPrecondition (reason CHECKPOINT_VERSION) for another format version.
///
/// The reads are sticky like the writer's puts: the first missing name, wrong
/// type or wrong length is kept (kDataLoss, CHECKPOINT_CORRUPT, naming the
/// array), later reads do nothing, and status() returns it. Not thread-safe.
class CheckpointReader {
 public:
  static Result<CheckpointReader> open(const std::filesystem::path& path);

  CheckpointReader(CheckpointReader&& other) noexcept;
  CheckpointReader& operator=(CheckpointReader&&) = delete;
  CheckpointReader(const CheckpointReader&) = delete;
  ~CheckpointReader();

  bool has(std::string_view name) const { return index_.count(std::string(name)) > 0; }
  /// Reads `name` into `into`, which must have exactly the stored length.
  template <CheckpointElement T>
  void read(std::string_view name, std::span<T> into) {
    read_raw(name, CheckpointTypeOf<T>::value, into.size(), into.data(), into.size_bytes());
  }
  /// Reads `name` into `into`, resized to the stored length.
  template <CheckpointElement T, typename Allocator>
  void read(std::string_view name, std::vector<T, Allocator>& into) {
    into.resize(stored_count(name, CheckpointTypeOf<T>::value, 1));
    read(name, std::span<T>(into.data(), into.size()));
  }
  template <CheckpointElement T, std::size_t N>
  void read(std::string_view name, std::vector<std::array<T, N>>& rows) {
    rows.resize(stored_count(name, CheckpointTypeOf<T>::value, N) / N);
    read(name, std::span<T>(rows.empty() ? nullptr : rows.front().data(), rows.size() * N));
  }
  template <CheckpointElement T>
  T read_scalar(std::string_view name) {
    T value{};
    read(name, std::span<T>(&value, 1));
    return value;
  }
  std::string read_string(std::string_view name);

  /// Records a failure found by the caller (e.g. a value out of range),
  /// unless an earlier one is already kept.
  void fail(Status status);
  /// kDataLoss (reason CHECKPOINT_CORRUPT) naming this file and `what`.
  Status corrupt(const std::string& what) const;
  /// The SHA-256 of the body, verified by open().
  const Sha256Digest& body_sha256() const { return body_digest_; }
  /// The first failed read, or ok.
  const Status& status() const { return error_; }
  const std::filesystem::path& path() const { return path_; }

 private:
  struct Entry {
    CheckpointType type;
    std::uint64_t count;
    std::uint64_t offset;  // of the data, from the start of the file
  };
  CheckpointReader(std::filesystem::path path, int fd);
  /// The stored element count of `name`, checked to be a multiple of `row`;
  /// 0 after an error.
  std::size_t stored_count(std::string_view name, CheckpointType type, std::size_t row);
  void read_raw(std::string_view name, CheckpointType type, std::uint64_t count, void* into,
                std::size_t bytes);
  const Entry* find(std::string_view name, CheckpointType type);

  std::filesystem::path path_;
  int fd_ = -1;
  std::map<std::string, Entry, std::less<>> index_;
  Sha256Digest body_digest_{};
  Status error_;
};

}  // namespace ldem
