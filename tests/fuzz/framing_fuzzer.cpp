// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: bytes a worker (or anything else) could leave in its
// event spool or send on a socket -> the daemon's MessageReader ->
// WorkerEvent. Truncated, oversized and garbled frames must come back as
// Error, NotYet or EndOfStream, never a crash; the spool reader (a file read
// as far as it is written) must give the same messages as the socket reader
// and never count more bytes consumed than the file holds.
#include <stdio.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "framing.hpp"
#include "ldem/v1/worker.pb.h"

namespace {

using ldem::server::MessageReader;

std::vector<std::string> read_socket(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> out;
  int fds[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM, 0, fds) != 0) return out;
  // Writes what fits the socket buffer (inputs are capped by -max_len), then
  // closes: the reader sees the bytes and then the end of the stream.
  std::size_t written = 0;
  while (written < size) {
    const ssize_t n = ::write(fds[1], data + written, size - written);
    if (n <= 0) break;
    written += std::size_t(n);
  }
  ::close(fds[1]);
  MessageReader reader(fds[0]);
  ldem::v1::WorkerEvent event;
  for (int i = 0; i < 1000 && reader.read(event) == MessageReader::Result::Message; ++i) {
    out.push_back(event.SerializeAsString());
  }
  ::close(fds[0]);
  return out;
}

std::vector<std::string> read_spool(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> out;
  FILE* file = ::tmpfile();
  if (file == nullptr) return out;
  if (std::fwrite(data, 1, size, file) != size || std::fflush(file) != 0) {
    std::fclose(file);
    return out;
  }
  const int fd = ::dup(::fileno(file));
  ::lseek(fd, 0, SEEK_SET);
  MessageReader reader(fd);
  ldem::v1::WorkerEvent event;
  for (int i = 0; i < 1000 && reader.read_available(event) == MessageReader::Result::Message; ++i) {
    out.push_back(event.SerializeAsString());
  }
  if (reader.consumed() > size) std::abort();
  ::close(fd);
  std::fclose(file);
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (read_socket(data, size) != read_spool(data, size)) std::abort();
  return 0;
}
