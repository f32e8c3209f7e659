// SPDX-License-Identifier: Apache-2.0
#include "remote/job_format.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <map>

namespace ldem::cli {
namespace {

std::string printf_string(const char* format, double value) {
  char text[64];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

std::string labels_text(const google::protobuf::Map<std::string, std::string>& labels) {
  // Sorted, so that the same job always prints the same way.
  const std::map<std::string, std::string> sorted(labels.begin(), labels.end());
  std::string out;
  for (const auto& [key, value] : sorted) out += (out.empty() ? "" : ",") + key + "=" + value;
  return out;
}

std::string progress_text(const v1::Job& job) {
  if (job.state() == v1::Job::SUCCEEDED) return "100%";
  if (!job.has_progress() || job.progress().total_steps() == 0) return "-";
  return printf_string("%.0f%%", 100 * job.progress().fraction());
}

}  // namespace

std::string state_name(v1::Job::State state) {
  if (state == v1::Job::STATE_UNSPECIFIED) return "-";
  return v1::Job::State_Name(state);
}

bool parse_state(const std::string& text, v1::Job::State& state) {
  std::string upper = text;
  std::transform(upper.begin(), upper.end(), upper.begin(),
                 [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
  return v1::Job::State_Parse(upper, &state) && state != v1::Job::STATE_UNSPECIFIED;
}

std::string format_time(const google::protobuf::Timestamp& time) {
  if (time.seconds() == 0 && time.nanos() == 0) return "-";
  const std::time_t seconds = static_cast<std::time_t>(time.seconds());
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}

std::string format_age(const google::protobuf::Timestamp& time) {
  if (time.seconds() == 0) return "-";
  const auto now = std::chrono::duration_cast<std::chrono::seconds>(
                       std::chrono::system_clock::now().time_since_epoch())
                       .count();
  const long long age = std::max<long long>(0, now - time.seconds());
  if (age < 120) return std::to_string(age) + "s";
  if (age < 120 * 60) return std::to_string(age / 60) + "m";
  if (age < 48 * 3600) return std::to_string(age / 3600) + "h";
  return std::to_string(age / 86400) + "d";
}

std::string format_bytes(double bytes) {
  if (bytes < 1024) return printf_string("%.0f B", bytes);
  if (bytes < 1024.0 * 1024) return printf_string("%.1f KiB", bytes / 1024);
  if (bytes < 1024.0 * 1024 * 1024) return printf_string("%.1f MiB", bytes / (1024.0 * 1024));
  return printf_string("%.2f GiB", bytes / (1024.0 * 1024 * 1024));
}

std::string format_job_table(const std::vector<v1::Job>& jobs) {
  std::vector<std::vector<std::string>> rows = {
      {"JOB ID", "STATE", "NAME", "PRIORITY", "PROGRESS", "AGE", "LABELS"}};
  for (const v1::Job& job : jobs) {
    rows.push_back({job.job_id(), state_name(job.state()), job.scenario_name(),
                    std::to_string(job.priority()), progress_text(job),
                    format_age(job.create_time()), labels_text(job.labels())});
  }
  std::vector<std::size_t> width(rows.front().size(), 0);
  for (const auto& row : rows) {
    for (std::size_t c = 0; c < row.size(); ++c) width[c] = std::max(width[c], row[c].size());
  }
  std::string out;
  for (const auto& row : rows) {
    std::string line;
    for (std::size_t c = 0; c < row.size(); ++c) {
      line += row[c];
      if (c + 1 < row.size()) line += std::string(width[c] - row[c].size() + 3, ' ');
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    out += line + "\n";
  }
  return out;
}

std::string format_job_details(const v1::Job& job) {
  std::string out;
  const auto add = [&out](const char* key, const std::string& value) {
    out += std::string(key) + ":" +
           std::string(std::max<int>(1, 18 - int(std::string(key).size())), ' ') + value + "\n";
  };
  add("job_id", job.job_id());
  add("state", state_name(job.state()) + (job.cancel_requested() ? " (cancel requested)" : ""));
  add("scenario", job.scenario_name());
  if (!job.owner().empty()) add("owner", job.owner());
  add("priority", std::to_string(job.priority()));
  add("labels", job.labels().empty() ? "-" : labels_text(job.labels()));
  if (!job.request_id().empty()) add("request_id", job.request_id());
  add("created", format_time(job.create_time()));
  add("started", format_time(job.start_time()));
  add("ended", format_time(job.end_time()));
  add("updated", format_time(job.update_time()));
  add("attempt", std::to_string(job.attempt()));
  add("lattice", std::to_string(job.nodes()) + " nodes, " + std::to_string(job.bars()) + " bars, " +
                     format_bytes(double(job.memory_estimate_bytes())) + " estimated");
  if (job.has_progress()) {
    const v1::Progress& p = job.progress();
    add("progress", printf_string("%.1f%%", 100 * p.fraction()) + ", step " +
                        std::to_string(p.step()) + "/" + std::to_string(p.total_steps()) +
                        ", t = " + printf_string("%.6g", p.time()) + "/" +
                        printf_string("%.6g", p.end_time()) + " s, " +
                        printf_string("%.3g", p.bar_updates_per_second()) + " bar updates/s");
  }
  if (job.checkpoint_step() > 0) add("checkpoint", "step " + std::to_string(job.checkpoint_step()));
  if (job.state() == v1::Job::FAILED) {
    add("failure", job.failure().reason() + ": " + job.failure().message());
  }
  if (job.has_result() && job.state() == v1::Job::SUCCEEDED) {
    const v1::ResultInfo& r = job.result();
    add("result", r.expired() ? "removed by the retention policy"
                              : format_bytes(double(r.size_bytes())) + ", sha256 " + r.sha256());
    add("wall time", printf_string("%.3f s", r.wall_seconds()) + ", " +
                         printf_string("%.3g", r.bar_updates_per_second()) + " bar updates/s");
    add("energy residual", printf_string("%.2e of the work (largest)", r.max_relative_residual()));
  }
  return out;
}

std::string format_outcome(const std::string& job_id, const v1::Outcome& outcome) {
  std::string out = "job " + job_id + " " + state_name(outcome.state());
  switch (outcome.state()) {
    case v1::Job::SUCCEEDED: {
      const v1::ResultInfo& r = outcome.result();
      out += ": result " + format_bytes(double(r.size_bytes())) + " in " +
             printf_string("%.2f s", r.wall_seconds()) + " (" +
             printf_string("%.3g", r.bar_updates_per_second()) +
             " bar updates/s), max energy residual " +
             printf_string("%.2e", r.max_relative_residual()) + " of the work";
      break;
    }
    case v1::Job::FAILED:
      out += ": " + outcome.failure().reason() + ": " + outcome.failure().message();
      break;
    default:
      break;
  }
  return out;
}

}  // namespace ldem::cli
