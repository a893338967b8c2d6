#include "formfinding/study/study.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "formfinding/base/error.h"
#include "formfinding/io/project.h"
#include "formfinding/io/result_folder_reader.h"
#include "formfinding/shell/self_supporting.h"
#include "formfinding/study/summary_plot.h"

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using ojson = nlohmann::ordered_json;

const std::string kSource = FF_SOURCE_DIR;
const std::string kDome = kSource + "/projects/dome/project.json";
const std::string kBundled = kSource + "/projects/study/study.json";

fs::path tempDir(const std::string& name) {
  const fs::path dir = fs::absolute(fs::path(FF_BINARY_DIR) / "test_tmp" / ("study_" + name));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string parseError(const ojson& j) {
  try {
    ff::parseStudy(j, kSource + "/projects/study");
  } catch (const ff::Error& e) {
    return e.what();
  }
  return "";
}

json readJson(const fs::path& p) {
  std::ifstream in(p);
  return json::parse(in);
}

// Minimal XML well-formedness: every tag closed in order, attributes quoted, no stray '<' or '&'.
bool wellFormedXml(const std::string& s, std::string& why) {
  std::vector<std::string> stack;
  size_t i = s.find("<svg");
  if (s.rfind("<?xml", 0) != 0 || i == std::string::npos) {
    why = "no XML declaration or svg root";
    return false;
  }
  const std::regex entity("^&(amp|lt|gt|quot|apos);");
  for (; i < s.size(); ++i) {
    if (s[i] == '&') {
      if (!std::regex_search(s.substr(i, 8), entity)) {
        why = "bad entity at " + std::to_string(i);
        return false;
      }
      continue;
    }
    if (s[i] != '<') continue;
    const size_t end = s.find('>', i);
    if (end == std::string::npos) {
      why = "unterminated tag";
      return false;
    }
    std::string tag = s.substr(i + 1, end - i - 1);
    if (tag.find('<') != std::string::npos) {
      why = "'<' inside a tag at " + std::to_string(i);
      return false;
    }
    if (std::count(tag.begin(), tag.end(), '"') % 2) {
      why = "unbalanced quotes in <" + tag + ">";
      return false;
    }
    if (tag[0] == '/') {
      if (stack.empty() || stack.back() != tag.substr(1)) {
        why = "closing </" + tag.substr(1) + "> does not match <" + (stack.empty() ? "" : stack.back()) + ">";
        return false;
      }
      stack.pop_back();
    } else if (tag.back() != '/') {
      stack.push_back(tag.substr(0, tag.find_first_of(" \n\t")));
    }
    i = end;
  }
  if (!stack.empty()) {
    why = "unclosed <" + stack.back() + ">";
    return false;
  }
  return true;
}

TEST(Study, SweepIsTheCartesianProductInOdometerOrderAfterTheExplicitCases) {
  const ojson j = ojson::parse(R"({
    "base": "../dome/project.json",
    "cases": [{"name": "heavy", "overrides": {"loads": {"uniform": 5}}}],
    "sweep": {"rise": [1, 1.5], "loads.uniform": [1, 2], "method": ["newton"]}
  })");
  const ff::Study s = ff::parseStudy(j, kSource + "/projects/study");
  EXPECT_EQ(s.base_path, fs::path(kDome).lexically_normal().string());
  ASSERT_EQ(s.cases.size(), 5u);
  EXPECT_EQ(s.sweep_keys, (std::vector<std::string>{"rise", "loads.uniform", "method"}));
  const std::vector<std::string> names = {"heavy", "rise-1_loads.uniform-1_method-newton",
                                          "rise-1_loads.uniform-2_method-newton",
                                          "rise-1.5_loads.uniform-1_method-newton",
                                          "rise-1.5_loads.uniform-2_method-newton"};
  for (size_t k = 0; k < names.size(); ++k) {
    EXPECT_EQ(s.cases[k].name, names[k]);
    EXPECT_EQ(s.cases[k].index, static_cast<int>(k));
    EXPECT_EQ(s.cases[k].from_sweep, k > 0);
  }
  // Dotted keys address nested project keys.
  EXPECT_EQ(s.cases[4].overrides, ojson::parse(R"({"rise": 1.5, "loads": {"uniform": 2}, "method": "newton"})"));
  EXPECT_EQ(s.cases[4].parameters["loads.uniform"], 2);
  const json merged = ff::caseProjectJson(s, s.cases[4]);
  EXPECT_EQ(merged["loads"], json::parse(R"({"uniform": 2})"));
  EXPECT_EQ(merged["rise"], 1.5);
  EXPECT_EQ(merged["plan"], "plan.obj");  // untouched base keys stay
  EXPECT_EQ(ff::summaryColumns(s.sweep_keys).back(), "loads.uniform");  // rise and method are columns already
  EXPECT_EQ(ff::summaryColumns(s.sweep_keys).size(), 14u);
}

TEST(Study, NamesAndDottedPaths) {
  EXPECT_EQ(ff::sanitizeName("a b/c:d"), "a-b-c-d");
  EXPECT_EQ(ff::sanitizeName("1.5e-3"), "1.5e-3");
  ojson o = ojson::object();
  ff::setDotted(o, "loads.self_weight.density", 24);
  ff::setDotted(o, "loads.uniform", 1);
  EXPECT_EQ(o.dump(), R"({"loads":{"self_weight":{"density":24},"uniform":1}})");
  const json p = json::parse(o.dump());
  EXPECT_EQ(ff::getDotted(p, "loads.self_weight.density").value(), 24);
  EXPECT_FALSE(ff::getDotted(p, "loads.csv").has_value());
  EXPECT_FALSE(ff::getDotted(p, "loads.uniform.x").has_value());
  // Object values make names too.
  const ff::Study s = ff::parseStudy(
      ojson::parse(R"({"base": "b.json", "sweep": {"supports": ["boundary", {"vertices": [1, 2]}]}})"), "/x");
  EXPECT_EQ(s.cases[0].name, "supports-boundary");
  EXPECT_EQ(s.cases[1].name, "supports---vertices---1-2--");
}

TEST(Study, BadStudiesAreRefusedNamingTheProblem) {
  EXPECT_NE(parseError(ojson::parse(R"({"base": "b", "sweep": {"H": [1]}, "caes": []})")).find("\"caes\""),
            std::string::npos);
  EXPECT_NE(parseError(ojson::parse(R"({"sweep": {"H": [1]}})")).find("no \"base\""), std::string::npos);
  EXPECT_NE(parseError(ojson::parse(R"({"base": "b"})")).find("no cases"), std::string::npos);
  EXPECT_NE(parseError(ojson::parse(R"({"base": "b", "sweep": {"H": []}})")).find("sweep.H"), std::string::npos);
  EXPECT_NE(parseError(ojson::parse(R"({"base": "b", "sweep": {"H": 1}})")).find("sweep.H"), std::string::npos);
  EXPECT_NE(parseError(ojson::parse(R"({"base": "b", "sweep": {"loads..uniform": [1]}})")).find("loads..uniform"),
            std::string::npos);
  EXPECT_NE(parseError(ojson::parse(R"({"base": "b", "cases": [{"name": "../x"}]})")).find("folder-safe"),
            std::string::npos);
  EXPECT_NE(parseError(ojson::parse(R"({"base": "b", "cases": [{"name": "a"}, {"name": "a"}]})")).find("unique"),
            std::string::npos);
  EXPECT_NE(parseError(ojson::parse(R"({"base": "b", "cases": [{"name": "H-1"}], "sweep": {"H": [1]}})"))
                .find("\"H-1\""),
            std::string::npos);
  EXPECT_NE(parseError(ojson::parse(R"({"base": "b", "cases": [{"name": "a", "overide": {}}]})")).find("cases[0].overide"),
            std::string::npos);
  EXPECT_NE(parseError(ojson::parse(R"({"base": "b", "cases": [{"name": "a", "overrides": 3}]})")).find("cases[0].overrides"),
            std::string::npos);
  EXPECT_NE(parseError(ojson::parse(R"({"base": "b", "cases": [{"name": "a"}], "jobs": 0})")).find("jobs"),
            std::string::npos);
  ff::StudyOptions o;
  o.shard_index = 2;
  o.shard_count = 2;
  EXPECT_THROW(o.validate(), ff::Error);
}

// Builds the case's project by hand (not through the study code) and solves it directly.
ff::SelfSupportingResult directSolve(const ff::StudyCase& c) {
  std::ifstream in(kDome);
  json j = json::parse(in);
  j["plan"] = {{"outline", "outline.json"}, {"max_edge", 0.6}};
  j["method"] = "newton";
  if (c.name == "flips" || c.name == "ipopt") {
    j["method"] = c.name;
    j["rise"] = 2.0;
  } else if (c.name == "infeasible_H") {
    j["H"] = 0.5;
  } else {
    j["rise"] = c.parameters["rise"].get<double>();
    j["loads"] = {{"uniform", c.parameters["loads.uniform"].get<double>()}};
  }
  const ff::Project p = ff::parseProject(j, fs::path(kDome).parent_path().string());
  return ff::solveSelfSupporting(ff::buildShellProblem(p));
}

void expectRelNear(const json& a, double b, const std::string& what) {
  ASSERT_TRUE(a.is_number()) << what;
  const double x = a.get<double>();
  EXPECT_LE(std::abs(x - b), 1e-12 * std::max(std::abs(x), std::abs(b)) + 1e-300) << what << ": " << x << " vs " << b;
}

TEST(Study, BundledStudyRowsEqualDirectSolvesAndTheInfeasibleCaseFailsAlone) {
  const ff::Study s = ff::loadStudy(kBundled);
  ASSERT_GE(s.cases.size(), 6u);
  ASSERT_EQ(s.sweep_keys.size(), 2u);
  const fs::path dir = tempDir("bundled");
  ff::StudyOptions o;
  o.jobs = 2;
  int reported = 0;
  const ff::StudyRunResult r =
      ff::runStudy(s, dir.string(), o, [&](const ff::CaseOutcome&, int done, int total) {
        ++reported;
        EXPECT_LE(done, total);
      });
  EXPECT_EQ(reported, static_cast<int>(s.cases.size()));
  EXPECT_EQ(r.failed, 1);
  EXPECT_EQ(r.converged, static_cast<int>(s.cases.size()) - 1);
  for (const auto& out : r.outcomes) {
    const ff::StudyCase& c = s.cases[out.index];
    EXPECT_EQ(out.name, c.name);
    if (c.name == "infeasible_H") {
      EXPECT_EQ(out.status, ff::CaseStatus::Failed);
      EXPECT_NE(out.error.find("infeasible"), std::string::npos) << out.error;
      EXPECT_EQ(out.row["converged"], false);
      EXPECT_TRUE(out.row["max_height"].is_null());
      EXPECT_THROW(directSolve(c), ff::Error);
      EXPECT_FALSE(fs::exists(dir / "cases" / c.name / "report.json"));
      EXPECT_EQ(readJson(dir / "cases" / c.name / "case.json")["status"], "failed");
      continue;
    }
    ASSERT_EQ(out.status, ff::CaseStatus::Converged) << c.name << ": " << out.error;
    const ff::SelfSupportingResult d = directSolve(c);
    EXPECT_EQ(out.row["method"], ff::toString(d.method));
    expectRelNear(out.row["H"], d.H, c.name + " H");
    expectRelNear(out.row["max_height"], d.max_height, c.name + " max_height");
    expectRelNear(out.row["min_dual_length"], d.min_dual_length, c.name + " min_dual_length");
    expectRelNear(out.row["total_load"], d.total_load, c.name + " total_load");
    expectRelNear(out.row["total_reaction"], d.total_reaction, c.name + " total_reaction");
    expectRelNear(out.row["max_axial_force"], d.axial_forces.maxCoeff(), c.name + " max_axial_force");
    EXPECT_LT(out.row["equilibrium_residual"].get<double>(), 1e-10);
    if (c.from_sweep) {
      EXPECT_EQ(out.row["loads.uniform"].dump(), c.parameters["loads.uniform"].dump());
      expectRelNear(out.row["max_height"], c.parameters["rise"].get<double>(), c.name + " rise reached");
    }
    // The case folder is a complete, consistent result folder in equilibrium.
    const ff::ResultFolder f = ff::readResultFolder((dir / "cases" / c.name).string());
    Eigen::VectorXd s_z = Eigen::VectorXd::Zero(f.numVertices());
    for (int e = 0; e < f.edges.rows(); ++e) {
      const int i = f.edges(e, 0), j = f.edges(e, 1);
      const double t = f.force_densities[e] * (f.positions(i, 2) - f.positions(j, 2));
      s_z[i] += t;
      s_z[j] -= t;
    }
    double worst = 0;
    for (int i = 0; i < f.numVertices(); ++i)
      if (!f.support[i]) worst = std::max(worst, std::abs(s_z[i] - f.loads[i]));
    EXPECT_LT(worst / f.loads.maxCoeff(), 1e-9) << c.name;
    // project.json of the case parses back to the same project.
    const ff::Project back = ff::loadProject((dir / "cases" / c.name / "project.json").string());
    EXPECT_EQ(ff::toString(back.method), out.row["method"].get<std::string>());
  }
  // summary.json rows carry the same values as the outcomes, in index order.
  const json summary = readJson(dir / "summary.json");
  ASSERT_EQ(summary["cases"].size(), s.cases.size());
  for (size_t k = 0; k < s.cases.size(); ++k) {
    EXPECT_EQ(summary["cases"][k]["index"], k);
    EXPECT_EQ(summary["cases"][k]["case"], s.cases[k].name);
  }
  std::ifstream svg(dir / "summary.svg");
  std::stringstream ss;
  ss << svg.rdbuf();
  std::string why;
  EXPECT_TRUE(wellFormedXml(ss.str(), why)) << why;
}

TEST(Study, ShardsMergeToTheFullSummaryAndReRunsSkipCompletedCases) {
  const ff::Study s = ff::loadStudy(kBundled);
  const fs::path dir = tempDir("shards");
  ff::StudyOptions o;
  o.jobs = 2;
  ff::runStudy(s, (dir / "full").string(), o);
  std::vector<std::string> shards;
  for (int i = 0; i < 3; ++i) {
    ff::StudyOptions so;
    so.jobs = 1;
    so.shard_index = i;
    so.shard_count = 3;
    const auto r = ff::runStudy(s, (dir / ("shard" + std::to_string(i))).string(), so);
    for (const auto& out : r.outcomes) EXPECT_EQ(out.index % 3, i);
    shards.push_back((dir / ("shard" + std::to_string(i))).string());
  }
  // the full folder given twice counts duplicates, not conflicts
  shards.push_back((dir / "shard1").string());
  const ff::MergeResult m = ff::mergeStudies(shards, (dir / "merged").string());
  EXPECT_EQ(m.cases, static_cast<int>(s.cases.size()));
  EXPECT_TRUE(m.missing.empty());
  EXPECT_GT(m.duplicates, 0);
  const json full = readJson(dir / "full" / "summary.json"), merged = readJson(dir / "merged" / "summary.json");
  ASSERT_EQ(full["cases"].size(), merged["cases"].size());
  for (size_t k = 0; k < full["cases"].size(); ++k) {
    json a = full["cases"][k], b = merged["cases"][k];
    a.erase("seconds");
    b.erase("seconds");
    EXPECT_EQ(a, b) << k;
  }
  EXPECT_EQ(full["columns"], merged["columns"]);
  EXPECT_TRUE(fs::exists(dir / "merged" / "cases" / "ipopt" / "shell.obj"));

  // A merge with a shard of a different study is refused, naming the folder.
  const ff::Study other = ff::parseStudy(
      ojson::parse(R"({"base": "../dome/project.json", "sweep": {"rise": [1, 2]}})"), kSource + "/projects/study");
  ff::StudyOptions one;
  one.jobs = 1;
  one.shard_index = 0;
  one.shard_count = 100;  // runs only case 0
  ff::runStudy(other, (dir / "other").string(), one);
  EXPECT_THROW(ff::mergeStudies({shards[0], (dir / "other").string()}, (dir / "merged2").string()), ff::Error);

  // Re-run: every completed case is skipped, the failed one runs again, files are not rewritten.
  const fs::path probe = dir / "full" / "cases" / "rise-2_loads.uniform-2" / "vertices.csv";
  const auto before = fs::last_write_time(probe);
  const auto rerun = ff::runStudy(s, (dir / "full").string(), o);
  EXPECT_EQ(rerun.skipped, static_cast<int>(s.cases.size()) - 1);
  EXPECT_EQ(rerun.failed, 1);
  EXPECT_EQ(fs::last_write_time(probe), before);
  for (const auto& out : rerun.outcomes)
    if (out.status == ff::CaseStatus::Skipped) EXPECT_TRUE(out.previously_converged);

  // A changed input hash (as after editing the study or the base project) runs the case again.
  const fs::path meta_path = dir / "full" / "cases" / "rise-2_loads.uniform-2" / "case.json";
  json meta = readJson(meta_path);
  meta["input_hash"] = "0000000000000000";
  std::ofstream(meta_path) << meta.dump(2);
  const auto rerun2 = ff::runStudy(s, (dir / "full").string(), o);
  EXPECT_EQ(rerun2.skipped, static_cast<int>(s.cases.size()) - 2);
  // and a study with a different common override changes every case's hash
  ff::Study changed = s;
  changed.common_overrides["plan"]["max_edge"] = 0.7;
  ff::StudyOptions shard0;
  shard0.jobs = 2;
  shard0.shard_index = 0;
  shard0.shard_count = 4;
  const auto rerun3 = ff::runStudy(changed, (dir / "full").string(), shard0);
  EXPECT_EQ(rerun3.skipped, 0);
}

TEST(Study, PlotIsWellFormedForCategoricalAndUnsweptStudies) {
  std::vector<json> rows;
  const char* methods[] = {"newton", "flips", "ipopt"};
  for (int k = 0; k < 6; ++k) {
    json r = {{"case", std::string("c<") + std::to_string(k) + "&>"},
              {"from_sweep", true},
              {"converged", k != 2},
              {"max_height", 1.0 + k},
              {"min_dual_length", -0.1 * k},
              {"max_axial_force", 2.0 * k},
              {"equilibrium_residual", k == 3 ? 0.0 : std::pow(10.0, -10 - k)},
              {"error", nullptr},
              {"parameters", {{"method", methods[k % 3]}, {"loads.uniform", k / 3}}}};
    rows.push_back(r);
  }
  rows.push_back({{"case", "broken"}, {"from_sweep", false}, {"converged", false}, {"error", "bad \"key\" <x>"}});
  std::string why;
  const std::string svg = ff::summaryPlotSvg({"method", "loads.uniform"}, rows, "a & b");
  EXPECT_TRUE(wellFormedXml(svg, why)) << why;
  EXPECT_NE(svg.find(">flips<"), std::string::npos);          // categorical x ticks
  EXPECT_NE(svg.find("loads.uniform = 1"), std::string::npos);  // legend
  EXPECT_NE(svg.find("broken failed"), std::string::npos);
  const std::string plain = ff::summaryPlotSvg({}, rows, "");
  EXPECT_TRUE(wellFormedXml(plain, why)) << why;
  const std::string empty = ff::summaryPlotSvg({"H"}, {}, "empty");
  EXPECT_TRUE(wellFormedXml(empty, why)) << why;
  EXPECT_NE(empty.find("no values"), std::string::npos);
}

// The free-edge keys sweep (issue 14): a swept "supports" value is the case's whole support set
// (not merged into the base's {"corners": true}), "free_edges.sag" a dotted key; every case solves
// with its own chains, sags and no reaction at a free vertex.
TEST(Study, SweepsSupportSetsAndFreeEdgeSags) {
  const ff::Study s = ff::parseStudy(ojson::parse(R"({"base": "../cross_vault/project.json",
      "overrides": {"plan": {"max_edge": 0.8}},
      "sweep": {"supports": [{"corners": true}, {"segments": [0, 2]}], "free_edges.sag": [0.08, 0.15]}})"),
                                     kSource + "/projects/study");
  ASSERT_EQ(s.cases.size(), 4u);
  for (const ff::StudyCase& c : s.cases) {
    const json j = ff::caseProjectJson(s, c);
    EXPECT_EQ(j["supports"], ff::plainJson(c.parameters["supports"])) << c.name;
    EXPECT_EQ(j["free_edges"]["sag"], c.parameters["free_edges.sag"].get<double>()) << c.name;
    EXPECT_EQ(j["plan"]["outline"], "outline.json") << c.name;  // the base's plan, merged with the override
    EXPECT_EQ(j["plan"]["max_edge"], 0.8) << c.name;
    ff::Project project = ff::parseProject(j, kSource + "/projects/cross_vault");
    const ff::SelfSupportingResult r = ff::solveSelfSupporting(ff::buildShellProblem(project));
    EXPECT_TRUE(r.converged) << c.name << ": " << r.message;
    const bool corners = c.parameters["supports"].contains("corners");
    ASSERT_EQ(r.free_edges.size(), corners ? 4u : 2u) << c.name;
    for (const ff::FreeEdgeFigures& f : r.free_edges) {
      ASSERT_TRUE(f.sag.has_value()) << c.name;
      EXPECT_NEAR(*f.sag, c.parameters["free_edges.sag"].get<double>(), 0.01) << c.name;
      for (size_t k = 1; k + 1 < f.vertices.size(); ++k) EXPECT_EQ(r.reactions.row(f.vertices[k]).norm(), 0.0) << c.name;
    }
    EXPECT_LE(r.equilibrium_residual, 1e-12) << c.name;
  }
}

}  // namespace
