// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: bytes a worker (or anything on its socket) could send ->
// the daemon's MessageReader -> WorkerEvent. Truncated, oversized and
// garbled frames must come back as Error or EndOfStream, never a crash.
#include <sys/socket.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>

#include "framing.hpp"
#include "ldem/v1/worker.pb.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  int fds[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM, 0, fds) != 0) return 0;
  // Writes what fits the socket buffer (inputs are capped by -max_len), then
  // closes: the reader sees the bytes and then the end of the stream.
  std::size_t written = 0;
  while (written < size) {
    const ssize_t n = ::write(fds[1], data + written, size - written);
    if (n <= 0) break;
    written += std::size_t(n);
  }
  ::close(fds[1]);
  ldem::server::MessageReader reader(fds[0]);
  ldem::v1::WorkerEvent event;
  for (int i = 0; i < 1000; ++i) {
    if (reader.read(event) != ldem::server::MessageReader::Result::Message) break;
  }
  ::close(fds[0]);
  return 0;
}
