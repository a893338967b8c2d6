#pragma once
// The optional "packing" section of a project file (issue 4): sphere packing of the solved shell
// after `formfind solve`, and the packing / re-equilibrium alternation of `formfind pack --project`.
//
//   "packing": {
//     "method": "degoes" | "schiftner",              default "degoes"
//     "weighting": "fixed" | "uniform" | "current",  default "fixed" (degoes only)
//     "weight_update": "every" | "alternate",        default "every" ("alternate" implies lbfgs)
//     "solver": "gauss-newton" | "lbfgs",            default "gauss-newton"
//     "iterations": N,                               outer iterations, integer > 0, default 30
//     "tolerance": T,                                target tangency_max, number > 0, default 1e-8
//     "max_seconds": S,                              wall-clock limit per packing, >= 0 (0: none)
//     "reequilibrate": false,                        re-solve the shell on the packed plan, alternating
//     "rounds": 20,                                  packing / re-solve rounds, integer > 0 (stops when met)
//     "reequilibrate_method": "capacity"             or "equilibrium-weights" (reequilibrate.h)
//   }
// Supports are not set here: a solved shell's boundary supports slide along the boundary
// (BoundaryMode::Slide) and its interior supports (pillars) become fixed_vertices (reequilibrate.h).
//
// Failure behaviour: ff::Error with one line naming the key: unknown keys
// ("unknown key \"packing.iteratons\"; known keys: ..."), wrong types ("packing.iterations must be a
// positive integer"), bad values ("packing.method must be \"degoes\" or \"schiftner\", not ...").
#include <string>

#include <nlohmann/json.hpp>

#include "formfinding/packing/sphere_packing.h"

namespace ff {

struct PackingSpec {
  PackingOptions options;      // method, weighting, weight update, solver, iterations, tolerance
  bool reequilibrate = false;  // "reequilibrate"
  int rounds = 20;             // "rounds": packing / re-solve alternations (stops early when met)
  std::string reequilibrate_method = "capacity";  // or "equilibrium-weights" (reequilibrate.h)
};

// Parses a "packing" section (an object; null or {} gives the defaults). Throws ff::Error as above.
PackingSpec parsePackingSection(const nlohmann::json& json);
// The packing options of a section alone (parsePackingSection(json).options).
PackingOptions parsePackingSpec(const nlohmann::json& json);

}  // namespace ff
