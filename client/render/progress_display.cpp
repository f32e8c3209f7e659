// SPDX-License-Identifier: Apache-2.0
#include "render/progress_display.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <string>

namespace ldem::cli {
namespace {

// Plain lines (a log, a pipe) come at most this often, in seconds.
constexpr double kPlainInterval = 2.0;

}  // namespace

double wall_clock_now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::string utc_timestamp(double wall_time) {
  const std::time_t seconds = static_cast<std::time_t>(wall_time);
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return buf;
}

ProgressDisplay::ProgressDisplay(std::FILE* out, bool quiet)
    : ProgressDisplay(out, quiet, isatty(fileno(out)) != 0) {}

ProgressDisplay::ProgressDisplay(std::FILE* out, bool quiet, bool terminal)
    : out_(out), quiet_(quiet), terminal_(terminal) {}

void ProgressDisplay::on_progress(const Progress& p) { show(p, wall_clock_now()); }

void ProgressDisplay::show(const Progress& p, double wall_time) {
  if (quiet_) return;
  const double relative =
      std::abs(energy_.residual) / std::max(std::abs(energy_.external_work), 1e-300);
  if (terminal_) {
    constexpr int kWidth = 28;
    const int filled = std::clamp(int(p.fraction * kWidth), 0, kWidth);
    std::string bar(filled, '#');
    bar.resize(kWidth, '.');
    std::fprintf(out_,
                 "\r[%s] %5.1f%%  t %.4g/%.4g s  %.3g bar/s  ETA %5.1f s  Ek %.3g J  Ee %.3g J  "
                 "res %.1e\x1b[K",
                 bar.c_str(), 100 * p.fraction, p.time, p.end_time, p.bar_updates_per_second,
                 p.eta_seconds, energy_.kinetic, energy_.elastic, relative);
    line_open_ = true;
  } else {
    if (wall_time - last_plain_time_ < kPlainInterval && p.step != p.total_steps) return;
    last_plain_time_ = wall_time;
    std::fprintf(out_,
                 "%s step %llu/%llu t=%.6g s (%.1f%%) %.3g bar updates/s ETA %.1f s "
                 "kinetic=%.4g J elastic=%.4g J work=%.4g J residual=%.2e\n",
                 utc_timestamp(wall_time).c_str(), static_cast<unsigned long long>(p.step),
                 static_cast<unsigned long long>(p.total_steps), p.time, 100 * p.fraction,
                 p.bar_updates_per_second, p.eta_seconds, energy_.kinetic, energy_.elastic,
                 energy_.external_work, relative);
  }
  std::fflush(out_);
}

void ProgressDisplay::on_energy(const EnergySample& sample) { energy_ = sample; }

void ProgressDisplay::on_warning(std::string_view warning) {
  note("warning: " + std::string(warning), wall_clock_now());
}

void ProgressDisplay::note(const std::string& line, double wall_time) {
  if (quiet_) return;
  finish();
  if (terminal_) {
    std::fprintf(out_, "%s\n", line.c_str());
  } else {
    std::fprintf(out_, "%s %s\n", utc_timestamp(wall_time).c_str(), line.c_str());
  }
  std::fflush(out_);
}

void ProgressDisplay::finish() {
  if (line_open_) std::fputc('\n', out_);
  line_open_ = false;
}

}  // namespace ldem::cli
