#include "formfinding/study/study_runner.h"

#include <dlfcn.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

#include "formfinding/base/atomic_file.h"
#include "formfinding/base/atomic_file_set.h"
#include "formfinding/base/error.h"
#include "formfinding/base/json_file.h"
#include "formfinding/base/stopwatch.h"
#include "formfinding/io/fit_project.h"
#include "formfinding/io/project.h"
#include "formfinding/io/result_folder.h"
#include "formfinding/io/result_folder_reader.h"
#include "formfinding/shell/self_supporting.h"
#include "formfinding/shell/shell_fit.h"
#include "formfinding/study/case_process.h"
#include "formfinding/study/study_summary.h"

namespace ff {

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

std::string readFileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot read " + path);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// FNV-1a, 64 bit.
struct Fnv {
  std::uint64_t h = 1469598103934665603ull;
  void add(const std::string& s) {
    for (unsigned char c : s) {
      h ^= c;
      h *= 1099511628211ull;
    }
    add64(s.size());
  }
  void add64(std::uint64_t v) {
    for (int k = 0; k < 8; ++k) {
      h ^= (v >> (8 * k)) & 0xff;
      h *= 1099511628211ull;
    }
  }
  std::string hex() const {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
    return buf;
  }
};

std::string inputHash(const json& merged, const Project& p, StudyCommand command) {
  Fnv f;
  f.add("formfind study case v1");
  if (command == StudyCommand::Fit) f.add("fit");  // solve studies keep their hashes
  f.add(merged.dump());
  f.add(fs::absolute(p.base_dir).lexically_normal().string());
  const std::string target = command == StudyCommand::Fit ? projectTarget(p).path : std::string();
  for (const std::string* path :
       {&p.plan.mesh_path, &p.plan.outline_path, &p.loads.image_path, &p.loads.csv_path, &target}) {
    if (path->empty()) continue;
    f.add(*path);
    f.add(readFileBytes(*path));
  }
  return f.hex();
}

json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

// With several cases in parallel, OpenBLAS's own threads (CHOLMOD's supernodal BLAS) only spin
// against each other: measured 2x the CPU time at --jobs 2 for the same work. One BLAS thread per
// case while the study runs; looked up at run time, so any other BLAS is left alone.
class BlasThreadLimit {
 public:
  explicit BlasThreadLimit(bool active) {
    if (!active) return;
    set_ = reinterpret_cast<void (*)(int)>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
    auto get = reinterpret_cast<int (*)()>(dlsym(RTLD_DEFAULT, "openblas_get_num_threads"));
    if (!set_ || !get) {
      set_ = nullptr;
      return;
    }
    previous_ = get();
    set_(1);
  }
  ~BlasThreadLimit() {
    if (set_) set_(previous_);
  }
  BlasThreadLimit(const BlasThreadLimit&) = delete;
  BlasThreadLimit& operator=(const BlasThreadLimit&) = delete;

 private:
  void (*set_)(int) = nullptr;
  int previous_ = 1;
};

json emptyRow(const StudyCase& c, const std::vector<std::string>& columns) {
  json row = json::object();
  for (const auto& col : columns) row[col] = nullptr;
  row["case"] = c.name;
  row["converged"] = false;
  return row;
}

void fillParameterColumns(json& row, const json& merged, const Study& study) {
  const auto& fixed = fixedSummaryColumns();
  for (const auto& key : study.sweep_keys) {
    if (std::find(fixed.begin(), fixed.end(), key) != fixed.end()) continue;
    const auto v = getDotted(merged, key);
    row[key] = v ? *v : json(nullptr);
  }
}

// One case's folder and what is known of it so far.
struct CaseRun {
  const StudyCase& c;
  fs::path dir;
  std::string case_json;
  std::string hash;           // empty until the project parsed
  bool project_written = false;
  CaseOutcome out;

  // case.json's fields besides "status" and "row".
  void describe(json& meta) const {
    meta["name"] = c.name;
    meta["index"] = c.index;
    meta["from_sweep"] = c.from_sweep;
    meta["parameters"] = plainJson(c.parameters);
    meta["input_hash"] = hash.empty() ? json(nullptr) : json(hash);
  }
};

// Resume: the earlier outcome when case.json records a finished run with the same input hash and
// the folder reads back; nothing otherwise (then the case runs again).
bool reuseEarlierRun(CaseRun& run) {
  if (!fs::exists(run.case_json)) return false;
  try {
    const json meta = readJsonFile(run.case_json);
    const std::string status = meta.value("status", "");
    if (!(meta.value("input_hash", json()).is_string() && meta["input_hash"].get<std::string>() == run.hash &&
          (status == "converged" || status == "not converged") && meta.contains("row") && meta["row"].is_object()))
      return false;
    readResultFolder(run.dir.string());  // throws when incomplete or inconsistent
    run.out.status = CaseStatus::Skipped;
    run.out.previously_converged = status == "converged";
    run.out.row = meta["row"];
    run.out.error = run.out.row.value("error", json()).is_string() ? run.out.row["error"].get<std::string>() : "";
    return true;
  } catch (const std::exception&) {
    return false;  // not reusable: run again
  }
}

// The row's columns of a solved (or fitted) shell.
void fillResultRow(json& row, const SelfSupportingResult& r) {
  row["method"] = toString(r.method);
  row["H"] = number(r.H);
  row["converged"] = r.converged;
  row["max_height"] = number(r.max_height);
  row["min_dual_length"] = number(r.min_dual_length);
  row["equilibrium_residual"] = number(r.equilibrium_residual);
  row["total_load"] = number(r.total_load);
  row["total_reaction"] = number(r.total_reaction);
  row["max_axial_force"] = number(r.axial_forces.size() ? r.axial_forces.maxCoeff() : 0.0);
}

// Fits the case's project to its target (formfind fit) into its folder: the solve's row plus the
// deviation columns.
void fitCase(CaseRun& run, const Project& project) {
  const FitResult r = fitShell(buildFitProblem(project));
  AtomicFileSet files;
  writeFitFolder(files, run.dir.string(), r, project);
  files.commit();
  json& row = run.out.row;
  fillResultRow(row, r.shell);
  row["converged"] = r.converged;
  row["max_deviation"] = number(r.max_deviation);
  row["rms_deviation"] = number(r.rms_deviation);
  row["rms_deviation_relative"] = number(r.rms_deviation / r.diameter);
  row["error"] = r.converged ? json(nullptr) : json(r.message);
  run.out.status = r.converged ? CaseStatus::Converged : CaseStatus::NotConverged;
  run.out.error = r.converged ? "" : r.message;
}

// Solves (or fits, StudyCommand::Fit) the case's project into its folder and fills the row.
void solveCase(CaseRun& run, const Project& project, StudyCommand command) {
  fs::create_directories(run.dir);
  {
    json meta = {{"status", "running"}};
    run.describe(meta);
    meta["input_hash"] = nullptr;  // a half-written folder must never look complete
    writeJsonFile(run.case_json, meta);
  }
  saveProject(project, (run.dir / "project.json").string());
  run.project_written = true;
  if (command == StudyCommand::Fit) {
    fitCase(run, project);
    return;
  }
  ShellProblem problem = buildShellProblem(project);
  const SelfSupportingResult r = solveSelfSupporting(problem);  // Ipopt serialises itself (solver/ipopt_problem.h)
  writeResultFolder(run.dir.string(), r);

  json& row = run.out.row;
  fillResultRow(row, r);
  row["error"] = r.converged ? json(nullptr) : json(r.message);
  run.out.status = r.converged ? CaseStatus::Converged : CaseStatus::NotConverged;
  run.out.error = r.converged ? "" : r.message;
}

// Merges the case's project into its row (swept values, method, H, rise as given), parses it and
// hashes its inputs. Throws ff::Error when the project does not parse.
Project prepareCase(CaseRun& run, const Study& study) {
  json merged = caseProjectJson(study, run.c);
  json& row = run.out.row;
  fillParameterColumns(row, merged, study);
  if (merged.contains("method") && merged["method"].is_string()) row["method"] = merged["method"];
  if (merged.contains("H") && merged["H"].is_number()) row["H"] = merged["H"];
  if (merged.contains("rise") && merged["rise"].is_number()) row["rise"] = merged["rise"];
  const fs::path base_dir = fs::path(study.base_path).parent_path();
  Project project;
  try {
    project = parseProject(merged, base_dir.string());
  } catch (const Error& e) {
    throw Error(std::string("case project: ") + e.what());
  }
  row["method"] = toString(project.method);
  run.hash = inputHash(merged, project, study.command);
  return project;
}

// Skips the case when an earlier identical run can be kept, else solves it. Returns true when
// skipped.
bool prepareAndSolve(CaseRun& run, const Study& study, bool resume) {
  const Project project = prepareCase(run, study);
  if (resume && reuseEarlierRun(run)) return true;
  solveCase(run, project, study.command);
  return false;
}

// A failed case keeps no result files of another run (other inputs, or interrupted).
void recordFailure(CaseRun& run) {
  run.out.row["converged"] = false;
  run.out.row["error"] = run.out.error;
  std::error_code ec;
  for (const char* f : {"report.json", "shell.obj", "vertices.csv", "edges.csv"}) fs::remove(run.dir / f, ec);
  if (!run.project_written) fs::remove(run.dir / "project.json", ec);
}

// case.json with the final status and row, written last.
void writeCaseRecord(CaseRun& run) {
  try {
    fs::create_directories(run.dir);
    json meta = {{"status", toString(run.out.status)}};
    run.describe(meta);
    meta["row"] = run.out.row;
    writeJsonFile(run.case_json, meta);
  } catch (const std::exception& e) {
    if (run.out.status != CaseStatus::Failed) {
      run.out.status = CaseStatus::Failed;
      run.out.error = std::string("cannot record the case: ") + e.what();
      run.out.row["converged"] = false;
      run.out.row["error"] = run.out.error;
    }
  }
}

CaseRun startCaseRun(const StudyCase& c, const std::string& out_dir, const std::vector<std::string>& columns) {
  CaseRun run{c, fs::path(out_dir) / "cases" / c.name, "", "", false, {}};
  run.case_json = (run.dir / "case.json").string();
  run.out.name = c.name;
  run.out.index = c.index;
  run.out.row = emptyRow(c, columns);
  return run;
}

// Runs (or skips) one case; never throws.
CaseOutcome runCase(const Study& study, const StudyCase& c, const std::string& out_dir,
                    const std::vector<std::string>& columns, bool resume) {
  const Stopwatch stopwatch;
  CaseRun run = startCaseRun(c, out_dir, columns);
  try {
    if (prepareAndSolve(run, study, resume)) {
      run.out.seconds = stopwatch.seconds();
      return run.out;
    }
  } catch (const std::exception& e) {
    run.out.status = CaseStatus::Failed;
    run.out.error = e.what();
  } catch (...) {
    run.out.status = CaseStatus::Failed;
    run.out.error = "unknown exception";
  }
  if (run.out.status == CaseStatus::Failed) recordFailure(run);
  run.out.seconds = stopwatch.seconds();
  run.out.row["seconds"] = run.out.seconds;
  writeCaseRecord(run);
  return run.out;
}

// Calls task(k) for k = 0..count-1 on `jobs` threads, each k once, in any order.
void runInParallel(int jobs, size_t count, const std::function<void(size_t)>& task) {
  std::atomic<size_t> next{0};
  auto worker = [&]() {
    for (size_t k = next.fetch_add(1); k < count; k = next.fetch_add(1)) task(k);
  };
  std::vector<std::thread> threads;
  for (int t = 0; t < jobs; ++t) threads.emplace_back(worker);
  for (auto& t : threads) t.join();
}

int jobCount(const Study& study, const StudyOptions& options, size_t cases) {
  int jobs = options.jobs > 0 ? options.jobs : study.jobs.value_or(0);
  if (jobs <= 0) jobs = std::max(1u, std::thread::hardware_concurrency());
  return std::max(1, std::min<int>(jobs, static_cast<int>(cases)));
}

void countOutcome(const CaseOutcome& o, StudyRunResult& result) {
  switch (o.status) {
    case CaseStatus::Converged: ++result.converged; break;
    case CaseStatus::NotConverged: ++result.not_converged; break;
    case CaseStatus::Failed: ++result.failed; break;
    case CaseStatus::Skipped:
      ++result.skipped;
      if (o.previously_converged) ++result.converged;
      else ++result.not_converged;
      break;
  }
}

// The summary rows: each outcome's row with its index, sweep parameters and input hash (read back
// from case.json, for merge conflict checks).
std::vector<json> summaryRows(const Study& study, const std::vector<CaseOutcome>& outcomes, const std::string& out_dir) {
  std::vector<json> rows;
  for (const auto& o : outcomes) {
    json row = o.row;
    const StudyCase& c = study.cases[static_cast<size_t>(o.index)];
    row["index"] = o.index;
    row["from_sweep"] = c.from_sweep;
    row["parameters"] = plainJson(c.parameters);
    try {
      const json meta = readJsonFile((fs::path(out_dir) / "cases" / row["case"].get<std::string>() / "case.json").string());
      row["input_hash"] = meta.value("input_hash", json());
    } catch (const std::exception&) {
      row["input_hash"] = nullptr;
    }
    rows.push_back(row);
  }
  return rows;
}

json studyInfo(const Study& study, const StudyOptions& options) {
  json info = {{"name", study.name},
               {"path", study.path.empty() ? "" : fs::absolute(study.path).lexically_normal().string()},
               {"base", study.base_path},
               {"sweep_keys", study.sweep_keys},
               {"total_cases", study.cases.size()}};
  info["shard"] = std::to_string(options.shard_index) + "/" + std::to_string(options.shard_count);
  return info;
}

}  // namespace

void StudyOptions::validate() const {
  if (jobs < 0) throw Error("--jobs must be a positive number of worker threads");
  if (shard_count < 1) throw Error("--shard i/N needs N >= 1");
  if (shard_index < 0 || shard_index >= shard_count)
    throw Error("--shard i/N needs 0 <= i < N (got " + std::to_string(shard_index) + "/" + std::to_string(shard_count) + ")");
}

const char* toString(CaseStatus s) {
  switch (s) {
    case CaseStatus::Converged: return "converged";
    case CaseStatus::NotConverged: return "not converged";
    case CaseStatus::Failed: return "failed";
    case CaseStatus::Skipped: return "skipped";
  }
  return "?";
}

StudyRunResult runStudy(const Study& study, const std::string& out_dir, const StudyOptions& options,
                        const StudyProgress& progress) {
  options.validate();
  prepareOutputFolder(out_dir);
  prepareOutputFolder((fs::path(out_dir) / "cases").string());
  if (!options.summary_dir.empty()) prepareOutputFolder(options.summary_dir);
  const Stopwatch stopwatch;
  const std::vector<std::string> columns = summaryColumns(study.sweep_keys, study.command);

  std::vector<const StudyCase*> mine;
  for (const auto& c : study.cases)
    if (c.index % options.shard_count == options.shard_index) mine.push_back(&c);
  const int jobs = jobCount(study, options, mine.size());

  std::vector<CaseOutcome> outcomes(mine.size());
  std::mutex report_mutex;
  int done = 0;
  BlasThreadLimit blas_limit(jobs > 1);
  runInParallel(jobs, mine.size(), [&](size_t k) {
    CaseOutcome o = options.isolate ? runStudyCaseInChild(study, *mine[k], out_dir, options.resume)
                                    : runCase(study, *mine[k], out_dir, columns, options.resume);
    std::lock_guard<std::mutex> lock(report_mutex);
    outcomes[k] = o;
    ++done;
    if (progress) {
      try {
        progress(o, done, static_cast<int>(mine.size()));
      } catch (...) {
      }
    }
  });
  StudyRunResult result = finishStudy(study, out_dir, std::move(outcomes), options);
  result.seconds = stopwatch.seconds();
  return result;
}

CaseOutcome runStudyCase(const Study& study, const StudyCase& c, const std::string& out_dir, bool resume) {
  return runCase(study, c, out_dir, summaryColumns(study.sweep_keys, study.command), resume);
}

std::optional<CaseOutcome> completedStudyCase(const Study& study, const StudyCase& c, const std::string& out_dir) {
  CaseRun run = startCaseRun(c, out_dir, summaryColumns(study.sweep_keys, study.command));
  try {
    prepareCase(run, study);
    if (reuseEarlierRun(run)) return run.out;
  } catch (const std::exception&) {
  }
  return std::nullopt;
}

CaseOutcome recordFailedStudyCase(const Study& study, const StudyCase& c, const std::string& out_dir,
                                  const std::string& error, double seconds) {
  CaseRun run = startCaseRun(c, out_dir, summaryColumns(study.sweep_keys, study.command));
  try {
    const Project project = prepareCase(run, study);
    fs::create_directories(run.dir);
    saveProject(project, (run.dir / "project.json").string());
    run.project_written = true;
  } catch (const std::exception&) {
    run.hash.clear();  // the project does not parse or cannot be written: recorded without it
  }
  run.out.status = CaseStatus::Failed;
  run.out.error = error;
  recordFailure(run);
  run.out.seconds = seconds;
  run.out.row["seconds"] = seconds;
  writeCaseRecord(run);
  return run.out;
}

StudyRunResult finishStudy(const Study& study, const std::string& out_dir, std::vector<CaseOutcome> outcomes,
                           const StudyOptions& options) {
  StudyRunResult result;
  result.total_cases = static_cast<int>(study.cases.size());
  result.outcomes = std::move(outcomes);
  std::sort(result.outcomes.begin(), result.outcomes.end(),
            [](const CaseOutcome& a, const CaseOutcome& b) { return a.index < b.index; });
  for (const auto& o : result.outcomes) countOutcome(o, result);
  const std::string summary_dir = options.summary_dir.empty() ? out_dir : options.summary_dir;
  writeStudySummary(summary_dir, studyInfo(study, options), summaryColumns(study.sweep_keys, study.command),
                    summaryRows(study, result.outcomes, out_dir));
  return result;
}

}  // namespace ff
