// SPDX-License-Identifier: Apache-2.0
#include "render/transfer_display.hpp"

#include <unistd.h>

#include <algorithm>

#include "remote/job_format.hpp"
#include "render/progress_display.hpp"

namespace ldem::cli {

TransferDisplay::TransferDisplay(std::FILE* out, bool quiet, std::string what)
    : out_(out),
      quiet_(quiet),
      terminal_(isatty(fileno(out)) != 0),
      what_(std::move(what)),
      start_(wall_clock_now()) {}

void TransferDisplay::update(std::uint64_t done, std::uint64_t total, std::uint64_t fresh) {
  if (quiet_) return;
  const double now = wall_clock_now();
  const double fraction = total ? double(done) / double(total) : 1.0;
  const double rate = fresh / std::max(now - start_, 1e-6);
  const double eta = rate > 0 ? double(total - done) / rate : 0;
  if (terminal_) {
    constexpr int kWidth = 24;
    std::string bar(std::clamp(int(fraction * kWidth), 0, kWidth), '#');
    bar.resize(kWidth, '.');
    std::fprintf(out_, "\rfetching %s [%s] %5.1f%%  %s/%s  %s/s  ETA %.1f s\x1b[K", what_.c_str(),
                 bar.c_str(), 100 * fraction, format_bytes(double(done)).c_str(),
                 format_bytes(double(total)).c_str(), format_bytes(rate).c_str(), eta);
    line_open_ = true;
  } else {
    if (now - last_plain_ < 2.0 && done != total) return;
    last_plain_ = now;
    std::fprintf(out_, "%s fetching %s: %llu/%llu bytes (%.1f%%) %s/s\n",
                 utc_timestamp(now).c_str(), what_.c_str(), static_cast<unsigned long long>(done),
                 static_cast<unsigned long long>(total), 100 * fraction,
                 format_bytes(rate).c_str());
  }
  std::fflush(out_);
}

void TransferDisplay::finish() {
  if (line_open_) std::fputc('\n', out_);
  line_open_ = false;
}

}  // namespace ldem::cli
