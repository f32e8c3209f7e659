// SPDX-License-Identifier: Apache-2.0
// Length-delimited protobuf messages on a file descriptor (a socket pair
// between the daemon and a worker): a varint length, then the bytes.
#pragma once

#include <google/protobuf/message_lite.h>

#include <cstddef>
#include <string>

namespace ldem::server {

/// Writes one framed message to the socket `fd`, retrying short writes and EINTR.
/// Returns false when the peer is gone or the write failed (errno is set).
bool write_message(int fd, const google::protobuf::MessageLite& message);

/// Reads framed messages from a file descriptor, buffering what arrives.
class MessageReader {
 public:
  explicit MessageReader(int fd) : fd_(fd) {}

  enum class Result { Message, EndOfStream, Error };
  /// Blocks until one whole message is read into `message`. EndOfStream: the
  /// peer closed cleanly between messages; Error: an I/O error, a truncated
  /// or oversized frame, or bytes that do not parse.
  Result read(google::protobuf::MessageLite& message);
  /// True when a whole message is already buffered (read() will not block).
  bool has_buffered_message() const;

 private:
  bool fill();  // reads more bytes; false at end of stream or error
  int fd_;
  std::string buffer_;
  std::size_t start_ = 0;
  bool error_ = false;
};

/// The largest frame accepted (a scenario with a long tabulated function
/// stays far below).
inline constexpr std::size_t kMaxFrameBytes = 64u << 20;

}  // namespace ldem::server
