// SPDX-License-Identifier: Apache-2.0
#include "config.hpp"

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <utility>

namespace ldem::server {
namespace {

class CollectErrors final : public google::protobuf::io::ErrorCollector {
 public:
  explicit CollectErrors(std::string source) : source_(std::move(source)) {}
  void AddError(int line, int column, const std::string& message) override {
    violations.push_back(
        {source_ + ":" + std::to_string(line + 1) + ":" + std::to_string(column + 1), message});
  }
  std::vector<FieldViolation> violations;

 private:
  std::string source_;
};

}  // namespace

Result<v1::DaemonConfig> load_config(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) {
    return Status(StatusCode::kNotFound, "cannot read the config file " + path.string());
  }
  std::stringstream text;
  text << in.rdbuf();
  v1::DaemonConfig config;
  CollectErrors errors(path.string());
  google::protobuf::TextFormat::Parser parser;
  parser.RecordErrorsTo(&errors);
  if (!parser.ParseFromString(text.str(), &config)) {
    return Status(StatusCode::kInvalidArgument, "invalid config file " + path.string(),
                  "INVALID_CONFIG", std::move(errors.violations));
  }
  return config;
}

void apply_overrides(v1::DaemonConfig& base, const v1::DaemonConfig& overrides) {
  // MergeFrom copies exactly the proto3 fields that are not zero or empty.
  base.MergeFrom(overrides);
}

void apply_defaults(v1::DaemonConfig& c) {
  if (c.listen_address().empty()) c.set_listen_address("127.0.0.1:50551");
  if (c.data_dir().empty()) c.set_data_dir("./ldemd-data");
  if (c.concurrency() == 0) c.set_concurrency(1);
  if (c.max_attempts() == 0) c.set_max_attempts(3);
  auto* limits = c.mutable_limits();
  if (limits->max_queued_per_owner() == 0) limits->set_max_queued_per_owner(1000);
  if (limits->max_request_bytes() == 0) limits->set_max_request_bytes(16u << 20);
  if (c.checkpoint_interval_seconds() == 0) c.set_checkpoint_interval_seconds(60);
  if (c.progress_interval_seconds() == 0) c.set_progress_interval_seconds(0.5);
  auto* retention = c.mutable_retention();
  if (retention->sweep_interval_seconds() == 0) retention->set_sweep_interval_seconds(3600);
  if (c.log_level().empty()) c.set_log_level("info");
  if (c.log_format().empty()) c.set_log_format("text");
  if (c.fetch_chunk_bytes() == 0) c.set_fetch_chunk_bytes(1u << 20);
  if (c.shutdown_grace_seconds() == 0) c.set_shutdown_grace_seconds(10);
}

Status check_config(const v1::DaemonConfig& c) {
  std::vector<FieldViolation> problems;
  auto add = [&problems](std::string field, std::string reason) {
    problems.push_back({std::move(field), std::move(reason)});
  };
  const std::string& level = c.log_level();
  if (level != "trace" && level != "debug" && level != "info" && level != "warn" &&
      level != "error" && level != "critical" && level != "off") {
    add("log_level",
        "must be trace, debug, info, warn, error, critical or off, got \"" + level + "\"");
  }
  if (c.log_format() != "text" && c.log_format() != "json") {
    add("log_format", "must be \"text\" or \"json\", got \"" + c.log_format() + "\"");
  }
  if (c.listen_address().rfind(':') == std::string::npos) {
    add("listen_address", "must be host:port, got \"" + c.listen_address() + "\"");
  }
  if (c.tls().cert_file().empty() != c.tls().key_file().empty()) {
    add("tls", "cert_file and key_file must be given together");
  }
  // NaN passes every comparison (a NaN checkpoint interval turned
  // checkpoints off without a word): each duration must be a finite number.
  const std::pair<const char*, double> durations[] = {
      {"checkpoint_interval_seconds", c.checkpoint_interval_seconds()},
      {"progress_interval_seconds", c.progress_interval_seconds()},
      {"shutdown_grace_seconds", c.shutdown_grace_seconds()},
      {"retention.max_age_days", c.retention().max_age_days()},
      {"retention.sweep_interval_seconds", c.retention().sweep_interval_seconds()}};
  for (const auto& [field, value] : durations) {
    if (!std::isfinite(value)) add(field, "must be a finite number, got " + std::to_string(value));
  }
  if (c.progress_interval_seconds() < 0) {
    add("progress_interval_seconds",
        "must be >= 0, got " + std::to_string(c.progress_interval_seconds()));
  }
  if (c.metrics_port() > 65535) {
    add("metrics_port", "must be a port number, got " + std::to_string(c.metrics_port()));
  }
  if (c.retention().max_age_days() < 0) {
    add("retention.max_age_days",
        "must be >= 0, got " + std::to_string(c.retention().max_age_days()));
  }
  if (problems.empty()) return {};
  return {StatusCode::kInvalidArgument, "invalid configuration", "INVALID_CONFIG",
          std::move(problems)};
}

bool is_open_access(const v1::DaemonConfig& c) {
  return c.tls().cert_file().empty() && c.tokens_file().empty();
}

std::string loopback_address(const std::string& address) {
  const auto colon = address.rfind(':');
  return "127.0.0.1" + (colon == std::string::npos ? std::string(":50551") : address.substr(colon));
}

}  // namespace ldem::server
