#pragma once
// Packing options by name: the one translation from text for every place that reads them, the
// optional "packing" section of a project file (issue 4), formfind pack / wellcenter's options
// and Python's pack(mesh, options). The names (PackingOptions field in brackets):
//   "method":           "degoes" | "schiftner"                 [method], default "degoes"
//   "weighting":        "fixed" | "uniform" | "current"        [weighting], default "fixed" (degoes only)
//   "solver":           "gauss-newton" | "lbfgs"               [inner_solver], default "gauss-newton"
//   "weight_update":    "every" | "alternate"                  [weight_update], default "every";
//                                                              "alternate" also sets solver "lbfgs"
//   "iterations":       integer in 1..1000000                  [max_outer_iterations], default 30
//   "inner_iterations": integer in 1..1000000                  [max_inner_iterations], default 2000
//   "tolerance":        number > 0                             [tolerance], default 1e-8 (target tangency_max)
//   "max_seconds":      number >= 0                            [max_seconds], wall-clock limit (0: none)
//   "sliver_angle_deg": number in [0, 60)                      [sliver_angle_deg], default 1
//   "boundary":         "slide" | "fixed" | "free"             [boundary], default "slide"
//   "pins":             [vertex ids], integers                 [fixed_vertices] (range-checked
//                                                              against the mesh by packMesh)
// The choices are spelled as toString() spells the enums, and the reports write them so.
//
// A project file's "packing" section takes the first seven (a solved shell's supports decide the
// boundary and the pins: reequilibrate.h) and the re-equilibration keys:
//   "reequilibrate": false,                        re-solve the shell on the packed plan, alternating
//   "rounds": 20,                                  packing / re-solve rounds, integer in 1..1000000
//   "reequilibrate_method": "capacity"             or "equilibrium-weights" (reequilibrate.h)
// It packs the solved shell after `formfind solve`, and `formfind pack --project` alternates
// packing and re-equilibrium with it.
//
// Failure behaviour: ff::Error with one line naming the key: unknown keys
// ("unknown key \"packing.iteratons\"; known keys: ..."), wrong types ("packing.iterations must be a
// positive integer (at most 1000000), not 2.5"), bad values ("packing.method must be \"degoes\" |
// \"schiftner\", not ..."). Integers are range-checked as JSON numbers, before any conversion.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "formfinding/packing/sphere_packing.h"
#include "formfinding/shell/reequilibrate.h"

namespace ff {

// The option keys above, in the order they are applied.
const std::vector<std::string>& packingOptionKeys();

// The options named in `values` (an object; null changes nothing) set on top of `base`, in the
// order of packingOptionKeys(), then validated. Keys other than those throw ff::Error as above.
PackingOptions parsePackingOptions(const nlohmann::json& values, const PackingOptions& base = {});

struct PackingSpec {
  PackingOptions options;      // method, weighting, weight update, solver, iterations, tolerance, max_seconds
  bool reequilibrate = false;  // "reequilibrate"
  int rounds = 20;             // "rounds": packing / re-solve alternations (stops early when met)
  ReequilibrateMethod reequilibrate_method = ReequilibrateMethod::Capacity;  // "reequilibrate_method"
};

// Parses a "packing" section (an object; null or {} gives the defaults). Throws ff::Error as above.
PackingSpec parsePackingSection(const nlohmann::json& json);
// The packing options of a section alone (parsePackingSection(json).options).
PackingOptions parsePackingSpec(const nlohmann::json& json);

}  // namespace ff
