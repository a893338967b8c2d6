#include "formfinding/study/study_file.h"

#include <filesystem>
#include <set>

#include "formfinding/base/error.h"
#include "formfinding/base/format_number.h"
#include "formfinding/base/json_file.h"
#include "formfinding/io/project.h"

namespace ff {

namespace fs = std::filesystem;
using json = nlohmann::json;
using ojson = nlohmann::ordered_json;

namespace {

bool folderSafe(const std::string& name) {
  if (name.empty() || name[0] == '.') return false;
  for (char ch : name)
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '.' || ch == '_' || ch == '+' || ch == '-')) return false;
  return true;
}

// A swept value as it appears in a case name.
std::string valueText(const ojson& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_float()) return formatNumber(v.get<double>(), 15);
  return v.dump();
}

// Adds cases in index order, refusing unsafe and repeated names.
class CaseList {
 public:
  explicit CaseList(std::vector<StudyCase>& cases) : cases_(cases) {}
  void add(StudyCase c) {
    if (!folderSafe(c.name))
      throw Error("case name \"" + c.name + "\" is not folder-safe: use letters, digits, '.', '_', '+', '-', not starting with '.'");
    if (!names_.insert(c.name).second)
      throw Error("two cases are named \"" + c.name + "\"; case names must be unique (they name the result folders)");
    c.index = static_cast<int>(cases_.size());
    cases_.push_back(std::move(c));
  }

 private:
  std::vector<StudyCase>& cases_;
  std::set<std::string> names_;
};

// name, description, base, overrides, jobs.
void parseStudyHeader(const ojson& j, const std::string& base_dir, Study& s) {
  auto str = [&](const char* key) -> std::string {
    if (!j[key].is_string()) throw Error(std::string(key) + " must be a string");
    return j[key].get<std::string>();
  };
  if (j.contains("name")) s.name = str("name");
  if (j.contains("description")) s.description = str("description");
  if (!j.contains("base")) throw Error("the study has no \"base\": give the path of the base project file");
  fs::path b(str("base"));
  if (b.empty()) throw Error("base is an empty path");
  if (b.is_relative()) b = fs::path(base_dir.empty() ? "." : base_dir) / b;
  s.base_path = fs::absolute(b).lexically_normal().string();
  if (j.contains("overrides")) {
    if (!j["overrides"].is_object()) throw Error("overrides must be an object of project keys");
    s.common_overrides = j["overrides"];
  }
  if (j.contains("jobs")) {
    if (!j["jobs"].is_number_integer() || j["jobs"].get<long long>() < 1 || j["jobs"].get<long long>() > 4096)
      throw Error("jobs must be a positive integer (at most 4096)");
    s.jobs = j["jobs"].get<int>();
  }
  if (j.contains("command")) {
    const ojson& c = j["command"];
    if (c == "solve")
      s.command = StudyCommand::Solve;
    else if (c == "fit")
      s.command = StudyCommand::Fit;
    else
      throw Error("command must be \"solve\" or \"fit\", not " + c.dump());
  }
}

void parseExplicitCases(const ojson& cases, CaseList& list) {
  if (!cases.is_array()) throw Error("cases must be an array of {\"name\": ..., \"overrides\": {...}}");
  for (size_t k = 0; k < cases.size(); ++k) {
    const ojson& e = cases[k];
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
    list.add(std::move(c));
  }
}

// The cartesian product in odometer order (the last key fastest).
void parseSweep(const ojson& sw, Study& s, CaseList& list) {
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
    list.add(std::move(c));
    // Advance the odometer; done when the first key wraps around.
    size_t k = lists.size();
    while (k > 0 && ++at[k - 1] == lists[k - 1]->size()) at[--k] = 0;
    if (k == 0) return;
  }
}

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

const char* toString(StudyCommand c) { return c == StudyCommand::Fit ? "fit" : "solve"; }

json plainJson(const ojson& ordered) { return json::parse(ordered.dump()); }

Study parseStudy(const ojson& j, const std::string& base_dir) {
  if (!j.is_object()) throw Error("a study must be a JSON object with \"base\" and \"cases\" and/or \"sweep\"");
  static const std::set<std::string> known = {"name",  "description", "base", "overrides",
                                              "cases", "sweep",       "jobs", "command"};
  for (auto it = j.begin(); it != j.end(); ++it)
    if (!known.count(it.key()))
      throw Error("unknown key \"" + it.key() + "\" in the study; known keys: name, description, base, overrides, cases, "
                  "sweep, jobs, command");
  Study s;
  parseStudyHeader(j, base_dir, s);
  CaseList list(s.cases);
  if (j.contains("cases")) parseExplicitCases(j["cases"], list);
  if (j.contains("sweep")) parseSweep(j["sweep"], s, list);
  if (s.cases.empty()) throw Error("the study has no cases: give \"cases\" and/or \"sweep\"");
  return s;
}

Study loadStudy(const std::string& path) {
  const ojson j = readOrderedJsonFile(path, "study");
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
  applyOverrides(merged, plainJson(study.common_overrides));
  applyOverrides(merged, plainJson(c.overrides));
  // A swept value is the whole value at its key: an object is not merged into the base's (sweeping
  // "supports" over {"corners": true} and {"segments": [0, 2]} gives exactly those two).
  for (auto it = c.parameters.begin(); it != c.parameters.end(); ++it) {
    if (it.value().is_null()) continue;  // the merge patch removed the key
    std::string pointer;
    for (size_t start = 0;;) {
      const size_t dot = it.key().find('.', start);
      std::string part = it.key().substr(start, dot == std::string::npos ? std::string::npos : dot - start);
      for (size_t k = 0; (k = part.find_first_of("~/", k)) != std::string::npos; k += 2)
        part.replace(k, 1, part[k] == '~' ? "~0" : "~1");
      pointer += "/" + part;
      if (dot == std::string::npos) break;
      start = dot + 1;
    }
    merged[json::json_pointer(pointer)] = plainJson(it.value());
  }
  return merged;
}

}  // namespace ff
