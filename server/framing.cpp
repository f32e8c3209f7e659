// SPDX-License-Identifier: Apache-2.0
#include "framing.hpp"

#include <google/protobuf/io/coded_stream.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <optional>

namespace ldem::server {
namespace {

// Decodes a varint at the front of `bytes`: the value and its length, or
// nothing when incomplete; a length of 0 flags a malformed varint.
std::optional<std::pair<std::uint64_t, std::size_t>> decode_varint(std::string_view bytes) {
  std::uint64_t value = 0;
  for (std::size_t i = 0; i < bytes.size() && i < 10; ++i) {
    const auto byte = static_cast<std::uint8_t>(bytes[i]);
    value |= std::uint64_t(byte & 0x7F) << (7 * i);
    if ((byte & 0x80) == 0) return std::pair{value, i + 1};
  }
  if (bytes.size() >= 10) return std::pair{std::uint64_t{0}, std::size_t{0}};
  return std::nullopt;
}

}  // namespace

bool write_message(int fd, const google::protobuf::MessageLite& message) {
  std::string frame;
  {
    const std::size_t size = message.ByteSizeLong();
    std::uint8_t header[10];
    const std::uint8_t* end =
        google::protobuf::io::CodedOutputStream::WriteVarint64ToArray(size, header);
    frame.assign(reinterpret_cast<const char*>(header), end - header);
    frame.reserve(frame.size() + size);
    if (!message.AppendToString(&frame)) return false;
  }
  std::size_t written = 0;
  while (written < frame.size()) {
    // MSG_NOSIGNAL: a peer that died is an error to report, not a SIGPIPE.
    ssize_t n = ::send(fd, frame.data() + written, frame.size() - written, MSG_NOSIGNAL);
    // A file (the worker's event spool): plain writes; it has no peer to lose.
    if (n < 0 && errno == ENOTSOCK) n = ::write(fd, frame.data() + written, frame.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    written += std::size_t(n);
  }
  return true;
}

bool MessageReader::fill() {
  if (start_ > 0 && start_ >= buffer_.size() / 2) {
    buffer_.erase(0, start_);
    erased_ += start_;
    start_ = 0;
  }
  char chunk[65536];
  for (;;) {
    const ssize_t n = ::read(fd_, chunk, sizeof chunk);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) error_ = true;
    if (n <= 0) return false;
    buffer_.append(chunk, std::size_t(n));
    return true;
  }
}

bool MessageReader::has_buffered_message() const {
  const std::string_view rest = std::string_view(buffer_).substr(start_);
  const auto header = decode_varint(rest);
  return header && header->second > 0 && rest.size() - header->second >= header->first;
}

MessageReader::Frame MessageReader::next_frame(google::protobuf::MessageLite& message) {
  const std::string_view rest = std::string_view(buffer_).substr(start_);
  const auto header = decode_varint(rest);
  if (!header) return Frame::Partial;
  const auto [size, header_bytes] = *header;
  if (header_bytes == 0 || size > kMaxFrameBytes) return Frame::Bad;
  if (rest.size() - header_bytes < size) return Frame::Partial;
  const bool parsed = message.ParseFromArray(rest.data() + header_bytes, int(size));
  start_ += header_bytes + size;
  return parsed ? Frame::Whole : Frame::Bad;
}

MessageReader::Result MessageReader::read(google::protobuf::MessageLite& message) {
  for (;;) {
    const Frame frame = next_frame(message);
    if (frame == Frame::Whole) return Result::Message;
    if (frame == Frame::Bad) return Result::Error;
    if (!fill()) {
      const bool clean = !error_ && start_ == buffer_.size();
      return clean ? Result::EndOfStream : Result::Error;
    }
  }
}

MessageReader::Result MessageReader::read_available(google::protobuf::MessageLite& message) {
  for (;;) {
    const Frame frame = next_frame(message);
    if (frame == Frame::Whole) return Result::Message;
    if (frame == Frame::Bad) return Result::Error;
    if (!fill()) return error_ ? Result::Error : Result::NotYet;
  }
}

}  // namespace ldem::server
