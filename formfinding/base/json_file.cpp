#include "formfinding/base/json_file.h"

#include <filesystem>
#include <fstream>
#include <iterator>

#include "formfinding/base/atomic_file.h"
#include "formfinding/base/error.h"

namespace ff {

namespace {

std::string readText(const std::string& path, const std::string& what) {
  const std::string where = "cannot open " + (what.empty() ? std::string() : what + " ") + path + ": ";
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw Error(where + "no such file");
  if (std::filesystem::is_directory(path, ec)) throw Error(where + "it is a folder, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(where + "not readable");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw Error(where + "not readable");
  return text;
}

template <typename Json>
Json parseFile(const std::string& path, const std::string& what) {
  const std::string text = readText(path, what);
  try {
    return Json::parse(text);
  } catch (const typename Json::exception& e) {  // parse_error, or out_of_range for 1e999
    throw Error(path + " is not valid JSON: " + jsonErrorText(e.what()));
  }
}

}  // namespace

std::string jsonErrorText(const std::string& what) {
  const auto pos = what.find("] ");
  return pos != std::string::npos && what.rfind("[json.exception", 0) == 0 ? what.substr(pos + 2) : what;
}

nlohmann::json readJsonFile(const std::string& path, const std::string& what) {
  return parseFile<nlohmann::json>(path, what);
}

nlohmann::ordered_json readOrderedJsonFile(const std::string& path, const std::string& what) {
  return parseFile<nlohmann::ordered_json>(path, what);
}

void writeJsonFile(const std::string& path, const nlohmann::json& json) {
  writeFileAtomically(path, [&](std::ostream& os) { os << json.dump(2) << "\n"; });
}

}  // namespace ff
