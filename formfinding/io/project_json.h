#pragma once
// The project reader's rules for JSON values (project.h, and the "target" and "fit" sections of
// fit_target.h): each check throws ff::Error with one line naming the value's key path ("loads.uniform",
// "target.mesh") and what it must be. Paths: resolve makes a project's (relative) file path absolute
// against the project's folder; relativeTo writes it back relative to a folder (absolute when that
// is impossible).
#include <initializer_list>
#include <string>

#include <nlohmann/json.hpp>

namespace ff::project_json {

// Every key of object j is one of `known` (path: j's own key path, "" for the top level).
void checkKeys(const nlohmann::json& j, const std::string& path, std::initializer_list<const char*> known);
std::string string(const nlohmann::json& j, const std::string& path);
double number(const nlohmann::json& j, const std::string& path);        // finite
double nonNegative(const nlohmann::json& j, const std::string& path);   // finite, >= 0
double positive(const nlohmann::json& j, const std::string& path);      // finite, > 0
int vertexId(const nlohmann::json& j, const std::string& path);         // integer in [0, INT_MAX]
bool boolean(const nlohmann::json& j, const std::string& path);
std::string resolve(const std::string& p, const std::string& base_dir, const std::string& path);
std::string relativeTo(const std::string& p, const std::string& base_dir);

}  // namespace ff::project_json
