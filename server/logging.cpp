// SPDX-License-Identifier: Apache-2.0
#include "logging.hpp"

#include <spdlog/pattern_formatter.h>
#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/sinks/systemd_sink.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdlib>
#include <ctime>

namespace ldem::server {

void JsonFormatter::format(const spdlog::details::log_msg& msg, spdlog::memory_buf_t& dest) {
  using namespace std::chrono;
  const auto since_epoch = msg.time.time_since_epoch();
  const std::time_t seconds = duration_cast<std::chrono::seconds>(since_epoch).count();
  const auto micros = duration_cast<microseconds>(since_epoch).count() % 1000000;
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char stamp[40];
  const std::size_t n = std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%S", &utc);
  std::snprintf(stamp + n, sizeof stamp - n, ".%06ldZ", long(micros));
  const auto level = spdlog::level::to_string_view(msg.level);
  std::string line = std::string("{\"time\":\"") + stamp + "\",\"level\":\"" +
                     std::string(level.data(), level.size()) + "\",\"logger\":\"" +
                     json_escape(std::string_view(msg.logger_name.data(), msg.logger_name.size())) +
                     "\",\"message\":\"" +
                     json_escape(std::string_view(msg.payload.data(), msg.payload.size())) +
                     "\"}\n";
  dest.append(line.data(), line.data() + line.size());
}

std::unique_ptr<spdlog::formatter> JsonFormatter::clone() const {
  return std::make_unique<JsonFormatter>();
}

void setup_logging(const std::string& level, const std::string& format) {
  spdlog::sink_ptr sink;
  if (std::getenv("JOURNAL_STREAM") != nullptr) {
    // journald adds time and level itself; the message stays as it is.
    sink = std::make_shared<spdlog::sinks::systemd_sink_mt>("ldemd");
  } else {
    sink = std::make_shared<spdlog::sinks::stderr_sink_mt>();
    if (format == "json") {
      sink->set_formatter(std::make_unique<JsonFormatter>());
    } else {
      sink->set_formatter(std::make_unique<spdlog::pattern_formatter>(
          "%Y-%m-%dT%H:%M:%S.%fZ %l %n: %v", spdlog::pattern_time_type::utc));
    }
  }
  const auto lvl = spdlog::level::from_str(level);
  for (const char* name : {"ldemd", "ldem.core"}) {
    spdlog::drop(name);
    auto logger = std::make_shared<spdlog::logger>(name, sink);
    logger->set_level(lvl);
    logger->flush_on(spdlog::level::info);
    spdlog::register_logger(logger);
    if (std::string_view(name) == "ldemd") spdlog::set_default_logger(logger);
  }
}

}  // namespace ldem::server
