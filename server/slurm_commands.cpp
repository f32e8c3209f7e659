// SPDX-License-Identifier: Apache-2.0
#include "slurm_commands.hpp"

#include <charconv>
#include <sstream>

namespace ldem::server {
namespace {

std::optional<std::uint64_t> to_number(std::string_view text) {
  std::uint64_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || text.empty()) return std::nullopt;
  return value;
}

std::string_view trimmed(std::string_view text) {
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos) return {};
  const auto last = text.find_last_not_of(" \t\r\n");
  return text.substr(first, last - first + 1);
}

// "1:15" (exit code, signal) into `end`.
void read_exit_code(std::string_view text, SlurmJobEnd& end) {
  const auto colon = text.find(':');
  if (colon == std::string_view::npos) return;
  const auto code = to_number(text.substr(0, colon));
  const auto signal = to_number(text.substr(colon + 1));
  if (code) end.exit_code = int(*code);
  if (signal) end.signal = int(*signal);
}

}  // namespace

std::vector<std::string> sbatch_arguments(const SbatchRequest& r) {
  std::vector<std::string> argv = {"sbatch",
                                   "--parsable",
                                   "--hold",
                                   "--no-requeue",
                                   "--job-name=ldem-" + r.job_id,
                                   "--output=" + r.output.string(),
                                   "--chdir=" + r.working_directory.string()};
  if (!r.partition.empty()) argv.push_back("--partition=" + r.partition);
  if (!r.account.empty()) argv.push_back("--account=" + r.account);
  if (r.cpus_per_task > 0) argv.push_back("--cpus-per-task=" + std::to_string(r.cpus_per_task));
  if (r.memory_bytes > 0) {
    const std::uint64_t mebibytes = (r.memory_bytes + (1u << 20) - 1) >> 20;
    argv.push_back("--mem=" + std::to_string(mebibytes) + "M");
  }
  argv.insert(argv.end(), r.extra_args.begin(), r.extra_args.end());
  argv.push_back(r.batch_script.string());
  argv.insert(argv.end(), r.worker_argv.begin(), r.worker_argv.end());
  return argv;
}

Result<std::uint64_t> parse_sbatch_job_id(std::string_view out) {
  std::string_view id = trimmed(out);
  id = id.substr(0, id.find(';'));  // "<id>;<cluster>" on a federation
  if (const auto number = to_number(id); number && *number > 0) return *number;
  return Status(StatusCode::kInternal,
                "sbatch --parsable printed no job id: \"" + std::string(trimmed(out)) + "\"",
                "WORKER_START_FAILED");
}

std::map<std::uint64_t, std::string> parse_squeue_states(std::string_view out) {
  std::map<std::uint64_t, std::string> states;
  std::istringstream lines{std::string(out)};
  std::string id, state;
  while (lines >> id >> state) {
    if (const auto number = to_number(id)) states[*number] = state;
  }
  return states;
}

bool slurm_state_is_active(std::string_view state) {
  for (std::string_view active :
       {"PENDING", "CONFIGURING", "RUNNING", "COMPLETING", "SUSPENDED", "REQUEUED", "REQUEUE_FED",
        "REQUEUE_HOLD", "RESIZING", "SIGNALING", "STAGE_OUT", "STOPPED", "RESV_DEL_HOLD"}) {
    if (state == active) return true;
  }
  return false;
}

std::optional<SlurmJobEnd> parse_scontrol_job(std::string_view out) {
  // One line of Key=Value pairs; only values before Command= (the first that
  // may hold spaces) are read.
  SlurmJobEnd end;
  std::istringstream fields{std::string(out)};
  std::string field;
  while (fields >> field) {
    const auto equals = field.find('=');
    if (equals == std::string::npos) continue;
    const std::string key = field.substr(0, equals), value = field.substr(equals + 1);
    if (key == "Command") break;
    if (key == "JobState") end.state = value;
    if (key == "Reason") end.reason = value;
    if (key == "ExitCode") read_exit_code(value, end);
  }
  if (end.state.empty()) return std::nullopt;
  return end;
}

std::optional<SlurmJobEnd> parse_sacct_job(std::string_view out) {
  // "CANCELLED by 0|0:15|None": the first line is the allocation (-X).
  const std::string_view line = trimmed(out.substr(0, out.find('\n')));
  const auto first = line.find('|');
  if (line.empty() || first == std::string_view::npos) return std::nullopt;
  const auto second = line.find('|', first + 1);
  SlurmJobEnd end;
  end.state = std::string(line.substr(0, line.find(' ')).substr(0, first));
  read_exit_code(line.substr(first + 1, second - first - 1), end);
  if (second != std::string_view::npos) end.reason = std::string(line.substr(second + 1));
  return end;
}

WorkerExit slurm_worker_exit(std::uint64_t slurm_job_id, const std::optional<SlurmJobEnd>& end) {
  const std::string job = "Slurm job " + std::to_string(slurm_job_id);
  WorkerExit exit;
  if (!end) {
    exit.status_known = false;
    exit.how = "ended as " + job + ", which Slurm no longer knows (no state or exit code)";
    return exit;
  }
  exit.exit_code = end->exit_code;
  exit.signal = end->signal;
  exit.how = "ended as " + job + " in state " + end->state;
  if (end->exit_code >= 0) {
    exit.how += " (exit code " + std::to_string(end->exit_code) +
                (end->signal != 0 ? ", signal " + std::to_string(end->signal) : "") + ")";
  }
  if (!end->reason.empty() && end->reason != "None") exit.how += ", reason " + end->reason;
  if (end->state == "NODE_FAIL" || end->state == "BOOT_FAIL" || end->state == "PREEMPTED") {
    exit.interrupted_by = job + " ended " + end->state + " (its node failed or it was preempted)";
  } else if (end->state == "CANCELLED") {
    exit.cancelled_outside = "cancelled in Slurm (scancel of " + job + ")";
  }
  return exit;
}

}  // namespace ldem::server
