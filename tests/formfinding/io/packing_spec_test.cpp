// Packing options by name (packing_spec.h): every key sets its field, choices are spelled as the
// enums' toString() and the reports spell them, integers are range-checked as JSON numbers before
// any conversion, unknown keys name themselves and the known ones, and later layers override
// earlier ones (a command line over a project file).
#include "formfinding/io/packing_spec.h"

#include <gtest/gtest.h>

#include <string>

#include "formfinding/base/error.h"
#include "formfinding/io/packing_files.h"

namespace {

using json = nlohmann::json;

// The message of the ff::Error that parse(j) throws ("no error" when it does not).
template <class Parse>
std::string messageOf(Parse parse, const json& j) {
  try {
    parse(j);
  } catch (const ff::Error& e) {
    return e.what();
  }
  return "no error";
}
std::string errorOf(const json& j) { return messageOf([](const json& v) { ff::parsePackingOptions(v); }, j); }
std::string sectionErrorOf(const json& j) { return messageOf([](const json& v) { ff::parsePackingSection(v); }, j); }

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(PackingOptionsByName, EveryKeySetsItsField) {
  const ff::PackingOptions o = ff::parsePackingOptions(json::parse(R"({
      "method": "schiftner", "weighting": "uniform", "solver": "lbfgs", "iterations": 12, "inner_iterations": 34,
      "tolerance": 1e-6, "max_seconds": 9.5, "sliver_angle_deg": 2.5, "boundary": "free", "pins": [3, 1, 4]})"));
  EXPECT_EQ(o.method, ff::PackingMethod::Schiftner);
  EXPECT_EQ(o.weighting, ff::TriangleWeighting::Uniform);
  EXPECT_EQ(o.inner_solver, ff::InnerSolver::Lbfgs);
  EXPECT_EQ(o.max_outer_iterations, 12);
  EXPECT_EQ(o.max_inner_iterations, 34);
  EXPECT_EQ(o.tolerance, 1e-6);
  EXPECT_EQ(o.max_seconds, 9.5);
  EXPECT_EQ(o.sliver_angle_deg, 2.5);
  EXPECT_EQ(o.boundary, ff::BoundaryMode::Free);
  EXPECT_EQ(o.fixed_vertices, (std::vector<int>{3, 1, 4}));
  EXPECT_EQ(ff::packingOptionKeys().size(), 11u);
  // Null and {} give the defaults.
  const ff::PackingOptions d;
  for (const json& empty : {json(), json::object()}) {
    const ff::PackingOptions e = ff::parsePackingOptions(empty);
    EXPECT_EQ(e.method, d.method);
    EXPECT_EQ(e.max_outer_iterations, d.max_outer_iterations);
    EXPECT_EQ(e.tolerance, d.tolerance);
    EXPECT_EQ(e.boundary, d.boundary);
  }
}

TEST(PackingOptionsByName, AlternateImpliesLbfgsAndLaterLayersOverride) {
  EXPECT_EQ(ff::parsePackingOptions(json{{"weight_update", "alternate"}}).inner_solver, ff::InnerSolver::Lbfgs);
  EXPECT_EQ(ff::parsePackingOptions(json{{"weight_update", "alternate"}, {"solver", "gauss-newton"}}).inner_solver,
            ff::InnerSolver::Lbfgs);
  ff::PackingOptions base;
  base.max_outer_iterations = 7;
  base.method = ff::PackingMethod::Schiftner;
  const ff::PackingOptions o = ff::parsePackingOptions(json{{"tolerance", 1e-3}}, base);
  EXPECT_EQ(o.max_outer_iterations, 7);
  EXPECT_EQ(o.method, ff::PackingMethod::Schiftner);
  EXPECT_EQ(o.tolerance, 1e-3);
  // The combination validate() refuses is refused here too.
  ff::PackingOptions alternate;
  alternate.weight_update = ff::WeightUpdate::Alternate;
  alternate.inner_solver = ff::InnerSolver::Lbfgs;
  EXPECT_THROW(ff::parsePackingOptions(json{{"solver", "gauss-newton"}}, alternate), ff::Error);
}

TEST(PackingOptionsByName, ChoicesAreSpelledAsTheReportsSpellThem) {
  for (auto m : {ff::PackingMethod::DeGoes, ff::PackingMethod::Schiftner})
    EXPECT_EQ(ff::parsePackingOptions(json{{"method", ff::toString(m)}}).method, m);
  for (auto w : {ff::TriangleWeighting::Fixed, ff::TriangleWeighting::Uniform, ff::TriangleWeighting::CurrentArea})
    EXPECT_EQ(ff::parsePackingOptions(json{{"weighting", ff::toString(w)}}).weighting, w);
  for (auto s : {ff::InnerSolver::GaussNewton, ff::InnerSolver::Lbfgs})
    EXPECT_EQ(ff::parsePackingOptions(json{{"solver", ff::toString(s)}}).inner_solver, s);
  for (auto u : {ff::WeightUpdate::EveryEvaluation, ff::WeightUpdate::Alternate})
    EXPECT_EQ(ff::parsePackingOptions(json{{"weight_update", ff::toString(u)}}).weight_update, u);
  for (auto b : {ff::BoundaryMode::Slide, ff::BoundaryMode::Fixed, ff::BoundaryMode::Free})
    EXPECT_EQ(ff::parsePackingOptions(json{{"boundary", ff::toString(b)}}).boundary, b);
  // A report's option names read back as the options it was made with.
  ff::PackingOptions o;
  o.weighting = ff::TriangleWeighting::CurrentArea;
  o.weight_update = ff::WeightUpdate::Alternate;
  o.inner_solver = ff::InnerSolver::Lbfgs;
  const json report = ff::packingReport(ff::PackingResult{}, o);
  json names;
  for (const char* k : {"method", "weighting", "weight_update", "solver", "tolerance"}) names[k] = report[k];
  const ff::PackingOptions back = ff::parsePackingOptions(names);
  EXPECT_EQ(back.method, o.method);
  EXPECT_EQ(back.weighting, o.weighting);
  EXPECT_EQ(back.weight_update, o.weight_update);
  EXPECT_EQ(back.inner_solver, o.inner_solver);
  EXPECT_EQ(back.tolerance, o.tolerance);
}

TEST(PackingOptionsByName, UnknownKeysAndBadValuesNameTheKey) {
  const std::string unknown = errorOf(json{{"metod", "degoes"}});
  EXPECT_TRUE(has(unknown, "unknown key \"packing.metod\"")) << unknown;
  for (const std::string& k : ff::packingOptionKeys()) EXPECT_TRUE(has(unknown, k)) << unknown;
  EXPECT_TRUE(has(errorOf(json::array()), "object")) << errorOf(json::array());
  EXPECT_TRUE(has(errorOf(json{{"method", "newton"}}), "packing.method must be \"degoes\" | \"schiftner\", not \"newton\""));
  EXPECT_TRUE(has(errorOf(json{{"boundary", 1}}), "packing.boundary must be a string"));
  EXPECT_TRUE(has(errorOf(json{{"tolerance", 0}}), "packing.tolerance"));
  EXPECT_TRUE(has(errorOf(json{{"tolerance", "1e-8"}}), "packing.tolerance"));
  EXPECT_TRUE(has(errorOf(json{{"max_seconds", -1}}), "packing.max_seconds"));
  EXPECT_TRUE(has(errorOf(json{{"sliver_angle_deg", 75}}), "sliver angle"));
}

TEST(PackingOptionsByName, IntegersAreRangeCheckedBeforeConversion) {
  for (const char* text : {"2.5", "\"3\"", "0", "-1", "1e300", "1000001", "18446744073709551615", "9223372036854775807",
                           "-9223372036854775808", "true", "100000000000000000000"}) {
    const json value = json::parse(text);
    for (const char* key : {"iterations", "inner_iterations"}) {
      const std::string e = errorOf(json{{key, value}});
      EXPECT_TRUE(has(e, std::string("packing.") + key + " must be a positive integer (at most 1000000)")) << key << " " << text << ": " << e;
    }
    EXPECT_TRUE(has(sectionErrorOf(json{{"rounds", value}}), "packing.rounds")) << text;
  }
  EXPECT_EQ(ff::parsePackingOptions(json{{"iterations", 1000000}}).max_outer_iterations, 1000000);
  // Pins: integers in int's range (whether they are vertices of the mesh is packMesh's check).
  EXPECT_EQ(ff::parsePackingOptions(json{{"pins", {-1, 2147483647}}}).fixed_vertices, (std::vector<int>{-1, 2147483647}));
  for (const char* text : {"[2147483648]", "[-2147483649]", "[1.5]", "[\"1\"]", "[1e300]", "[18446744073709551615]", "3"}) {
    const std::string e = errorOf(json{{"pins", json::parse(text)}});
    EXPECT_TRUE(has(e, "packing.pins")) << text << ": " << e;
  }
}

TEST(PackingSection, TakesTheProjectKeysOnly) {
  const ff::PackingSpec s = ff::parsePackingSection(json::parse(
      R"({"method": "degoes", "solver": "lbfgs", "max_seconds": 3, "reequilibrate": true, "rounds": 4,
          "reequilibrate_method": "equilibrium-weights"})"));
  EXPECT_EQ(s.options.inner_solver, ff::InnerSolver::Lbfgs);
  EXPECT_EQ(s.options.max_seconds, 3);
  EXPECT_TRUE(s.reequilibrate);
  EXPECT_EQ(s.rounds, 4);
  EXPECT_EQ(s.reequilibrate_method, ff::ReequilibrateMethod::EquilibriumWeights);
  EXPECT_EQ(ff::parsePackingSection(json()).reequilibrate_method, ff::ReequilibrateMethod::Capacity);
  // A solved shell's supports decide the boundary and the pins.
  for (const char* key : {"boundary", "pins", "inner_iterations"}) {
    const std::string e = sectionErrorOf(json{{key, 1}});
    EXPECT_TRUE(has(e, std::string("unknown key \"packing.") + key + "\"")) << e;
    EXPECT_TRUE(has(e, "known keys: method, weighting, weight_update, solver, iterations, tolerance, max_seconds, "
                       "reequilibrate, rounds, reequilibrate_method"))
        << e;
  }
  EXPECT_TRUE(has(sectionErrorOf(json{{"reequilibrate", 1}}), "packing.reequilibrate must be true or false"));
  EXPECT_TRUE(has(sectionErrorOf(json{{"reequilibrate_method", "flips"}}),
                  "packing.reequilibrate_method must be \"equilibrium-weights\" | \"capacity\", not \"flips\""));
  EXPECT_TRUE(has(sectionErrorOf(json(3)), "packing must be an object"));
}

}  // namespace
