#include "formfinding/study/study.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <dlfcn.h>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "formfinding/base/atomic_file.h"
#include "formfinding/base/error.h"
#include "formfinding/io/project.h"
#include "formfinding/io/result_folder.h"
#include "formfinding/io/result_folder_reader.h"
#include "formfinding/shell/self_supporting.h"
#include "formfinding/study/summary_plot.h"

namespace ff {

namespace fs = std::filesystem;
using json = nlohmann::json;
using ojson = nlohmann::ordered_json;

namespace {

const char* const kFixedColumns[] = {"case",           "method",          "H",         "rise",    "converged",
                                     "max_height",     "min_dual_length", "equilibrium_residual", "total_load",
                                     "total_reaction", "max_axial_force", "seconds",   "error"};

json toPlain(const ojson& o) { return json::parse(o.dump()); }

bool folderSafe(const std::string& name) {
  if (name.empty() || name[0] == '.') return false;
  for (char ch : name)
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '.' || ch == '_' || ch == '+' || ch == '-')) return false;
  return true;
}

std::string valueText(const ojson& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_float()) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.15g", v.get<double>());
    return buf;
  }
  return v.dump();
}

std::string readFileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot read " + path);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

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

json readJsonFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error("cannot open " + path + ": " + (fs::exists(path) ? "not readable" : "no such file"));
  try {
    return json::parse(in);
  } catch (const json::exception& e) {  // parse_error, or out_of_range for 1e999
    std::string what = e.what();
    const auto p = what.find("] ");
    throw Error(path + " is not valid JSON: " + (p == std::string::npos ? what : what.substr(p + 2)));
  }
}

void writeJsonAtomically(const std::string& path, const json& j) {
  writeFileAtomically(path, [&](std::ostream& os) { os << j.dump(2) << "\n"; });
}

std::string csvCell(const json& v) {
  if (v.is_null()) return "";
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number_integer() || v.is_number_unsigned()) return v.dump();
  if (v.is_number_float()) {
    const double d = v.get<double>();
    if (!std::isfinite(d)) return "";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", d);
    return buf;
  }
  const std::string s = v.is_string() ? v.get<std::string>() : v.dump();
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char ch : s) {
    if (ch == '"') q += '"';
    q += ch;
  }
  return q + "\"";
}

json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

// Ipopt (MUMPS) is not re-entrant: one Ipopt case at a time per process.
std::mutex& ipoptMutex() {
  static std::mutex m;
  return m;
}

std::string inputHash(const json& merged, const Project& p) {
  Fnv f;
  f.add("formfind study case v1");
  f.add(merged.dump());
  f.add(fs::absolute(p.base_dir).lexically_normal().string());
  for (const std::string* path : {&p.plan.mesh_path, &p.plan.outline_path, &p.loads.image_path, &p.loads.csv_path}) {
    if (path->empty()) continue;
    f.add(*path);
    f.add(readFileBytes(*path));
  }
  return f.hex();
}

bool sameRow(const json& a, const json& b) {
  json x = a, y = b;
  x.erase("seconds");
  y.erase("seconds");
  return x == y;
}

void copyFileAtomically(const fs::path& from, const fs::path& to) {
  writePathAtomically(
      to.string(),
      [&](const std::string& tmp) {
        fs::copy_file(from, tmp, fs::copy_options::overwrite_existing);
        return true;
      },
      "copy of " + from.string());
}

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

}  // namespace

std::string sanitizeName(const std::string& text) {
  std::string s = text;
  for (char& ch : s)
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '.' || ch == '+' || ch == '-')) ch = '-';
  return s;
}

void setDotted(ojson& object, const std::string& dotted, const ojson& value) {
  ojson* node = &object;
  size_t start = 0;
  while (true) {
    const size_t dot = dotted.find('.', start);
    const std::string key = dotted.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (key.empty()) throw Error("sweep key \"" + dotted + "\" has an empty part; write keys like \"loads.uniform\"");
    if (dot == std::string::npos) {
      (*node)[key] = value;
      return;
    }
    ojson& next = (*node)[key];
    if (!next.is_object()) next = ojson::object();
    node = &next;
    start = dot + 1;
  }
}

std::optional<json> getDotted(const json& object, const std::string& dotted) {
  const json* node = &object;
  size_t start = 0;
  while (true) {
    const size_t dot = dotted.find('.', start);
    const std::string key = dotted.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (!node->is_object() || !node->contains(key)) return std::nullopt;
    node = &(*node)[key];
    if (dot == std::string::npos) return *node;
    start = dot + 1;
  }
}

std::vector<std::string> summaryColumns(const std::vector<std::string>& sweep_keys) {
  std::vector<std::string> cols(std::begin(kFixedColumns), std::end(kFixedColumns));
  for (const auto& k : sweep_keys)
    if (std::find(cols.begin(), cols.end(), k) == cols.end()) cols.push_back(k);
  return cols;
}

Study parseStudy(const ojson& j, const std::string& base_dir) {
  if (!j.is_object()) throw Error("a study must be a JSON object with \"base\" and \"cases\" and/or \"sweep\"");
  static const std::set<std::string> known = {"name", "description", "base", "overrides", "cases", "sweep", "jobs"};
  for (auto it = j.begin(); it != j.end(); ++it)
    if (!known.count(it.key()))
      throw Error("unknown key \"" + it.key() + "\" in the study; known keys: name, description, base, overrides, cases, "
                  "sweep, jobs");
  Study s;
  auto str = [&](const char* key) -> std::string {
    if (!j[key].is_string()) throw Error(std::string(key) + " must be a string");
    return j[key].get<std::string>();
  };
  if (j.contains("name")) s.name = str("name");
  if (j.contains("description")) s.description = str("description");
  if (!j.contains("base")) throw Error("the study has no \"base\": give the path of the base project file");
  {
    fs::path b(str("base"));
    if (b.empty()) throw Error("base is an empty path");
    if (b.is_relative()) b = fs::path(base_dir.empty() ? "." : base_dir) / b;
    s.base_path = fs::absolute(b).lexically_normal().string();
  }
  if (j.contains("overrides")) {
    if (!j["overrides"].is_object()) throw Error("overrides must be an object of project keys");
    s.common_overrides = j["overrides"];
  }
  if (j.contains("jobs")) {
    if (!j["jobs"].is_number_integer() || j["jobs"].get<long long>() < 1 || j["jobs"].get<long long>() > 4096)
      throw Error("jobs must be a positive integer (at most 4096)");
    s.jobs = j["jobs"].get<int>();
  }
  std::set<std::string> names;
  auto addCase = [&](StudyCase c) {
    if (!folderSafe(c.name))
      throw Error("case name \"" + c.name + "\" is not folder-safe: use letters, digits, '.', '_', '+', '-', not starting with '.'");
    if (!names.insert(c.name).second)
      throw Error("two cases are named \"" + c.name + "\"; case names must be unique (they name the result folders)");
    c.index = static_cast<int>(s.cases.size());
    s.cases.push_back(std::move(c));
  };
  if (j.contains("cases")) {
    if (!j["cases"].is_array()) throw Error("cases must be an array of {\"name\": ..., \"overrides\": {...}}");
    for (size_t k = 0; k < j["cases"].size(); ++k) {
      const ojson& e = j["cases"][k];
      const std::string where = "cases[" + std::to_string(k) + "]";
      if (!e.is_object()) throw Error(where + " must be an object {\"name\": ..., \"overrides\": {...}}");
      for (auto it = e.begin(); it != e.end(); ++it)
        if (it.key() != "name" && it.key() != "overrides")
          throw Error("unknown key \"" + where + "." + it.key() + "\"; known keys: name, overrides");
      if (!e.contains("name") || !e["name"].is_string()) throw Error(where + ".name must be a string");
      StudyCase c;
      c.name = e["name"].get<std::string>();
      c.overrides = ojson::object();
      if (e.contains("overrides")) {
        if (!e["overrides"].is_object()) throw Error(where + ".overrides must be an object of project keys");
        c.overrides = e["overrides"];
      }
      c.parameters = ojson::object();
      addCase(std::move(c));
    }
  }
  if (j.contains("sweep")) {
    const ojson& sw = j["sweep"];
    if (!sw.is_object() || sw.empty()) throw Error("sweep must be a non-empty object {\"key\": [values], ...}");
    std::vector<const ojson*> lists;
    for (auto it = sw.begin(); it != sw.end(); ++it) {
      if (!it.value().is_array() || it.value().empty())
        throw Error("sweep." + it.key() + " must be a non-empty array of values");
      if (it.key().empty() || it.key().front() == '.' || it.key().back() == '.' ||
          it.key().find("..") != std::string::npos)
        throw Error("sweep key \"" + it.key() + "\" is not a project key or dotted path like \"loads.uniform\"");
      s.sweep_keys.push_back(it.key());
      lists.push_back(&it.value());
    }
    std::vector<size_t> at(lists.size(), 0);
    while (true) {
      StudyCase c;
      c.from_sweep = true;
      c.overrides = ojson::object();
      c.parameters = ojson::object();
      for (size_t k = 0; k < lists.size(); ++k) {
        const ojson& v = (*lists[k])[at[k]];
        setDotted(c.overrides, s.sweep_keys[k], v);
        c.parameters[s.sweep_keys[k]] = v;
        if (!c.name.empty()) c.name += "_";
        c.name += sanitizeName(s.sweep_keys[k]) + "-" + sanitizeName(valueText(v));
      }
      addCase(std::move(c));
      size_t k = lists.size();
      while (k > 0) {
        --k;
        if (++at[k] < lists[k]->size()) break;
        at[k] = 0;
        if (k == 0) {
          k = lists.size() + 1;
          break;
        }
      }
      if (k == lists.size() + 1) break;
    }
  }
  if (s.cases.empty()) throw Error("the study has no cases: give \"cases\" and/or \"sweep\"");
  return s;
}

Study loadStudy(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error("cannot open study " + path + ": " + (fs::exists(path) ? "not readable" : "no such file"));
  ojson j;
  try {
    j = ojson::parse(in);
  } catch (const ojson::exception& e) {  // parse_error, or out_of_range for 1e999
    std::string what = e.what();
    const auto p = what.find("] ");
    throw Error(path + " is not valid JSON: " + (p == std::string::npos ? what : what.substr(p + 2)));
  }
  try {
    Study s = parseStudy(j, fs::absolute(path).parent_path().string());
    s.path = path;
    return s;
  } catch (const Error& e) {
    throw Error(path + ": " + e.what());
  }
}

json caseProjectJson(const Study& study, const StudyCase& c) {
  json merged = readJsonFile(study.base_path);
  if (!merged.is_object()) throw Error(study.base_path + " is not a project (a JSON object)");
  applyOverrides(merged, toPlain(study.common_overrides));
  applyOverrides(merged, toPlain(c.overrides));
  return merged;
}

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

namespace {

json emptyRow(const Study& study, const StudyCase& c, const std::vector<std::string>& columns) {
  json row = json::object();
  for (const auto& col : columns) row[col] = nullptr;
  row["case"] = c.name;
  row["converged"] = false;
  return row;
}

void fillParameterColumns(json& row, const json& merged, const Study& study) {
  for (const auto& key : study.sweep_keys) {
    if (std::find(std::begin(kFixedColumns), std::end(kFixedColumns), key) != std::end(kFixedColumns)) continue;
    const auto v = getDotted(merged, key);
    row[key] = v ? *v : json(nullptr);
  }
}

// Runs (or skips) one case; never throws.
CaseOutcome runCase(const Study& study, const StudyCase& c, const std::string& out_dir,
                    const std::vector<std::string>& columns, bool resume) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  CaseOutcome out;
  out.name = c.name;
  out.index = c.index;
  out.row = emptyRow(study, c, columns);
  const fs::path dir = fs::path(out_dir) / "cases" / c.name;
  const std::string case_json = (dir / "case.json").string();
  std::string hash;
  bool project_written = false;
  auto finishMeta = [&](json& meta) {
    meta["name"] = c.name;
    meta["index"] = c.index;
    meta["from_sweep"] = c.from_sweep;
    meta["parameters"] = toPlain(c.parameters);
    meta["input_hash"] = hash.empty() ? json(nullptr) : json(hash);
  };
  try {
    json merged = caseProjectJson(study, c);
    fillParameterColumns(out.row, merged, study);
    if (merged.contains("method") && merged["method"].is_string()) out.row["method"] = merged["method"];
    if (merged.contains("H") && merged["H"].is_number()) out.row["H"] = merged["H"];
    if (merged.contains("rise") && merged["rise"].is_number()) out.row["rise"] = merged["rise"];
    const fs::path base_dir = fs::path(study.base_path).parent_path();
    Project project;
    try {
      project = parseProject(merged, base_dir.string());
    } catch (const Error& e) {
      throw Error(std::string("case project: ") + e.what());
    }
    out.row["method"] = toString(project.method);
    hash = inputHash(merged, project);

    if (resume && fs::exists(case_json)) {
      try {
        const json meta = readJsonFile(case_json);
        const std::string status = meta.value("status", "");
        if (meta.value("input_hash", json()).is_string() && meta["input_hash"].get<std::string>() == hash &&
            (status == "converged" || status == "not converged") && meta.contains("row") && meta["row"].is_object()) {
          readResultFolder(dir.string());  // throws when incomplete or inconsistent
          out.status = CaseStatus::Skipped;
          out.previously_converged = status == "converged";
          out.row = meta["row"];
          out.error = out.row.value("error", json()).is_string() ? out.row["error"].get<std::string>() : "";
          out.seconds = std::chrono::duration<double>(Clock::now() - start).count();
          return out;
        }
      } catch (const std::exception&) {
        // not reusable: run again
      }
    }

    fs::create_directories(dir);
    {
      json meta = {{"status", "running"}};
      finishMeta(meta);
      meta["input_hash"] = nullptr;  // a half-written folder must never look complete
      writeJsonAtomically(case_json, meta);
    }
    saveProject(project, (dir / "project.json").string());
    project_written = true;
    ShellProblem problem = buildShellProblem(project);
    SelfSupportingResult r;
    if (problem.method == CompressionMethod::Ipopt) {
      std::lock_guard<std::mutex> lock(ipoptMutex());
      r = solveSelfSupporting(problem);
    } else {
      r = solveSelfSupporting(problem);
    }
    writeResultFolder(dir.string(), r);

    out.row["method"] = toString(r.method);
    out.row["H"] = number(r.H);
    out.row["converged"] = r.converged;
    out.row["max_height"] = number(r.max_height);
    out.row["min_dual_length"] = number(r.min_dual_length);
    out.row["equilibrium_residual"] = number(r.equilibrium_residual);
    out.row["total_load"] = number(r.total_load);
    out.row["total_reaction"] = number(r.total_reaction);
    out.row["max_axial_force"] = number(r.axial_forces.size() ? r.axial_forces.maxCoeff() : 0.0);
    out.row["error"] = r.converged ? json(nullptr) : json(r.message);
    out.status = r.converged ? CaseStatus::Converged : CaseStatus::NotConverged;
    out.error = r.converged ? "" : r.message;
  } catch (const std::exception& e) {
    out.status = CaseStatus::Failed;
    out.error = e.what();
  } catch (...) {
    out.status = CaseStatus::Failed;
    out.error = "unknown exception";
  }
  if (out.status == CaseStatus::Failed) {
    out.row["converged"] = false;
    out.row["error"] = out.error;
    // Result files left from another run (other inputs, or interrupted) do not belong to this case.
    std::error_code ec;
    for (const char* f : {"report.json", "shell.obj", "vertices.csv", "edges.csv"}) fs::remove(dir / f, ec);
    if (!project_written) fs::remove(dir / "project.json", ec);
  }
  out.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  out.row["seconds"] = out.seconds;
  try {
    fs::create_directories(dir);
    json meta = {{"status", toString(out.status)}};
    finishMeta(meta);
    meta["row"] = out.row;
    writeJsonAtomically(case_json, meta);
  } catch (const std::exception& e) {
    if (out.status != CaseStatus::Failed) {
      out.status = CaseStatus::Failed;
      out.error = std::string("cannot record the case: ") + e.what();
      out.row["converged"] = false;
      out.row["error"] = out.error;
    }
  }
  return out;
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

void writeStudySummary(const std::string& out_dir, const json& info, const std::vector<std::string>& columns,
                       const std::vector<json>& rows) {
  writeFileAtomically((fs::path(out_dir) / "summary.csv").string(), [&](std::ostream& os) {
    for (size_t k = 0; k < columns.size(); ++k) os << (k ? "," : "") << csvCell(columns[k]);
    os << "\n";
    for (const json& row : rows) {
      for (size_t k = 0; k < columns.size(); ++k)
        os << (k ? "," : "") << csvCell(row.contains(columns[k]) ? row[columns[k]] : json(nullptr));
      os << "\n";
    }
  });
  json summary = {{"study", info}, {"columns", columns}, {"cases", rows}};
  writeJsonAtomically((fs::path(out_dir) / "summary.json").string(), summary);
  std::vector<std::string> keys;
  if (info.contains("sweep_keys")) keys = info["sweep_keys"].get<std::vector<std::string>>();
  const std::string title = info.value("name", std::string());
  writeFileAtomically((fs::path(out_dir) / "summary.svg").string(),
                      [&](std::ostream& os) { os << summaryPlotSvg(keys, rows, title); });
}

StudyRunResult runStudy(const Study& study, const std::string& out_dir, const StudyOptions& options_in,
                        const StudyProgress& progress) {
  StudyOptions options = options_in;
  options.validate();
  prepareOutputFolder(out_dir);
  prepareOutputFolder((fs::path(out_dir) / "cases").string());
  const auto start = std::chrono::steady_clock::now();
  const std::vector<std::string> columns = summaryColumns(study.sweep_keys);

  std::vector<const StudyCase*> mine;
  for (const auto& c : study.cases)
    if (c.index % options.shard_count == options.shard_index) mine.push_back(&c);
  int jobs = options.jobs > 0 ? options.jobs : study.jobs.value_or(0);
  if (jobs <= 0) jobs = std::max(1u, std::thread::hardware_concurrency());
  jobs = std::max(1, std::min<int>(jobs, static_cast<int>(mine.size())));

  StudyRunResult result;
  result.total_cases = static_cast<int>(study.cases.size());
  result.outcomes.resize(mine.size());
  std::atomic<size_t> next{0};
  std::mutex report_mutex;
  int done = 0;
  auto worker = [&]() {
    while (true) {
      const size_t k = next.fetch_add(1);
      if (k >= mine.size()) return;
      CaseOutcome o = runCase(study, *mine[k], out_dir, columns, options.resume);
      std::lock_guard<std::mutex> lock(report_mutex);
      result.outcomes[k] = o;
      ++done;
      if (progress) {
        try {
          progress(o, done, static_cast<int>(mine.size()));
        } catch (...) {
        }
      }
    }
  };
  BlasThreadLimit blas_limit(jobs > 1);
  std::vector<std::thread> threads;
  for (int t = 0; t < jobs; ++t) threads.emplace_back(worker);
  for (auto& t : threads) t.join();

  std::vector<json> rows;
  for (const auto& o : result.outcomes) {
    json row = o.row;
    const StudyCase& c = study.cases[o.index];
    row["index"] = o.index;
    row["from_sweep"] = c.from_sweep;
    row["parameters"] = toPlain(c.parameters);
    rows.push_back(row);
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
  // Input hashes into the JSON rows (for merge conflict checks), read back from case.json.
  for (auto& row : rows) {
    try {
      const json meta = readJsonFile((fs::path(out_dir) / "cases" / row["case"].get<std::string>() / "case.json").string());
      row["input_hash"] = meta.value("input_hash", json());
    } catch (const std::exception&) {
      row["input_hash"] = nullptr;
    }
  }
  writeStudySummary(out_dir, studyInfo(study, options), columns, rows);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

MergeResult mergeStudies(const std::vector<std::string>& inputs, const std::string& out_dir) {
  if (inputs.empty()) throw Error("--merge needs at least one study folder");
  std::optional<json> info;
  std::optional<std::vector<std::string>> columns;
  std::map<int, std::pair<json, std::string>> rows;  // index -> (row, source dir)
  MergeResult mr;
  for (const auto& in : inputs) {
    const std::string path = (fs::path(in) / "summary.json").string();
    if (!fs::exists(path)) throw Error(in + " is not a study folder (no summary.json): run formfind study into it first");
    const json s = readJsonFile(path);
    if (!s.contains("study") || !s.contains("columns") || !s.contains("cases") || !s["cases"].is_array())
      throw Error(path + " is not a study summary (needs study, columns, cases)");
    json this_info = s["study"];
    this_info.erase("shard");
    const auto cols = s["columns"].get<std::vector<std::string>>();
    if (!info) {
      info = this_info;
      columns = cols;
    } else {
      if (cols != *columns || this_info.value("base", "") != info->value("base", "") ||
          this_info.value("total_cases", json()) != info->value("total_cases", json()) ||
          this_info.value("sweep_keys", json()) != info->value("sweep_keys", json()))
        throw Error(in + " holds a different study than " + inputs.front() + " (base, columns or case count differ)");
    }
    for (const json& row : s["cases"]) {
      if (!row.contains("index") || !row["index"].is_number_integer() || !row.contains("case") ||
          row["index"].get<long long>() < 0 || row["index"].get<long long>() > std::numeric_limits<int>::max())
        throw Error(path + ": a case row without a valid index (0 or more) or name");
      const int idx = row["index"].get<int>();
      auto it = rows.find(idx);
      if (it != rows.end()) {
        const json& prev = it->second.first;
        if (prev["case"] != row["case"] || prev.value("input_hash", json()) != row.value("input_hash", json()) ||
            !sameRow(prev, row))
          throw Error("case \"" + row["case"].get<std::string>() + "\" (#" + std::to_string(idx) + ") differs between " +
                      it->second.second + " and " + in + "; merge folders of one study run on the same inputs");
        ++mr.duplicates;
        continue;
      }
      rows[idx] = {row, in};
    }
  }
  prepareOutputFolder(out_dir);
  prepareOutputFolder((fs::path(out_dir) / "cases").string());
  std::vector<json> merged_rows;
  for (const auto& [idx, entry] : rows) {
    const auto& [row, src] = entry;
    const std::string name = row["case"].get<std::string>();
    const fs::path from = fs::path(src) / "cases" / name;
    const fs::path to = fs::path(out_dir) / "cases" / name;
    if (fs::exists(from) && !(fs::exists(to) && fs::equivalent(from, to))) {
      fs::create_directories(to);
      // case.json last, so an interrupted merge never leaves a folder that looks complete.
      std::vector<fs::path> files;
      for (const auto& e : fs::directory_iterator(from))
        if (e.is_regular_file() && e.path().filename() != "case.json" &&
            e.path().filename().string().find(".tmp-") == std::string::npos)
          files.push_back(e.path());
      for (const auto& f : files) copyFileAtomically(f, to / f.filename());
      if (fs::exists(from / "case.json")) copyFileAtomically(from / "case.json", to / "case.json");
    }
    merged_rows.push_back(row);
  }
  mr.cases = static_cast<int>(merged_rows.size());
  mr.total_cases = info->value("total_cases", 0);
  for (int k = 0; k < mr.total_cases; ++k)
    if (!rows.count(k)) mr.missing.push_back("#" + std::to_string(k));
  json out_info = *info;
  out_info["shard"] = "merged";
  writeStudySummary(out_dir, out_info, *columns, merged_rows);
  return mr;
}

}  // namespace ff
