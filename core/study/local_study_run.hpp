// SPDX-License-Identifier: Apache-2.0
// Running a study's members in this process, one after another, through the
// run() every front end uses, and aggregating them into the study's result
// (docs/studies.md). Resumable: a member whose complete result is there
// already is not run again.
#pragma once

#include <cstddef>
#include <filesystem>
#include <stop_token>
#include <string>

#include "common/status.hpp"
#include "ldem/v1/study.pb.h"
#include "run/run.hpp"
#include "study/study_aggregate.hpp"
#include "study/study_check.hpp"

namespace ldem {

struct LocalStudyOptions {
  std::filesystem::path directory;  // created if missing; holds members/, study.h5, study.csv
  int threads = 0;                  // per member run; 0: OpenMP's default
};

/// Callbacks on the calling thread: before each member (or reference) and,
/// through `run_observer()`, during its run.
class StudyObserver {
 public:
  virtual ~StudyObserver() = default;
  /// `what` is "reference r0" or "member 3 (depth=2.5 ...)"; `reused` when
  /// its complete result was found and it is not run.
  virtual void on_member(std::size_t done, std::size_t total, const std::string& what,
                         bool reused) {
    (void)done;
    (void)total;
    (void)what;
    (void)reused;
  }
  virtual RunObserver& run_observer() { return quiet_; }

 private:
  RunObserver quiet_;
};

struct LocalStudyOutcome {
  std::size_t runs = 0, reused = 0;     // member and reference results computed, and found complete
  std::filesystem::path result, table;  // study.h5, study.csv
  StudyAggregate aggregate;
};

/// Where a member's result lies: <directory>/members/member_<index>.h5
/// (index zero-padded to 5 digits), and a reference's:
/// <directory>/members/reference_r<realisation>.h5.
std::filesystem::path member_result_path(const std::filesystem::path& directory, std::size_t index);
std::filesystem::path reference_result_path(const std::filesystem::path& directory,
                                            std::uint32_t realisation);

/// Runs every reference (first: the members' ratios need them) and member of
/// `checked` (check_study(study)) that has no complete result yet, then
/// computes every member's summaries (summarise_member()) and writes
/// study.h5 (write_study_result()) and study.csv. A result counts as complete
/// when the file is there (run() writes it whole or not at all) and holds
/// the member's own scenario (/scenario/text); any other file is run again
/// over. Errors: a member's run (its status, prefixed with the member),
/// cancellation (kCancelled: finished members stay and a rerun reuses them),
/// I/O (kUnavailable naming the path).
Result<LocalStudyOutcome> run_study_locally(const v1::Study& study, const CheckedStudy& checked,
                                            const LocalStudyOptions& options,
                                            StudyObserver& observer, std::stop_token stop = {});

}  // namespace ldem
