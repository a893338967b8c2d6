#include "formfinding/io/packing_spec.h"

#include <cmath>
#include <string>

#include "formfinding/base/error.h"

namespace ff {

namespace {

using json = nlohmann::json;

std::string choice(const json& j, const char* key, std::initializer_list<const char*> allowed) {
  const json& v = j.at(key);
  std::string list;
  for (const char* a : allowed) list += std::string(list.empty() ? "" : " | ") + "\"" + a + "\"";
  if (!v.is_string()) throw Error(std::string("packing.") + key + " must be a string: " + list);
  const std::string s = v.get<std::string>();
  for (const char* a : allowed)
    if (s == a) return s;
  throw Error(std::string("packing.") + key + " must be " + list + ", not \"" + s + "\"");
}

int positiveInt(const json& j, const char* key) {
  const json& v = j.at(key);
  if (!v.is_number_integer() || v.get<long long>() <= 0 || v.get<long long>() > 1000000)
    throw Error(std::string("packing.") + key + " must be a positive integer (at most 1000000), not " + v.dump());
  return static_cast<int>(v.get<long long>());
}

double number(const json& j, const char* key, bool allow_zero) {
  const json& v = j.at(key);
  if (!v.is_number()) throw Error(std::string("packing.") + key + " must be a number, not " + v.dump());
  const double d = v.get<double>();
  if (!std::isfinite(d) || d < 0 || (!allow_zero && d == 0))
    throw Error(std::string("packing.") + key + " must be a finite number " + (allow_zero ? ">= 0" : "> 0") +
                ", not " + v.dump());
  return d;
}

}  // namespace

PackingSpec parsePackingSection(const json& j) {
  PackingSpec spec;
  if (j.is_null()) return spec;
  if (!j.is_object()) throw Error("packing must be an object, e.g. {\"method\": \"degoes\", \"iterations\": 20}");
  static const char* const known[] = {"method",    "weighting",   "weight_update", "solver", "iterations",
                                      "tolerance", "max_seconds", "reequilibrate", "rounds",
                                      "reequilibrate_method"};
  for (auto it = j.begin(); it != j.end(); ++it) {
    bool ok = false;
    for (const char* k : known) ok = ok || it.key() == k;
    if (!ok) {
      std::string list;
      for (const char* k : known) list += std::string(list.empty() ? "" : ", ") + k;
      throw Error("unknown key \"packing." + it.key() + "\"; known keys: " + list);
    }
  }
  PackingOptions& o = spec.options;
  if (j.contains("method"))
    o.method = choice(j, "method", {"degoes", "schiftner"}) == "degoes" ? PackingMethod::DeGoes : PackingMethod::Schiftner;
  if (j.contains("weighting")) {
    const std::string w = choice(j, "weighting", {"fixed", "uniform", "current"});
    o.weighting = w == "fixed" ? TriangleWeighting::Fixed : w == "uniform" ? TriangleWeighting::Uniform
                                                                           : TriangleWeighting::CurrentArea;
  }
  if (j.contains("solver"))
    o.inner_solver = choice(j, "solver", {"gauss-newton", "lbfgs"}) == "lbfgs" ? InnerSolver::Lbfgs : InnerSolver::GaussNewton;
  if (j.contains("weight_update") && choice(j, "weight_update", {"every", "alternate"}) == "alternate") {
    o.weight_update = WeightUpdate::Alternate;
    o.inner_solver = InnerSolver::Lbfgs;  // the paper's alternation is an L-BFGS scheme (as formfind pack)
  }
  if (j.contains("iterations")) o.max_outer_iterations = positiveInt(j, "iterations");
  if (j.contains("tolerance")) o.tolerance = number(j, "tolerance", false);
  if (j.contains("max_seconds")) o.max_seconds = number(j, "max_seconds", true);
  if (j.contains("reequilibrate")) {
    if (!j["reequilibrate"].is_boolean())
      throw Error("packing.reequilibrate must be true or false, not " + j["reequilibrate"].dump());
    spec.reequilibrate = j["reequilibrate"].get<bool>();
  }
  if (j.contains("rounds")) spec.rounds = positiveInt(j, "rounds");
  if (j.contains("reequilibrate_method"))
    spec.reequilibrate_method = choice(j, "reequilibrate_method", {"equilibrium-weights", "capacity"});
  o.validate();
  return spec;
}

PackingOptions parsePackingSpec(const json& j) { return parsePackingSection(j).options; }

}  // namespace ff
