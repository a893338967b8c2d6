#pragma once
// Python objects <-> nlohmann JSON for the module's bindings, through Python's json module (so
// anything json.dumps accepts converts, with its error otherwise). toOrderedJson keeps a dict's key
// order (a study's sweep order).
#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>

namespace ffpy {

inline nlohmann::json toJson(const pybind11::handle& obj) {
  const pybind11::module_ json = pybind11::module_::import("json");
  return nlohmann::json::parse(json.attr("dumps")(obj).cast<std::string>());
}

inline nlohmann::ordered_json toOrderedJson(const pybind11::handle& obj) {
  const pybind11::module_ json = pybind11::module_::import("json");
  return nlohmann::ordered_json::parse(json.attr("dumps")(obj).cast<std::string>());
}

template <class Json>
pybind11::object toPython(const Json& j) {
  const pybind11::module_ json = pybind11::module_::import("json");
  return json.attr("loads")(j.dump());
}

}  // namespace ffpy
