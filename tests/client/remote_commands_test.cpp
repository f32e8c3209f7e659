// SPDX-License-Identifier: Apache-2.0
// Every remote ldemctl command against a real ldemd on loopback: submit,
// watch, list, get, cancel, delete, fetch and validate --remote, their JSON
// parsed, and the exit code of each documented situation.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "client/ldemd_fixture.hpp"

namespace {

namespace fs = std::filesystem;
using ldem::testing::Captured;
using ldem::testing::field;
using ldem::testing::Ldemd;
using ldem::testing::lines_of;
using ldem::testing::parse_json;

class RemoteCommands : public ldem::testing::RemoteCliTest {
 protected:
  fs::path scenario() { return write("small_valid.textproto", small_scenario()); }

  /// Submits `path` and returns the job id (the only line on stdout).
  std::string submit(const fs::path& path, const std::string& flags = "") {
    const Captured c = ldemctl("submit " + path.string() + " " + flags);
    EXPECT_EQ(c.exit_code, 0) << c.err;
    const auto lines = lines_of(c.out);
    return lines.empty() ? std::string() : lines.front();
  }

  google::protobuf::Value get_json(const std::string& job_id) {
    const Captured c = ldemctl("get -o json " + job_id);
    EXPECT_EQ(c.exit_code, 0) << c.err;
    return parse_json(c.out);
  }

  /// Polls `get` until the job is in `state` (or 30 s pass).
  bool wait_for_state(const std::string& job_id, const std::string& state) {
    for (int i = 0; i < 300; ++i) {
      if (field(get_json(job_id), "state").string_value() == state) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return false;
  }

  static std::string file_bytes(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
  }
};

TEST_F(RemoteCommands, SubmitWatchFetchDownloadsTheVerifiedResult) {
  start_daemon();
  const fs::path out = dir_ / "results/";
  const Captured c = ldemctl("submit " + scenario().string() + " --watch --fetch " + out.string());
  ASSERT_EQ(c.exit_code, 0) << c.out << c.err << daemon_->log();
  const std::string job_id = lines_of(c.out).front();
  EXPECT_NE(c.err.find("job " + job_id + " SUCCEEDED"), std::string::npos) << c.err;
  EXPECT_NE(c.err.find("SHA-256 verified"), std::string::npos) << c.err;

  const fs::path file = out / "small_valid.h5";
  ASSERT_TRUE(fs::exists(file));
  EXPECT_FALSE(fs::exists(file.string() + ".partial"));
  EXPECT_EQ(file_bytes(file).substr(0, 8), std::string("\x89HDF\r\n\x1a\n", 8));

  // The file is the one the server has: its size and SHA-256.
  const auto job = get_json(job_id);
  EXPECT_EQ(field(job, "state").string_value(), "SUCCEEDED");
  const auto& result = field(job, "result");
  EXPECT_EQ(field(result, "size_bytes").string_value(), std::to_string(fs::file_size(file)));
  const Captured sum = ldem::testing::run_shell("sha256sum " + file.string(), dir_);
  EXPECT_EQ(sum.out.substr(0, 64), field(result, "sha256").string_value());
  // Beside it, the XDMF sidecar that opens it in ParaView, naming it by its file name.
  const fs::path sidecar = out / "small_valid.xmf";
  ASSERT_TRUE(fs::exists(sidecar)) << c.err;
  EXPECT_NE(file_bytes(sidecar).find("small_valid.h5:/snapshots/"), std::string::npos);
  EXPECT_NE(c.err.find("wrote " + sidecar.string()), std::string::npos) << c.err;
}

TEST_F(RemoteCommands, ListAndGetPrintEveryJobAsTableAndJson) {
  start_daemon();
  const std::string first = submit(scenario(), "--label study=list --watch");
  const std::string second = submit(scenario(), "--label study=list --label pass=2 -w");
  const std::string other = submit(scenario(), "--label study=other -w");

  const Captured json = ldemctl("list -o json --label study=list");
  ASSERT_EQ(json.exit_code, 0) << json.err;
  const auto jobs = field(parse_json(json.out), "jobs").list_value().values();
  ASSERT_EQ(jobs.size(), 2) << json.out;
  EXPECT_EQ(field(jobs[0], "job_id").string_value(), second);  // newest first
  EXPECT_EQ(field(jobs[1], "job_id").string_value(), first);
  EXPECT_EQ(field(field(jobs[0], "labels"), "pass").string_value(), "2");

  const Captured table = ldemctl("list");
  ASSERT_EQ(table.exit_code, 0) << table.err;
  const auto rows = lines_of(table.out);
  ASSERT_EQ(rows.size(), 4) << table.out;
  EXPECT_EQ(rows[0].rfind("JOB ID", 0), 0u) << table.out;
  EXPECT_EQ(rows[1].rfind(other, 0), 0u) << table.out;
  EXPECT_NE(rows[1].find("SUCCEEDED"), std::string::npos) << table.out;
  EXPECT_NE(rows[1].find("small_valid"), std::string::npos) << table.out;

  // One page at a time gives the same jobs.
  const Captured paged = ldemctl("list -o json --page-size 1");
  EXPECT_EQ(field(parse_json(paged.out), "jobs").list_value().values_size(), 3) << paged.out;
  const Captured limited = ldemctl("list -o json --limit 2");
  EXPECT_EQ(field(parse_json(limited.out), "jobs").list_value().values_size(), 2) << limited.out;
  const Captured by_state = ldemctl("list -o json --state succeeded");
  EXPECT_EQ(field(parse_json(by_state.out), "jobs").list_value().values_size(), 3);
  const Captured none = ldemctl("list -o json --state queued");
  EXPECT_EQ(field(parse_json(none.out), "jobs").list_value().values_size(), 0);

  const Captured details = ldemctl("get " + first);
  ASSERT_EQ(details.exit_code, 0) << details.err;
  EXPECT_NE(details.out.find("state:"), std::string::npos) << details.out;
  EXPECT_NE(details.out.find("SUCCEEDED"), std::string::npos) << details.out;
  EXPECT_NE(details.out.find("sha256"), std::string::npos) << details.out;
  EXPECT_NE(details.out.find("351 nodes, 1790 bars"), std::string::npos) << details.out;
  const auto job = get_json(first);
  EXPECT_EQ(field(job, "scenario_name").string_value(), "small_valid");
  EXPECT_EQ(field(job, "attempt").number_value(), 1);
  EXPECT_EQ(field(job, "nodes").string_value(), "351");
}

TEST_F(RemoteCommands, SubmitWithTheSameRequestIdGivesTheSameJob) {
  start_daemon();
  const std::string a = submit(scenario(), "--request-id retry-1");
  const std::string b = submit(scenario(), "--request-id retry-1");
  const std::string c = submit(scenario(), "--request-id retry-2");
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST_F(RemoteCommands, WatchJsonIsOneEventPerLineInSequenceEndingWithTheOutcome) {
  start_daemon({"--progress-interval", "0.05"});
  const std::string job_id = submit(long_scenario(2.0));
  const Captured c = ldemctl("watch " + job_id + " -o json");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const auto lines = lines_of(c.out);
  ASSERT_GE(lines.size(), 4u) << c.out;
  int progress = 0, energy = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const auto event = parse_json(lines[i]);
    EXPECT_EQ(field(event, "sequence").string_value(), std::to_string(i + 1)) << lines[i];
    progress += field(event, "progress").has_struct_value();
    energy += field(event, "energy").has_struct_value();
  }
  EXPECT_GT(progress, 0);
  EXPECT_GT(energy, 0);
  const auto last = parse_json(lines.back());
  EXPECT_EQ(field(field(last, "outcome"), "state").string_value(), "SUCCEEDED") << lines.back();

  // From a later event, only the rest.
  const Captured tail = ldemctl("watch " + job_id + " -o json --from-sequence 3");
  ASSERT_EQ(tail.exit_code, 0) << tail.err;
  const auto rest = lines_of(tail.out);
  ASSERT_EQ(rest.size(), lines.size() - 2);
  EXPECT_EQ(field(parse_json(rest.front()), "sequence").string_value(), "3");
}

TEST_F(RemoteCommands, CancelledJobExitsSixInWatchAndFetch) {
  start_daemon();
  const std::string job_id = submit(long_scenario(2000));
  ASSERT_TRUE(wait_for_state(job_id, "RUNNING")) << daemon_->log();
  const Captured cancel = ldemctl("cancel " + job_id + " --wait");
  EXPECT_EQ(cancel.exit_code, 0) << cancel.out << cancel.err;
  EXPECT_NE(cancel.out.find("CANCELLED"), std::string::npos) << cancel.out;
  EXPECT_EQ(field(get_json(job_id), "state").string_value(), "CANCELLED");

  const Captured watch = ldemctl("watch " + job_id);
  EXPECT_EQ(watch.exit_code, 6) << watch.err;
  EXPECT_NE(watch.err.find("CANCELLED"), std::string::npos) << watch.err;
  const Captured fetch = ldemctl("fetch " + job_id + " --out " + (dir_ / "x.h5").string());
  EXPECT_EQ(fetch.exit_code, 6) << fetch.err;
  EXPECT_FALSE(fs::exists(dir_ / "x.h5"));
  // A job that has ended cannot be cancelled again: an error, not success.
  const Captured again = ldemctl("cancel " + job_id);
  EXPECT_EQ(again.exit_code, 1) << again.err;
  EXPECT_NE(again.err.find("error:"), std::string::npos) << again.err;
}

TEST_F(RemoteCommands, CancelOfAQueuedJobTakesEffectAtOnce) {
  start_daemon();  // one job at a time: the second waits in the queue
  const std::string running = submit(long_scenario(2000));
  const std::string queued = submit(scenario());
  EXPECT_EQ(field(get_json(queued), "state").string_value(), "QUEUED");
  const Captured cancel = ldemctl("-o json cancel " + queued);
  ASSERT_EQ(cancel.exit_code, 0) << cancel.err;
  EXPECT_EQ(field(parse_json(cancel.out), "state").string_value(), "CANCELLED");
  EXPECT_EQ(ldemctl("cancel " + running + " --wait").exit_code, 0);
}

TEST_F(RemoteCommands, DeleteRemovesTheJobAndUnknownIdsExitSeven) {
  start_daemon();
  const std::string job_id = submit(scenario(), "--watch");
  const Captured del = ldemctl("delete " + job_id);
  ASSERT_EQ(del.exit_code, 0) << del.err;
  EXPECT_NE(del.out.find("deleted job " + job_id), std::string::npos);
  for (const std::string command : {"get", "watch", "fetch", "cancel", "delete"}) {
    const Captured c = ldemctl(command + " " + job_id);
    EXPECT_EQ(c.exit_code, 7) << command << ": " << c.err;
    EXPECT_NE(c.err.find("error:"), std::string::npos) << command << ": " << c.err;
  }
  const Captured json = ldemctl("-o json get no-such-job");
  EXPECT_EQ(json.exit_code, 7);
  const auto error = parse_json(json.out);
  EXPECT_FALSE(field(error, "ok").bool_value());
  EXPECT_EQ(field(error, "code").string_value(), "NOT_FOUND");
}

TEST_F(RemoteCommands, FetchResumesFromAPartialFileAndDiscardsAStaleOne) {
  start_daemon();
  const std::string job_id = submit(scenario(), "--watch");
  const fs::path whole = dir_ / "whole.h5";
  ASSERT_EQ(ldemctl("fetch " + job_id + " --out " + whole.string()).exit_code, 0);
  const std::string bytes = file_bytes(whole);
  ASSERT_GT(bytes.size(), 1000u);

  // A fetch interrupted half way left the first half in the .partial file.
  const fs::path resumed = dir_ / "resumed.h5";
  std::ofstream(resumed.string() + ".partial", std::ios::binary)
      << bytes.substr(0, bytes.size() / 2);
  const Captured c = ldemctl("--format json fetch " + job_id + " --out " + resumed.string());
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const auto report = parse_json(c.out);
  EXPECT_EQ(field(report, "resumed_from").number_value(), double(bytes.size() / 2));
  EXPECT_EQ(file_bytes(resumed), bytes);
  EXPECT_FALSE(fs::exists(resumed.string() + ".partial"));

  // A .partial of some other file fails the checksum; the fetch starts again.
  const fs::path stale = dir_ / "stale.h5";
  std::ofstream(stale.string() + ".partial", std::ios::binary)
      << std::string(bytes.size() / 3, 'x');
  const Captured s = ldemctl("fetch " + job_id + " --out " + stale.string());
  ASSERT_EQ(s.exit_code, 0) << s.err;
  EXPECT_EQ(file_bytes(stale), bytes);
}

TEST_F(RemoteCommands, ValidateRemoteGivesTheLocalReport) {
  start_daemon();
  const fs::path path = scenario();
  const Captured local = ldemctl("validate -o json " + path.string());
  const Captured remote = ldemctl("validate --remote -o json " + path.string());
  ASSERT_EQ(remote.exit_code, 0) << remote.err;
  const auto l = parse_json(local.out), r = parse_json(remote.out);
  for (const char* key : {"cells", "nodes", "bars", "steps", "dt", "dt_limit", "lambda_min"}) {
    EXPECT_EQ(field(r, key).number_value(), field(l, key).number_value()) << key;
  }
  EXPECT_EQ(field(r, "nodes").number_value(), 351);
  const Captured human = ldemctl("validate --remote " + path.string());
  EXPECT_EQ(human.exit_code, 0);
  EXPECT_NE(human.out.find("valid (checked by the server at " + daemon_->address()),
            std::string::npos)
      << human.out;
}

TEST_F(RemoteCommands, InvalidScenarioExitsThreeListingEveryProblemWithItsField) {
  start_daemon();
  std::string text = small_scenario();
  text.replace(text.find("cell_size: 0.5"), 14, "cell_size: -0.5");
  text.replace(text.find("poisson_ratio: 0.25"), 19, "poisson_ratio: 0.5");
  const fs::path bad = write("bad.textproto", text);
  for (const std::string command : {"submit ", "validate --remote "}) {
    const Captured c = ldemctl(command + bad.string());
    EXPECT_EQ(c.exit_code, 3) << command << c.err;
    EXPECT_NE(c.err.find("domain.cell_size"), std::string::npos) << command << c.err;
    EXPECT_NE(c.err.find("materials[0].poisson_ratio"), std::string::npos) << command << c.err;
    const Captured json = ldemctl("-o json " + command + bad.string());
    EXPECT_EQ(json.exit_code, 3);
    const auto error = parse_json(json.out);
    EXPECT_EQ(field(error, "code").string_value(), "INVALID_ARGUMENT") << json.out;
    EXPECT_EQ(field(error, "violations").list_value().values_size(), 2) << json.out;
  }
  EXPECT_EQ(field(parse_json(ldemctl("list -o json").out), "jobs").list_value().values_size(), 0);

  // A syntax error is found before anything is sent: file, line and column.
  const fs::path broken = write("broken.textproto", "name: \"x\"\ndomain {\n  cells_x: ten\n}\n");
  const Captured syntax = ldemctl("submit " + broken.string());
  EXPECT_EQ(syntax.exit_code, 3);
  EXPECT_TRUE(std::regex_search(syntax.err, std::regex("broken\\.textproto:3:[0-9]+: ")))
      << syntax.err;
  // JSON too, from the parser's context.
  const fs::path json = write(
      "broken.json", "{\n  \"name\": \"x\",\n  \"domain\": {\n    \"cells_x\": ten\n  }\n}\n");
  for (const std::string command : {"submit ", "validate ", "validate --remote "}) {
    const Captured c = ldemctl(command + json.string());
    EXPECT_EQ(c.exit_code, 3) << command;
    EXPECT_NE(c.err.find("broken.json: line 4, column 16: "), std::string::npos) << c.err;
  }
  EXPECT_EQ(ldemctl("submit " + (dir_ / "missing.textproto").string()).exit_code, 7);
}

TEST_F(RemoteCommands, FailedJobExitsFiveWithItsReason) {
  // A worker may not have the memory this lattice needs: the job fails alone.
  start_daemon({"--worker-memory-limit", "100000000"});
  std::string text = small_scenario();
  text.replace(text.find("cells_x: 10"), 11, "cells_x: 200");
  text.replace(text.find("cells_y: 2"), 10, "cells_y: 100");
  const fs::path big = write("big.textproto", text);
  const Captured c = ldemctl("submit " + big.string() + " --watch");
  EXPECT_EQ(c.exit_code, 5) << c.err << daemon_->log();
  EXPECT_NE(c.err.find("FAILED"), std::string::npos) << c.err;
  const std::string job_id = lines_of(c.out).front();
  const auto job = get_json(job_id);
  EXPECT_EQ(field(job, "state").string_value(), "FAILED");
  EXPECT_FALSE(field(field(job, "failure"), "reason").string_value().empty());
  EXPECT_EQ(ldemctl("watch " + job_id).exit_code, 5);
  EXPECT_EQ(ldemctl("fetch " + job_id).exit_code, 5);
  // The daemon carries on: a job that fits runs.
  EXPECT_EQ(ldemctl("submit -w " + scenario().string()).exit_code, 0);
}

TEST_F(RemoteCommands, StoppedDaemonExitsFourSayingWhereItTried) {
  Ldemd& daemon = start_daemon();
  const std::string job_id = submit(scenario(), "--watch");
  daemon.stop();
  for (const std::string& command : std::vector<std::string>{
           "list", "get " + job_id, "watch " + job_id, "fetch " + job_id, "cancel " + job_id,
           "submit " + scenario().string(), "validate --remote " + scenario().string()}) {
    const Captured c = ldemctl("--timeout 2s " + command);
    EXPECT_EQ(c.exit_code, 4) << command << ": " << c.err;
    EXPECT_NE(c.err.find(daemon.address() + " (from --server)"), std::string::npos)
        << command << ": " << c.err;
  }
  // The address from the environment is named as such.
  ::setenv("LDEM_SERVER", daemon.address().c_str(), 1);
  const Captured env = ldem::testing::run_shell(std::string(LDEMCTL_PATH) + " list", dir_);
  ::unsetenv("LDEM_SERVER");
  EXPECT_EQ(env.exit_code, 4);
  EXPECT_NE(env.err.find(daemon.address() + " (from LDEM_SERVER)"), std::string::npos) << env.err;
}

TEST_F(RemoteCommands, JobsAreFoundByAnyUniquePrefixOfTheirId) {
  start_daemon();
  // 17 ids over 16 hex digits: at least two share their first one. Take the neighbours (in
  // sorted order) that share the longest prefix, so that few others share it.
  std::vector<std::string> ids;
  for (int i = 0; i < 17; ++i) ids.push_back(submit(scenario()));
  std::sort(ids.begin(), ids.end());
  auto shared = [&](std::size_t a, std::size_t b) {
    std::size_t n = 0;
    while (n < ids[a].size() && ids[a][n] == ids[b][n]) ++n;
    return n;
  };
  std::size_t pair = 0;
  for (std::size_t i = 1; i + 1 < ids.size(); ++i) {
    if (shared(i, i + 1) > shared(pair, pair + 1)) pair = i;
  }
  const std::size_t common = shared(pair, pair + 1);
  ASSERT_GT(common, 0u);
  // One past the most it shares with either neighbour: unique to it.
  const std::size_t unique = std::max(common, pair > 0 ? shared(pair - 1, pair) : 0);
  const std::string prefix = ids[pair].substr(0, unique + 1);
  const Captured got = ldemctl("get -o json " + prefix);
  ASSERT_EQ(got.exit_code, 0) << got.out << got.err;
  EXPECT_EQ(field(parse_json(got.out), "job_id").string_value(), ids[pair]);
  const Captured ambiguous = ldemctl("get " + ids[pair].substr(0, common));
  EXPECT_EQ(ambiguous.exit_code, 2) << ambiguous.err;
  EXPECT_NE(ambiguous.err.find("is ambiguous"), std::string::npos) << ambiguous.err;
  EXPECT_NE(ambiguous.err.find(ids[pair]), std::string::npos) << ambiguous.err;
  EXPECT_NE(ambiguous.err.find(ids[pair + 1]), std::string::npos) << ambiguous.err;
  const Captured none = ldemctl("cancel 0123456789abcdef0123456789abcde");  // 31 digits
  EXPECT_EQ(none.exit_code, 7) << none.err;
  EXPECT_NE(none.err.find("no job of yours has an id starting with"), std::string::npos)
      << none.err;
}

TEST_F(RemoteCommands, FetchByLabelDownloadsEveryMatchingResult) {
  start_daemon();
  const std::string a = submit(scenario(), "--label study=s1 --watch");
  const std::string b = submit(scenario(), "--label study=s1 --label wall=2m --watch");
  const std::string other = submit(scenario(), "--label study=s2 --watch");
  const fs::path dir = dir_ / "study";
  const Captured c = ldemctl("fetch --label study=s1 " + dir.string());
  ASSERT_EQ(c.exit_code, 0) << c.err;
  // Both are small_valid: the names take 8 digits of their ids.
  for (const std::string& id : {a, b}) {
    EXPECT_TRUE(fs::exists(dir / ("small_valid-" + id.substr(0, 8) + ".h5"))) << c.err;
    EXPECT_TRUE(fs::exists(dir / ("small_valid-" + id.substr(0, 8) + ".xmf"))) << c.err;
  }
  EXPECT_FALSE(fs::exists(dir / ("small_valid-" + other.substr(0, 8) + ".h5")));
  const Captured both =
      ldemctl("fetch --label study=s1 --label wall=2m " + (dir_ / "wall").string());
  ASSERT_EQ(both.exit_code, 0) << both.err;
  EXPECT_TRUE(fs::exists(dir_ / "wall" / "small_valid.h5"));  // one job: its plain name
  const Captured none = ldemctl("fetch --label study=none " + dir.string());
  EXPECT_EQ(none.exit_code, 7) << none.err;
  EXPECT_NE(none.err.find("no SUCCEEDED job of yours has the labels"), std::string::npos);
  EXPECT_EQ(ldemctl("fetch").exit_code, 2);
}

TEST_F(RemoteCommands, BadCommandLinesExitTwo) {
  start_daemon();
  EXPECT_EQ(ldemctl("list --state bogus").exit_code, 2);
  EXPECT_EQ(ldemctl("list --label nokey").exit_code, 2);
  EXPECT_EQ(ldemctl("submit").exit_code, 2);
  EXPECT_EQ(ldemctl("--timeout soon list").exit_code, 2);
  EXPECT_EQ(ldemctl("-o yaml list").exit_code, 2);
}

}  // namespace
