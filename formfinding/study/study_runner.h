#pragma once
// Running a study's cases (study.h) in parallel into an output folder DIR, resumably.
//
//   DIR/cases/NAME/   the case's result folder (result_folder.h) plus
//                     project.json (the merged project, paths re-based: `formfind solve` runs it) and
//                     case.json ({"name", "index", "from_sweep", "parameters", "input_hash",
//                     "status", "row"}), written last
//   DIR/summary.*     study_summary.h
//
// Row values: method and H as solved (H "auto" resolved to its number), rise as given (empty
// without), max_axial_force = max over edges of q * 3D length, seconds = the case's wall time
// (load, mesh, solve, write; a skipped case keeps its original run's), error = the exception's
// message, or the solver's message when a shell was produced but did not converge; empty when
// converged. Swept keys: the merged project's value at that path (empty when absent); a swept
// key whose name is already a column (H, rise, method) is not repeated.
//
// Isolation: a case that throws is recorded (converged false, error) and never stops the others;
// its folder then holds only case.json (status "failed") and project.json when it parsed (result
// files of an earlier run with other inputs are removed, so every report.json in DIR/cases is
// the current case's).
// With StudyOptions::isolate each case runs in a forked child (case_process.h), which records a
// crash (a signal, the OOM killer) as a failed case with what killed it.
// Ipopt cases run one at a time (a process-wide lock: MUMPS is not thread-safe); newton and flips
// cases run fully in parallel, with OpenBLAS limited to one thread while jobs > 1.
// Resume: a case is skipped when DIR/cases/NAME/case.json has status "converged" or "not
// converged", its input_hash equals the current one, and the folder reads back consistently
// (readResultFolder). The input hash is FNV-1a 64 over the merged project JSON (absolute paths)
// and the bytes of every file it refers to (plan mesh or outline, load image or CSV). Failed
// cases are run again.
// Sharding: shard i/N runs the cases with index % N == i (0 <= i < N); study_merge.h joins them.
// Array tasks of a cluster (slurm_array.h) share one DIR: each writes its shard's summaries into
// its own StudyOptions::summary_dir, and the merge joins those into DIR.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "formfinding/study/study_file.h"

namespace ff {

struct StudyOptions {
  int jobs = 0;            // worker threads; 0: the study's "jobs", else hardware_concurrency
  int shard_index = 0;     // run cases with index % shard_count == shard_index
  int shard_count = 1;
  bool resume = true;      // skip completed cases with the same inputs
  std::string summary_dir; // where summary.* are written; empty: out_dir
  bool isolate = false;    // each case in a child process of its own (case_process.h): a case
                           // that crashes is recorded as failed instead of ending the study
  void validate() const;   // throws ff::Error naming the bad option
};

enum class CaseStatus { Converged, NotConverged, Failed, Skipped };
const char* toString(CaseStatus s);

struct CaseOutcome {
  std::string name;
  int index = 0;
  CaseStatus status = CaseStatus::Failed;  // Skipped: an earlier identical result was kept
  bool previously_converged = false;       // for Skipped
  nlohmann::json row;                      // summary row object (keys = columns)
  std::string error;
  double seconds = 0;
};

// Called (from worker threads, serialised by a lock) as each case finishes; what it throws is
// ignored.
using StudyProgress = std::function<void(const CaseOutcome&, int done, int total)>;

struct StudyRunResult {
  std::vector<CaseOutcome> outcomes;  // the shard's cases in index order
  int converged = 0, not_converged = 0, failed = 0, skipped = 0;  // skipped also count as (not) converged
  int total_cases = 0;                // in the whole study
  double seconds = 0;                 // wall time
};

// Runs the study's (shard's) cases into out_dir (created if missing) and writes the summaries.
// Throws ff::Error only for an unusable out_dir or bad options; case failures are outcomes.
StudyRunResult runStudy(const Study& study, const std::string& out_dir, const StudyOptions& options = {},
                        const StudyProgress& progress = {});

// The pieces of runStudy, for runners that place the cases themselves (case_process.h, the Python
// module's Dask runner). out_dir/cases must exist (prepareOutputFolder).
//
// One case into out_dir/cases/NAME in this process and thread, exactly as runStudy runs it
// (resume, isolation, case.json last); never throws.
CaseOutcome runStudyCase(const Study& study, const StudyCase& c, const std::string& out_dir, bool resume = true);
// What runStudy would report for c without running it: Skipped with the earlier row when out_dir
// holds its complete result with the current inputs; nullopt when it would run. Never throws.
std::optional<CaseOutcome> completedStudyCase(const Study& study, const StudyCase& c, const std::string& out_dir);
// Records c as failed with `error` when its run could not finish (its process died): its result
// files are removed, project.json holds the current merged project (when it parses) and case.json
// says "failed"; the row has `seconds`. Never throws.
CaseOutcome recordFailedStudyCase(const Study& study, const StudyCase& c, const std::string& out_dir,
                                  const std::string& error, double seconds);
// Counts the outcomes (any order; returned in index order) and writes the summaries into
// options.summary_dir or out_dir, as runStudy does after its cases; seconds is left 0. Throws
// ff::Error when a summary cannot be written.
StudyRunResult finishStudy(const Study& study, const std::string& out_dir, std::vector<CaseOutcome> outcomes,
                           const StudyOptions& options = {});

}  // namespace ff
