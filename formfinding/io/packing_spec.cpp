#include "formfinding/io/packing_spec.h"

#include <climits>
#include <cmath>
#include <initializer_list>
#include <string>

#include "formfinding/base/error.h"

namespace ff {

namespace {

using json = nlohmann::json;

// The value of j[key], one of `allowed` by its toString() name.
template <class Enum>
Enum choice(const json& j, const char* key, std::initializer_list<Enum> allowed) {
  const json& v = j.at(key);
  std::string list;
  for (Enum a : allowed) list += std::string(list.empty() ? "" : " | ") + "\"" + toString(a) + "\"";
  if (!v.is_string()) throw Error(std::string("packing.") + key + " must be a string: " + list);
  const std::string s = v.get<std::string>();
  for (Enum a : allowed)
    if (s == toString(a)) return a;
  throw Error(std::string("packing.") + key + " must be " + list + ", not \"" + s + "\"");
}

// A JSON integer in [lo, hi] (hi >= 0), checked before it is converted.
bool integerIn(const json& v, long long lo, long long hi, long long& out) {
  if (v.is_number_unsigned()) {
    const unsigned long long u = v.get<unsigned long long>();
    if (u > static_cast<unsigned long long>(hi)) return false;
    out = static_cast<long long>(u);
    return out >= lo;
  }
  if (!v.is_number_integer()) return false;
  out = v.get<long long>();
  return out >= lo && out <= hi;
}

int positiveInt(const json& j, const char* key) {
  const json& v = j.at(key);
  long long n = 0;
  if (!integerIn(v, 1, 1000000, n))
    throw Error(std::string("packing.") + key + " must be a positive integer (at most 1000000), not " + v.dump());
  return static_cast<int>(n);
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

std::vector<int> vertexIds(const json& j, const char* key) {
  const json& v = j.at(key);
  if (!v.is_array()) throw Error(std::string("packing.") + key + " must be a list of vertex ids, not " + v.dump());
  std::vector<int> ids;
  for (const json& e : v) {
    long long id = 0;
    if (!integerIn(e, INT_MIN, INT_MAX, id))
      throw Error(std::string("packing.") + key + " must hold integer vertex ids, not " + e.dump());
    ids.push_back(static_cast<int>(id));
  }
  return ids;
}

void rejectUnknownKeys(const json& j, const std::vector<std::string>& known) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    bool ok = false;
    for (const std::string& k : known) ok = ok || it.key() == k;
    if (!ok) {
      std::string list;
      for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
      throw Error("unknown key \"packing." + it.key() + "\"; known keys: " + list);
    }
  }
}

// Sets the options named in j (keys already checked), in the order of packingOptionKeys().
void applyOptions(const json& j, PackingOptions& o) {
  if (j.contains("method")) o.method = choice(j, "method", {PackingMethod::DeGoes, PackingMethod::Schiftner});
  if (j.contains("weighting"))
    o.weighting = choice(j, "weighting",
                         {TriangleWeighting::Fixed, TriangleWeighting::Uniform, TriangleWeighting::CurrentArea});
  if (j.contains("solver")) o.inner_solver = choice(j, "solver", {InnerSolver::GaussNewton, InnerSolver::Lbfgs});
  if (j.contains("weight_update") &&
      choice(j, "weight_update", {WeightUpdate::EveryEvaluation, WeightUpdate::Alternate}) == WeightUpdate::Alternate) {
    o.weight_update = WeightUpdate::Alternate;
    o.inner_solver = InnerSolver::Lbfgs;  // the paper's alternation is an L-BFGS scheme
  }
  if (j.contains("iterations")) o.max_outer_iterations = positiveInt(j, "iterations");
  if (j.contains("inner_iterations")) o.max_inner_iterations = positiveInt(j, "inner_iterations");
  if (j.contains("tolerance")) o.tolerance = number(j, "tolerance", false);
  if (j.contains("max_seconds")) o.max_seconds = number(j, "max_seconds", true);
  if (j.contains("sliver_angle_deg")) o.sliver_angle_deg = number(j, "sliver_angle_deg", true);
  if (j.contains("boundary"))
    o.boundary = choice(j, "boundary", {BoundaryMode::Slide, BoundaryMode::Fixed, BoundaryMode::Free});
  if (j.contains("pins")) o.fixed_vertices = vertexIds(j, "pins");
}

}  // namespace

const std::vector<std::string>& packingOptionKeys() {
  static const std::vector<std::string> keys = {"method",           "weighting",  "solver",    "weight_update",
                                                "iterations",       "inner_iterations", "tolerance", "max_seconds",
                                                "sliver_angle_deg", "boundary",   "pins"};
  return keys;
}

PackingOptions parsePackingOptions(const json& j, const PackingOptions& base) {
  PackingOptions o = base;
  if (j.is_null()) return o;
  if (!j.is_object())
    throw Error("packing options must be an object of option keys, e.g. {\"method\": \"degoes\", \"iterations\": 20}");
  rejectUnknownKeys(j, packingOptionKeys());
  applyOptions(j, o);
  o.validate();
  return o;
}

PackingSpec parsePackingSection(const json& j) {
  PackingSpec spec;
  if (j.is_null()) return spec;
  if (!j.is_object()) throw Error("packing must be an object, e.g. {\"method\": \"degoes\", \"iterations\": 20}");
  static const std::vector<std::string> known = {"method",    "weighting",   "weight_update", "solver", "iterations",
                                                 "tolerance", "max_seconds", "reequilibrate", "rounds",
                                                 "reequilibrate_method"};
  rejectUnknownKeys(j, known);
  applyOptions(j, spec.options);
  if (j.contains("reequilibrate")) {
    if (!j["reequilibrate"].is_boolean())
      throw Error("packing.reequilibrate must be true or false, not " + j["reequilibrate"].dump());
    spec.reequilibrate = j["reequilibrate"].get<bool>();
  }
  if (j.contains("rounds")) spec.rounds = positiveInt(j, "rounds");
  if (j.contains("reequilibrate_method"))
    spec.reequilibrate_method = choice(j, "reequilibrate_method",
                                       {ReequilibrateMethod::EquilibriumWeights, ReequilibrateMethod::Capacity});
  spec.options.validate();
  return spec;
}

PackingOptions parsePackingSpec(const json& j) { return parsePackingSection(j).options; }

}  // namespace ff
