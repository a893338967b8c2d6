#pragma once
// Packing options on the command line (formfind pack, formfind wellcenter): a flag given is
// recorded under its name in packing_spec.h, and the command turns the collected object into
// PackingOptions with ff::parsePackingOptions, the translation the project file and Python use.
#include <CLI/CLI.hpp>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

namespace ff::cli {

// Adds `flag` to `sub`; a given value v (a T as CLI11 parsed and checked it) sets (*options)[key] = v.
template <class T>
CLI::Option* addPackingFlag(CLI::App& sub, const std::shared_ptr<nlohmann::json>& options, const std::string& flag,
                            const char* key, const std::string& help) {
  return sub.add_option_function<T>(flag, [options, key](const T& v) { (*options)[key] = v; }, help);
}

}  // namespace ff::cli
