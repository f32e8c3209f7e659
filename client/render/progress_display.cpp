// SPDX-License-Identifier: Apache-2.0
#include "render/progress_display.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <ctime>
#include <string>

namespace ldem::cli {
namespace {

std::string timestamp() {
  const std::time_t now = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return buf;
}

double wall_now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

ProgressDisplay::ProgressDisplay(std::FILE* out, bool quiet)
    : out_(out), quiet_(quiet), terminal_(isatty(fileno(out)) != 0) {}

void ProgressDisplay::on_progress(const Progress& p) {
  if (quiet_) return;
  const double relative =
      std::abs(energy_.residual) / std::max(std::abs(energy_.external_work), 1e-300);
  if (terminal_) {
    constexpr int kWidth = 28;
    const int filled = int(p.fraction * kWidth);
    std::string bar(filled, '#');
    bar.resize(kWidth, '.');
    std::fprintf(out_,
                 "\r[%s] %5.1f%%  t %.4g/%.4g s  %.3g bar/s  ETA %5.1f s  Ek %.3g J  Ee %.3g J  "
                 "res %.1e\x1b[K",
                 bar.c_str(), 100 * p.fraction, p.time, p.end_time, p.bar_updates_per_second,
                 p.eta_seconds, energy_.kinetic, energy_.elastic, relative);
    line_open_ = true;
  } else {
    const double now = wall_now();
    if (now - last_plain_time_ < 2.0 && p.step != p.total_steps) return;
    last_plain_time_ = now;
    std::fprintf(out_,
                 "%s step %llu/%llu t=%.6g s (%.1f%%) %.3g bar updates/s ETA %.1f s "
                 "kinetic=%.4g J elastic=%.4g J work=%.4g J residual=%.2e\n",
                 timestamp().c_str(), static_cast<unsigned long long>(p.step),
                 static_cast<unsigned long long>(p.total_steps), p.time, 100 * p.fraction,
                 p.bar_updates_per_second, p.eta_seconds, energy_.kinetic, energy_.elastic,
                 energy_.external_work, relative);
  }
  std::fflush(out_);
}

void ProgressDisplay::on_energy(const EnergySample& sample) { energy_ = sample; }

void ProgressDisplay::on_warning(std::string_view warning) {
  finish();
  std::fprintf(out_, "warning: %.*s\n", int(warning.size()), warning.data());
}

void ProgressDisplay::finish() {
  if (line_open_) std::fputc('\n', out_);
  line_open_ = false;
}

}  // namespace ldem::cli
