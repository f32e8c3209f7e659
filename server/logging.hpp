// SPDX-License-Identifier: Apache-2.0
// The daemon's log: spdlog to stderr as text or JSON lines, or to journald
// when systemd started us (JOURNAL_STREAM is set).
#pragma once

#include <spdlog/formatter.h>

#include <memory>
#include <string>
#include <string_view>

#include "common/json.hpp"  // json_escape

namespace ldem::server {

/// Makes the default logger (and `ldem.core`) log at `level` in `format`
/// ("text" or "json"); both already checked by check_config.
void setup_logging(const std::string& level, const std::string& format);

/// One JSON object per line: {"time":"...","level":"...","logger":"...","message":"..."}.
class JsonFormatter final : public spdlog::formatter {
 public:
  void format(const spdlog::details::log_msg& msg, spdlog::memory_buf_t& dest) override;
  std::unique_ptr<spdlog::formatter> clone() const override;
};

}  // namespace ldem::server
