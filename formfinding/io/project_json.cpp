#include "formfinding/io/project_json.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include "formfinding/base/error.h"
#include "formfinding/base/format_number.h"

namespace ff::project_json {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string join(std::initializer_list<const char*> keys) {
  std::string s;
  for (const char* k : keys) s += (s.empty() ? "" : ", ") + std::string(k);
  return s;
}

std::string child(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }

}  // namespace

void checkKeys(const json& j, const std::string& path, std::initializer_list<const char*> known) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    const bool ok = std::any_of(known.begin(), known.end(), [&](const char* k) { return it.key() == k; });
    if (!ok)
      throw Error("unknown key \"" + child(path, it.key()) + "\"; known keys" + (path.empty() ? "" : " of " + path) +
                  ": " + join(known));
  }
}

double number(const json& j, const std::string& path) {
  if (!j.is_number()) throw Error(path + " must be a number");
  const double v = j.get<double>();
  if (!std::isfinite(v)) throw Error(path + " must be a finite number");
  return v;
}

double nonNegative(const json& j, const std::string& path) {
  const double v = number(j, path);
  if (v < 0) throw Error(path + " = " + formatNumber(v) + " must be >= 0");
  return v;
}

double positive(const json& j, const std::string& path) {
  const double v = number(j, path);
  if (!(v > 0)) throw Error(path + " = " + formatNumber(v) + " must be > 0");
  return v;
}

int vertexId(const json& j, const std::string& path) {
  if (!j.is_number_integer()) throw Error(path + " must be an integer vertex id (0-based)");
  const long long v = j.get<long long>();
  if (v < 0 || v > std::numeric_limits<int>::max()) throw Error(path + " = " + std::to_string(v) + " is not a vertex id (0-based)");
  return static_cast<int>(v);
}

std::string string(const json& j, const std::string& path) {
  if (!j.is_string()) throw Error(path + " must be a string");
  return j.get<std::string>();
}

bool boolean(const json& j, const std::string& path) {
  if (!j.is_boolean()) throw Error(path + " must be true or false");
  return j.get<bool>();
}

std::string resolve(const std::string& p, const std::string& base_dir, const std::string& path) {
  if (p.empty()) throw Error(path + " is an empty path");
  fs::path file(p);
  if (file.is_relative()) file = fs::path(base_dir.empty() ? "." : base_dir) / file;
  return fs::absolute(file).lexically_normal().string();
}

std::string relativeTo(const std::string& p, const std::string& base_dir) {
  const fs::path abs = fs::absolute(p).lexically_normal();
  const fs::path base = fs::absolute(base_dir.empty() ? "." : base_dir).lexically_normal();
  const fs::path rel = abs.lexically_relative(base);
  return rel.empty() ? abs.string() : rel.generic_string();
}

}  // namespace ff::project_json
