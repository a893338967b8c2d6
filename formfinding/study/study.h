#pragma once
// Load-case and parameter studies (issue 7): many self-supporting solves of one base project,
// run in parallel, resumable, splittable into shards and merged back.
//
// Study file (JSON, key order kept):
//   {
//     "name": "dome-rise", "description": "...",          optional strings
//     "base": "../dome/project.json",                     the base project (relative to the study file)
//     "overrides": {project keys},                        optional, applied to every case first
//     "cases": [{"name": "heavy", "overrides": {...}}],   explicit cases, each applied to the base alone
//     "sweep": {"rise": [1, 2, 3], "loads.uniform": [1, 2]},   cartesian product
//     "jobs": 4                                           optional default for --jobs
//   }
// Overrides use project.h's applyOverrides (RFC 7386 merge patch; setting loads.uniform/image/csv
// replaces the other load sources). A sweep key is a project key or a dotted path into nested
// objects: "loads.uniform": 2 is the override {"loads": {"uniform": 2}}. Relative paths inside
// overrides are resolved against the BASE PROJECT's folder (they are merged into its JSON).
// Cases: the explicit ones in file order, then the sweep's in odometer order (first key slowest,
// last fastest), indexed 0..n-1. A sweep case is named "key-value_key-value" (e.g.
// "rise-1.5_loads.uniform-2"), every character outside [A-Za-z0-9.+-] replaced by '-'. Case
// names must be unique, non-empty, folder-safe ([A-Za-z0-9._+-], not starting with '.').
//
// Output folder DIR:
//   DIR/cases/NAME/   the case's result folder (result_folder.h) plus
//                     project.json (the merged project, paths re-based: `formfind solve` runs it) and
//                     case.json ({"name", "index", "input_hash", "status", "row"}), written last
//   DIR/summary.csv   one row per case: summaryColumns(keys) (CSV, RFC 4180 quoting, %.17g numbers,
//                     empty cells for values a failed case does not have)
//   DIR/summary.json  {"study", "total_cases", "shard", "columns", "cases": [row objects + "index",
//                     "input_hash"]}
//   DIR/summary.svg   summary_plot.h
// Every file goes through atomic_file.h.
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
// Sharding: shard i/N runs the cases with index % N == i (0 <= i < N); merge joins shard folders.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace ff {

struct StudyCase {
  std::string name;
  int index = 0;
  bool from_sweep = false;
  nlohmann::ordered_json overrides;   // the case's own overrides (sweep: built from its values)
  nlohmann::ordered_json parameters;  // swept key -> value (sweep cases only; object)
};

struct Study {
  std::string path;           // the study file (empty when parsed from memory)
  std::string name, description;
  std::string base_path;      // resolved base project path
  nlohmann::ordered_json common_overrides = nlohmann::ordered_json::object();
  std::vector<std::string> sweep_keys;  // in file order
  std::vector<StudyCase> cases;         // explicit, then sweep
  std::optional<int> jobs;
};

// Parses a study; relative "base" is resolved against base_dir. Throws ff::Error naming the key
// (unknown keys, wrong types, empty sweep lists, duplicate or unsafe names, no cases at all).
Study parseStudy(const nlohmann::ordered_json& json, const std::string& base_dir);
Study loadStudy(const std::string& path);

// "case,method,H,rise,converged,max_height,min_dual_length,equilibrium_residual,total_load,
// total_reaction,max_axial_force,seconds,error" then the swept keys not already among them.
std::vector<std::string> summaryColumns(const std::vector<std::string>& sweep_keys);

// The merged project JSON of a case (base + common overrides + case overrides), not validated.
nlohmann::json caseProjectJson(const Study& study, const StudyCase& c);
// Sets the value at a dotted path ("loads.uniform") in an object, creating nested objects.
void setDotted(nlohmann::ordered_json& object, const std::string& dotted, const nlohmann::ordered_json& value);
// The value at a dotted path, or nullopt.
std::optional<nlohmann::json> getDotted(const nlohmann::json& object, const std::string& dotted);
// Folder-safe name part: characters outside [A-Za-z0-9.+-] become '-'.
std::string sanitizeName(const std::string& text);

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

// Called (from worker threads, serialised by a lock) as each case finishes.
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

struct MergeResult {
  int cases = 0;          // rows in the merged summary
  int duplicates = 0;     // identical rows found in more than one input
  int total_cases = 0;    // the study's case count
  std::vector<std::string> missing;  // case indices not present in any input (names unknown): "#3"
};

// Joins shard folders: case folders are copied into out_dir/cases/, summaries joined in index
// order. The same case in two inputs must have the same input hash and row (ignoring seconds),
// else ff::Error names it; inputs from different studies (names/columns differ) are refused.
MergeResult mergeStudies(const std::vector<std::string>& input_dirs, const std::string& out_dir);

// Writes summary.csv, summary.json and summary.svg for rows (index order) into out_dir.
void writeStudySummary(const std::string& out_dir, const nlohmann::json& study_info,
                       const std::vector<std::string>& columns, const std::vector<nlohmann::json>& rows);

}  // namespace ff
