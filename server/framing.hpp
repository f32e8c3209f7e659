// SPDX-License-Identifier: Apache-2.0
// Length-delimited protobuf messages on a file descriptor (the socket that
// carries a worker's start, the spool file of its events): a varint length,
// then the bytes.
#pragma once

#include <google/protobuf/message_lite.h>

#include <cstddef>
#include <cstdint>
#include <string>

namespace ldem::server {

/// Writes one framed message to the socket or file `fd`, retrying short
/// writes and EINTR. Returns false when the peer is gone or the write failed
/// (errno is set).
bool write_message(int fd, const google::protobuf::MessageLite& message);

/// Reads framed messages from a file descriptor, buffering what arrives.
class MessageReader {
 public:
  /// `offset`: where in the stream `fd` is positioned (what consumed() counts from).
  explicit MessageReader(int fd, std::uint64_t offset = 0) : fd_(fd), erased_(offset) {}

  enum class Result { Message, EndOfStream, Error, NotYet };
  /// Blocks until one whole message is read into `message`. EndOfStream: the
  /// peer closed cleanly between messages; Error: an I/O error, a truncated
  /// or oversized frame, or bytes that do not parse.
  Result read(google::protobuf::MessageLite& message);
  /// For a file that another process appends to: the next whole message, or
  /// NotYet when the file ends before one (it may still be being written).
  Result read_available(google::protobuf::MessageLite& message);
  /// True when a whole message is already buffered (read() will not block).
  bool has_buffered_message() const;
  /// Bytes of the stream taken by the messages read so far (from `offset`).
  std::uint64_t consumed() const { return erased_ + start_; }

 private:
  enum class Frame { Whole, Partial, Bad };
  Frame next_frame(google::protobuf::MessageLite& message);  // from the buffer
  bool fill();  // reads more bytes; false at end of stream or error
  int fd_;
  std::string buffer_;
  std::size_t start_ = 0;
  std::uint64_t erased_ = 0;  // bytes dropped from the front of buffer_, with the offset
  bool error_ = false;
};

/// The largest frame accepted (a scenario with a long tabulated function
/// stays far below).
inline constexpr std::size_t kMaxFrameBytes = 64u << 20;

}  // namespace ldem::server
