// The pieces of runStudy that other runners (case_process.h, slurm_array.h, the Python module)
// put together: one case, a complete case, a case recorded as failed, the summaries elsewhere.
#include "formfinding/study/study_runner.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "formfinding/base/atomic_file.h"
#include "formfinding/base/error.h"
#include "formfinding/base/json_file.h"
#include "formfinding/study/study_file.h"
#include "support/small_study.h"
#include "support/test_files.h"

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

json withoutSeconds(json row) {
  row.erase("seconds");
  return row;
}

std::string fileBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

const ff::StudyCase& caseNamed(const ff::Study& s, const std::string& name) {
  for (const auto& c : s.cases)
    if (c.name == name) return c;
  throw std::runtime_error("no case " + name);
}

TEST(StudyRunner, SummaryDirTakesTheSummariesAndTheCasesStayInTheOutputFolder) {
  const std::string dir = fftest::freshTestDir("study_runner");
  const ff::Study s = ff::loadStudy(fftest::writeSmallStudy(dir));
  ff::StudyOptions o;
  o.jobs = 2;
  o.shard_index = 1;
  o.shard_count = 2;
  o.summary_dir = dir + "/shards/1";
  const ff::StudyRunResult r = ff::runStudy(s, dir + "/out", o);
  EXPECT_FALSE(fs::exists(dir + "/out/summary.csv"));
  ASSERT_TRUE(fs::exists(dir + "/shards/1/summary.csv"));
  const json summary = ff::readJsonFile(dir + "/shards/1/summary.json");
  EXPECT_EQ(summary["study"]["shard"], "1/2");
  ASSERT_EQ(summary["cases"].size(), r.outcomes.size());
  for (const auto& row : summary["cases"]) {
    EXPECT_EQ(row["index"].get<int>() % 2, 1);
    EXPECT_TRUE(fs::exists(dir + "/out/cases/" + row["case"].get<std::string>() + "/case.json"));
    EXPECT_TRUE(row["input_hash"].is_string());  // read back from the case folder in out/
  }
  fs::remove_all(dir);
}

TEST(StudyRunner, OneCaseIsRunAndRecognisedAsCompleteUntilItsInputsChange) {
  const std::string dir = fftest::freshTestDir("study_runner");
  ff::Study s = ff::loadStudy(fftest::writeSmallStudy(dir));
  const std::string out = dir + "/out";
  ff::prepareOutputFolder(out + "/cases");
  const ff::StudyCase& c = caseNamed(s, "rise-2_loads.uniform-1");
  EXPECT_FALSE(ff::completedStudyCase(s, c, out).has_value());
  const ff::CaseOutcome first = ff::runStudyCase(s, c, out);
  ASSERT_EQ(first.status, ff::CaseStatus::Converged) << first.error;
  EXPECT_EQ(first.name, c.name);
  EXPECT_EQ(first.index, c.index);

  const auto done = ff::completedStudyCase(s, c, out);
  ASSERT_TRUE(done.has_value());
  EXPECT_EQ(done->status, ff::CaseStatus::Skipped);
  EXPECT_TRUE(done->previously_converged);
  EXPECT_EQ(done->row, first.row);  // the recorded row, seconds included
  const ff::CaseOutcome again = ff::runStudyCase(s, c, out);
  EXPECT_EQ(again.status, ff::CaseStatus::Skipped);
  EXPECT_EQ(ff::runStudyCase(s, c, out, /*resume=*/false).status, ff::CaseStatus::Converged);

  // the same case of the whole study: the same row
  ff::StudyOptions o;
  o.jobs = 1;
  o.resume = false;
  const ff::StudyRunResult all = ff::runStudy(s, dir + "/all", o);
  EXPECT_EQ(withoutSeconds(all.outcomes[static_cast<size_t>(c.index)].row), withoutSeconds(first.row));
  EXPECT_EQ(fileBytes(out + "/cases/" + c.name + "/vertices.csv"), fileBytes(dir + "/all/cases/" + c.name + "/vertices.csv"));

  // a failed case is never complete (it runs again), nor is a case whose inputs changed
  const ff::StudyCase& bad = caseNamed(s, "infeasible_H");
  EXPECT_EQ(ff::runStudyCase(s, bad, out).status, ff::CaseStatus::Failed);
  EXPECT_FALSE(ff::completedStudyCase(s, bad, out).has_value());
  s.common_overrides["plan"]["max_edge"] = 0.9;
  EXPECT_FALSE(ff::completedStudyCase(s, c, out).has_value());
  fs::remove_all(dir);
}

TEST(StudyRunner, ACaseRecordedAsFailedLosesItsResultAndRunsAgain) {
  const std::string dir = fftest::freshTestDir("study_runner");
  const ff::Study s = ff::loadStudy(fftest::writeSmallStudy(dir));
  const std::string out = dir + "/out";
  ff::prepareOutputFolder(out + "/cases");
  const ff::StudyCase& c = caseNamed(s, "flips");
  ASSERT_EQ(ff::runStudyCase(s, c, out).status, ff::CaseStatus::Converged);
  const ff::CaseOutcome o = ff::recordFailedStudyCase(s, c, out, "the node died", 2.5);
  EXPECT_EQ(o.status, ff::CaseStatus::Failed);
  EXPECT_EQ(o.error, "the node died");
  EXPECT_EQ(o.row["error"], "the node died");
  EXPECT_EQ(o.row["converged"], false);
  EXPECT_EQ(o.row["seconds"], 2.5);
  EXPECT_EQ(o.row["method"], "flips");  // what is known before the solve stays in the row
  const fs::path folder = out + "/cases/flips";
  for (const char* gone : {"report.json", "shell.obj", "vertices.csv", "edges.csv"})
    EXPECT_FALSE(fs::exists(folder / gone)) << gone;
  EXPECT_TRUE(fs::exists(folder / "project.json"));
  const json meta = ff::readJsonFile((folder / "case.json").string());
  EXPECT_EQ(meta["status"], "failed");
  EXPECT_EQ(meta["row"]["error"], "the node died");
  EXPECT_FALSE(ff::completedStudyCase(s, c, out).has_value());
  EXPECT_EQ(ff::runStudyCase(s, c, out).status, ff::CaseStatus::Converged);
  fs::remove_all(dir);
}

TEST(StudyRunner, FinishStudyCountsOutcomesInAnyOrderAndWritesTheSummary) {
  const std::string dir = fftest::freshTestDir("study_runner");
  const ff::Study s = ff::loadStudy(fftest::writeSmallStudy(dir));
  const std::string out = dir + "/out";
  ff::prepareOutputFolder(out + "/cases");
  std::vector<ff::CaseOutcome> outcomes;
  for (auto it = s.cases.rbegin(); it != s.cases.rend(); ++it) outcomes.push_back(ff::runStudyCase(s, *it, out));
  const ff::StudyRunResult r = ff::finishStudy(s, out, outcomes);
  ASSERT_EQ(r.outcomes.size(), s.cases.size());
  for (size_t k = 0; k < r.outcomes.size(); ++k) EXPECT_EQ(r.outcomes[k].index, static_cast<int>(k));
  EXPECT_EQ(r.failed, 1);
  EXPECT_EQ(r.converged, static_cast<int>(s.cases.size()) - 1);
  EXPECT_EQ(r.total_cases, static_cast<int>(s.cases.size()));

  ff::StudyOptions o;
  o.jobs = 1;
  o.resume = false;
  ff::runStudy(s, dir + "/ref", o);
  const json a = ff::readJsonFile(out + "/summary.json"), b = ff::readJsonFile(dir + "/ref/summary.json");
  ASSERT_EQ(a["cases"].size(), b["cases"].size());
  for (size_t k = 0; k < a["cases"].size(); ++k) {
    json x = withoutSeconds(a["cases"][k]), y = withoutSeconds(b["cases"][k]);
    EXPECT_EQ(x, y) << k;
  }
  fs::remove_all(dir);
}

TEST(StudyRunner, AFitStudyFitsEveryCaseToItsTargetAndAddsTheDeviationColumns) {
  const std::string dir = fftest::freshTestDir("study_fit");
  const std::string base = std::string(FF_SOURCE_DIR) + "/projects/fit_dome/project.json";
  const std::string file = fftest::writeTestFile(
      dir, "fit.json",
      json{{"base", base},
           {"command", "fit"},
           {"overrides", {{"plan", {{"outline", "outline.json"}, {"max_edge", 1.2}}}}},
           {"sweep", {{"loads.uniform", {1, 3}}}}}
          .dump());
  const ff::Study s = ff::loadStudy(file);
  EXPECT_EQ(s.command, ff::StudyCommand::Fit);
  ff::StudyOptions o;
  o.jobs = 1;
  const ff::StudyRunResult r = ff::runStudy(s, dir + "/out", o);
  ASSERT_EQ(r.outcomes.size(), 2u);
  for (const auto& c : r.outcomes) {
    ASSERT_EQ(c.status, ff::CaseStatus::Converged) << c.error;
    EXPECT_LE(c.row["equilibrium_residual"].get<double>(), 1e-12);
    EXPECT_GT(c.row["rms_deviation"].get<double>(), 0);
    EXPECT_NEAR(c.row["rms_deviation_relative"].get<double>() * 10, c.row["rms_deviation"].get<double>(),
                1e-9 * c.row["rms_deviation"].get<double>());  // the dome's plan: diameter 10 m
    // The case folder is formfind fit's: vertices.csv ends with target_z, deviation.
    const std::string header = fileBytes(dir + "/out/cases/" + c.name + "/vertices.csv").substr(0, 200);
    EXPECT_NE(header.find("target_z,deviation"), std::string::npos) << header;
  }
  // A uniform load scales the forces, not the best shape; the refinement is not convex and stops at
  // its iteration limit, so the two fits agree only to its path (max deviation 1.8e-5 relative, then
  // 0.7% after a change of the lift's round-off): the RMS within 2%.
  const double d0 = r.outcomes[0].row["rms_deviation"].get<double>();
  EXPECT_NEAR(d0, r.outcomes[1].row["rms_deviation"].get<double>(), 0.02 * d0);
  for (const auto& c : r.outcomes)
    EXPECT_NEAR(c.row["total_reaction"].get<double>(), c.row["total_load"].get<double>(),
                1e-12 * c.row["total_load"].get<double>());
  const std::string csv = fileBytes(dir + "/out/summary.csv");
  EXPECT_NE(csv.find("max_deviation,rms_deviation,rms_deviation_relative,loads.uniform"), std::string::npos);
  // A solve study of the same cases has other input hashes: a fit's results are never taken for its.
  ff::Study solve = s;
  solve.command = ff::StudyCommand::Solve;
  EXPECT_TRUE(ff::completedStudyCase(s, s.cases[0], dir + "/out").has_value());
  EXPECT_FALSE(ff::completedStudyCase(solve, solve.cases[0], dir + "/out").has_value());
  EXPECT_THROW(ff::parseStudy(nlohmann::ordered_json{{"base", base}, {"command", "pack"}, {"cases", {{{"name", "a"}}}}},
                              dir),
               ff::Error);
  fs::remove_all(dir);
}

}  // namespace
