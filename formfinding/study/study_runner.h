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
// Ipopt cases run one at a time (a process-wide lock: MUMPS is not thread-safe); newton and flips
// cases run fully in parallel, with OpenBLAS limited to one thread while jobs > 1.
// Resume: a case is skipped when DIR/cases/NAME/case.json has status "converged" or "not
// converged", its input_hash equals the current one, and the folder reads back consistently
// (readResultFolder). The input hash is FNV-1a 64 over the merged project JSON (absolute paths)
// and the bytes of every file it refers to (plan mesh or outline, load image or CSV). Failed
// cases are run again.
// Sharding: shard i/N runs the cases with index % N == i (0 <= i < N); study_merge.h joins them.
#include <functional>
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

}  // namespace ff
