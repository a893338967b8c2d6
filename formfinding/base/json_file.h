#pragma once
// Reading a JSON file (project files, outlines, studies, case records, study summaries) with
// one-line errors, and writing one atomically. `what` names the kind of file in the messages ("project", "study"; may be
// empty). Throws ff::Error:
//   "cannot open <what> PATH: no such file"
//   "cannot open <what> PATH: it is a folder, not a file"
//   "cannot open <what> PATH: not readable"
//   "PATH is not valid JSON: parse error at line L, column C: ..."  (nlohmann's message without its
//                                                                   "[json.exception...]" tag; also
//                                                                   for a number like 1e999)
#include <string>

#include <nlohmann/json.hpp>

namespace ff {

nlohmann::json readJsonFile(const std::string& path, const std::string& what = "");
// The same, keeping the key order of objects.
nlohmann::ordered_json readOrderedJsonFile(const std::string& path, const std::string& what = "");

// Writes json.dump(2) and a newline to `path` through writeFileAtomically (atomic_file.h); throws
// its ff::Error.
void writeJsonFile(const std::string& path, const nlohmann::json& json);

// nlohmann's exception message without its leading "[json.exception.<kind>.<id>] " tag.
std::string jsonErrorText(const std::string& what);

}  // namespace ff
