#include "formfinding/study/study_merge.h"

#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <utility>

#include <nlohmann/json.hpp>

#include "formfinding/base/atomic_file.h"
#include "formfinding/base/error.h"
#include "formfinding/base/json_file.h"
#include "formfinding/study/study_summary.h"

namespace ff {

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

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

// The shards read so far: one study (info and columns), rows by case index.
struct Merge {
  std::optional<json> info;
  std::optional<std::vector<std::string>> columns;
  std::map<int, std::pair<json, std::string>> rows;  // index -> (row, source dir)
  int duplicates = 0;
};

// Reads one shard's summary.json into the merge.
void addShard(const std::string& in, const std::string& first_input, Merge& m) {
  const std::string path = (fs::path(in) / "summary.json").string();
  if (!fs::exists(path)) throw Error(in + " is not a study folder (no summary.json): run formfind study into it first");
  const json s = readJsonFile(path);
  if (!s.contains("study") || !s.contains("columns") || !s.contains("cases") || !s["cases"].is_array())
    throw Error(path + " is not a study summary (needs study, columns, cases)");
  json this_info = s["study"];
  this_info.erase("shard");
  const auto cols = s["columns"].get<std::vector<std::string>>();
  if (!m.info) {
    m.info = this_info;
    m.columns = cols;
  } else if (cols != *m.columns || this_info.value("base", "") != m.info->value("base", "") ||
             this_info.value("total_cases", json()) != m.info->value("total_cases", json()) ||
             this_info.value("sweep_keys", json()) != m.info->value("sweep_keys", json())) {
    throw Error(in + " holds a different study than " + first_input + " (base, columns or case count differ)");
  }
  for (const json& row : s["cases"]) {
    if (!row.contains("index") || !row["index"].is_number_integer() || !row.contains("case") ||
        row["index"].get<long long>() < 0 || row["index"].get<long long>() > std::numeric_limits<int>::max())
      throw Error(path + ": a case row without a valid index (0 or more) or name");
    const int idx = row["index"].get<int>();
    auto it = m.rows.find(idx);
    if (it == m.rows.end()) {
      m.rows[idx] = {row, in};
      continue;
    }
    const json& prev = it->second.first;
    if (prev["case"] != row["case"] || prev.value("input_hash", json()) != row.value("input_hash", json()) ||
        !sameRow(prev, row))
      throw Error("case \"" + row["case"].get<std::string>() + "\" (#" + std::to_string(idx) + ") differs between " +
                  it->second.second + " and " + in + "; merge folders of one study run on the same inputs");
    ++m.duplicates;
  }
}

// Copies a case folder, case.json last, so an interrupted merge never leaves a folder that looks
// complete; nothing when the source is missing or is the target itself.
void copyCaseFolder(const fs::path& from, const fs::path& to) {
  if (!fs::exists(from) || (fs::exists(to) && fs::equivalent(from, to))) return;
  fs::create_directories(to);
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(from))
    if (e.is_regular_file() && e.path().filename() != "case.json" &&
        e.path().filename().string().find(".tmp-") == std::string::npos)
      files.push_back(e.path());
  for (const auto& f : files) copyFileAtomically(f, to / f.filename());
  if (fs::exists(from / "case.json")) copyFileAtomically(from / "case.json", to / "case.json");
}

}  // namespace

MergeResult mergeStudies(const std::vector<std::string>& inputs, const std::string& out_dir) {
  if (inputs.empty()) throw Error("--merge needs at least one study folder");
  Merge m;
  for (const auto& in : inputs) addShard(in, inputs.front(), m);
  prepareOutputFolder(out_dir);
  prepareOutputFolder((fs::path(out_dir) / "cases").string());
  std::vector<json> merged_rows;
  for (const auto& [idx, entry] : m.rows) {
    const auto& [row, src] = entry;
    const std::string name = row["case"].get<std::string>();
    copyCaseFolder(fs::path(src) / "cases" / name, fs::path(out_dir) / "cases" / name);
    merged_rows.push_back(row);
  }
  MergeResult mr;
  mr.duplicates = m.duplicates;
  mr.cases = static_cast<int>(merged_rows.size());
  mr.total_cases = m.info->value("total_cases", 0);
  for (int k = 0; k < mr.total_cases; ++k)
    if (!m.rows.count(k)) mr.missing.push_back("#" + std::to_string(k));
  json out_info = *m.info;
  out_info["shard"] = "merged";
  writeStudySummary(out_dir, out_info, *m.columns, merged_rows);
  return mr;
}

}  // namespace ff
