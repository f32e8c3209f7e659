// SPDX-License-Identifier: Apache-2.0
// FetchResult: a result file in chunks, read with pread as each write
// completes. The file is opened once, so a retention sweep or a delete that
// unlinks it meanwhile does not cut the download short.
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "stream_reactors.hpp"

namespace ldem::server {
namespace {

class FetchReactor final : public grpc::ServerWriteReactor<v1::ResultChunk> {
 public:
  FetchReactor(int fd, std::uint64_t offset, std::uint64_t size, std::string sha256,
               std::uint32_t chunk_bytes)
      : fd_(fd),
        offset_(offset),
        size_(size),
        sha256_(std::move(sha256)),
        chunk_bytes_(chunk_bytes) {}
  ~FetchReactor() override { ::close(fd_); }

  void OnWriteDone(bool ok) override {
    if (!ok) return Finish(grpc::Status(grpc::StatusCode::CANCELLED, "the client went away"));
    next();
  }
  void OnDone() override { delete this; }

  // Called once to start, then from each OnWriteDone: one write in flight.
  void next() {
    if (offset_ >= size_ && sent_any_) return Finish(grpc::Status::OK);
    const std::uint64_t count = std::min<std::uint64_t>(chunk_bytes_, size_ - offset_);
    std::string data(count, '\0');
    std::size_t got = 0;
    while (got < count) {
      const ssize_t n = ::pread(fd_, data.data() + got, count - got, off_t(offset_ + got));
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        return Finish(grpc::Status(grpc::StatusCode::DATA_LOSS,
                                   "cannot read the result file at byte " +
                                       std::to_string(offset_ + got) + ": " +
                                       (n == 0 ? "it is shorter than recorded" : strerror(errno))));
      }
      got += std::size_t(n);
    }
    chunk_.set_offset(offset_);
    chunk_.set_data(std::move(data));
    chunk_.set_total_size(size_);
    chunk_.set_sha256(sha256_);
    offset_ += count;
    sent_any_ = true;
    StartWrite(&chunk_);
  }

 private:
  const int fd_;
  std::uint64_t offset_;
  const std::uint64_t size_;
  const std::string sha256_;
  const std::uint32_t chunk_bytes_;
  bool sent_any_ =
      false;  // a fetch from offset == size still gets one (empty) chunk with the facts
  v1::ResultChunk chunk_;
};

}  // namespace

grpc::ServerWriteReactor<v1::ResultChunk>* fetch_result(const std::filesystem::path& path,
                                                        std::uint64_t offset, std::uint64_t size,
                                                        std::string sha256,
                                                        std::uint32_t chunk_bytes) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    return refuse<v1::ResultChunk>(
        grpc::Status(grpc::StatusCode::DATA_LOSS,
                     "cannot open the result file: " + std::string(strerror(errno))));
  }
  auto* reactor = new FetchReactor(fd, offset, size, std::move(sha256), chunk_bytes);
  reactor->next();
  return reactor;
}

}  // namespace ldem::server
