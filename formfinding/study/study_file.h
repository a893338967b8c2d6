#pragma once
// The study file (study.h): parsing it into cases, and the merged project of a case.
//
// Study file (JSON, key order kept):
//   {
//     "name": "dome-rise", "description": "...",          optional strings
//     "base": "../dome/project.json",                     the base project (relative to the study file)
//     "overrides": {project keys},                        optional, applied to every case first
//     "cases": [{"name": "heavy", "overrides": {...}}],   explicit cases, each applied to the base alone
//     "sweep": {"rise": [1, 2, 3], "loads.uniform": [1, 2]},   cartesian product
//     "jobs": 4,                                          optional default for --jobs
//     "command": "solve"                                  optional: "solve" (default) or "fit": each
//                                                          case is fitted to its project's "target"
//                                                          (formfind fit, io/fit_project.h)
//   }
// Overrides use project.h's applyOverrides (RFC 7386 merge patch; setting loads.uniform/image/csv
// replaces the other load sources). A sweep key is a project key or a dotted path into nested
// objects: "loads.uniform": 2 is the override {"loads": {"uniform": 2}}. Relative paths inside
// overrides are resolved against the BASE PROJECT's folder (they are merged into its JSON). A swept
// value replaces the whole value at its key (an object is not merged into the base's), so
// "supports": [{"corners": true}, {"segments": [0, 2]}] sweeps two support sets and
// "free_edges.sag": [0.08, 0.15] two sags.
// Cases: the explicit ones in file order, then the sweep's in odometer order (first key slowest,
// last fastest), indexed 0..n-1. A sweep case is named "key-value_key-value" (e.g.
// "rise-1.5_loads.uniform-2"), every character outside [A-Za-z0-9.+-] replaced by '-'. Case
// names must be unique, non-empty, folder-safe ([A-Za-z0-9._+-], not starting with '.').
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

enum class StudyCommand { Solve, Fit };
const char* toString(StudyCommand c);

struct Study {
  std::string path;           // the study file (empty when parsed from memory)
  std::string name, description;
  std::string base_path;      // resolved base project path
  nlohmann::ordered_json common_overrides = nlohmann::ordered_json::object();
  std::vector<std::string> sweep_keys;  // in file order
  std::vector<StudyCase> cases;         // explicit, then sweep
  std::optional<int> jobs;
  StudyCommand command = StudyCommand::Solve;
};

// Parses a study; relative "base" is resolved against base_dir. Throws ff::Error naming the key
// (unknown keys, wrong types, empty sweep lists, duplicate or unsafe names, no cases at all).
Study parseStudy(const nlohmann::ordered_json& json, const std::string& base_dir);
// readJsonFile + parseStudy; errors name the file ("PATH: ...").
Study loadStudy(const std::string& path);

// The merged project JSON of a case (base + common overrides + case overrides), not validated.
// Throws ff::Error when the base project cannot be read or is not an object.
nlohmann::json caseProjectJson(const Study& study, const StudyCase& c);
// Sets the value at a dotted path ("loads.uniform") in an object, creating nested objects.
void setDotted(nlohmann::ordered_json& object, const std::string& dotted, const nlohmann::ordered_json& value);
// The value at a dotted path, or nullopt.
std::optional<nlohmann::json> getDotted(const nlohmann::json& object, const std::string& dotted);
// Folder-safe name part: characters outside [A-Za-z0-9.+-] become '-'.
std::string sanitizeName(const std::string& text);

// The same JSON with objects in nlohmann::json's (sorted) key order.
nlohmann::json plainJson(const nlohmann::ordered_json& ordered);

}  // namespace ff
