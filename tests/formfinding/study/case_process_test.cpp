// A study case in a child process of its own: the same result as in-process, a crash recorded
// as a failed case, and runStudy's --isolate giving the same summary.
#include "formfinding/study/case_process.h"

#include <gtest/gtest.h>
#include <signal.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "formfinding/base/error.h"
#include "formfinding/base/atomic_file.h"
#include "formfinding/base/json_file.h"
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

// The pid of the process named `comm` (/proc/PID/comm) whose parent is this process, else 0.
pid_t childNamed(const std::string& comm) {
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string pid = e.path().filename().string();
    if (pid.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream name(e.path() / "comm"), stat(e.path() / "stat");
    std::string n, ignore, state;
    pid_t parent = 0;
    if (!(name >> n) || n != comm) continue;
    std::string line;
    std::getline(stat, line);
    const size_t close = line.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(line.substr(close + 1));
    rest >> state >> parent;
    if (parent == ::getpid()) return static_cast<pid_t>(std::stoi(pid));
  }
  return 0;
}

TEST(CaseProcess, OutcomesCrossAsJsonAndOtherShapesAreRefused) {
  ff::CaseOutcome o;
  o.name = "rise-2";
  o.index = 4;
  o.status = ff::CaseStatus::Skipped;
  o.previously_converged = true;
  o.row = {{"case", "rise-2"}, {"max_height", 2.0}, {"error", nullptr}};
  o.error = "";
  o.seconds = 0.25;
  const ff::CaseOutcome back = ff::caseOutcomeFromJson(json::parse(ff::caseOutcomeToJson(o).dump()));
  EXPECT_EQ(back.name, o.name);
  EXPECT_EQ(back.index, o.index);
  EXPECT_EQ(back.status, o.status);
  EXPECT_EQ(back.previously_converged, true);
  EXPECT_EQ(back.row, o.row);
  EXPECT_EQ(back.seconds, 0.25);
  fftest::expectError([] { ff::caseOutcomeFromJson(json{{"name", "x"}}); }, {"not a case outcome"});
  json bad = ff::caseOutcomeToJson(o);
  bad["status"] = "exploded";
  fftest::expectError([&] { ff::caseOutcomeFromJson(bad); }, {"exploded"});
}

TEST(CaseProcess, ACaseInAChildGivesTheSameRowAndFilesAsInProcess) {
  const std::string dir = fftest::freshTestDir("case_process");
  const ff::Study s = ff::loadStudy(fftest::writeSmallStudy(dir));
  for (const char* out : {"/child", "/here"}) ff::prepareOutputFolder(dir + out + "/cases");
  for (const auto& c : s.cases) {
    const ff::CaseOutcome child = ff::runStudyCaseInChild(s, c, dir + "/child", true);
    const ff::CaseOutcome here = ff::runStudyCase(s, c, dir + "/here");
    EXPECT_EQ(child.status, here.status) << c.name;
    EXPECT_EQ(child.error, here.error) << c.name;
    EXPECT_EQ(withoutSeconds(child.row), withoutSeconds(here.row)) << c.name;
    if (here.status == ff::CaseStatus::Converged)
      EXPECT_EQ(fileBytes(dir + "/child/cases/" + c.name + "/vertices.csv"),
                fileBytes(dir + "/here/cases/" + c.name + "/vertices.csv"));
  }
  // resume works across processes: the child sees the complete folder
  EXPECT_EQ(ff::runStudyCaseInChild(s, s.cases.front(), dir + "/child", true).status, ff::CaseStatus::Skipped);
  fs::remove_all(dir);
}

TEST(CaseProcess, ACaseWhoseProcessIsKilledIsRecordedAsFailedAndTheNextCaseRuns) {
  const std::string dir = fftest::freshTestDir("case_process");
  // a fine plan (max_edge 0.12 m: ~6000 vertices), so the case lives long enough to be killed
  const ff::Study s = ff::loadStudy(fftest::writeSmallStudy(dir, "fine", "[2.0]", "[1.0]", 0.12));
  const std::string out = dir + "/out";
  ff::prepareOutputFolder(out + "/cases");
  const ff::StudyCase& victim = s.cases.back();
  std::atomic<bool> done{false}, killed{false};
  std::thread killer([&] {
    const std::string name = "ff-case-" + std::to_string(victim.index);
    while (!done) {
      if (const pid_t pid = childNamed(name)) {
        killed = ::kill(pid, SIGKILL) == 0;
        return;
      }
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  });
  const ff::CaseOutcome o = ff::runStudyCaseInChild(s, victim, out, true);
  done = true;
  killer.join();
  ASSERT_TRUE(killed) << "the case ended before the test found its process (" << o.seconds << " s)";
  EXPECT_EQ(o.status, ff::CaseStatus::Failed);
  EXPECT_EQ(o.error, "the case's process died: signal 9 (Killed)");
  EXPECT_EQ(o.row["error"], o.error);
  EXPECT_EQ(o.row["converged"], false);
  const json meta = ff::readJsonFile(out + "/cases/" + victim.name + "/case.json");
  EXPECT_EQ(meta["status"], "failed");
  EXPECT_FALSE(fs::exists(out + "/cases/" + victim.name + "/report.json"));
  // the same process goes on: the case runs again, to completion
  EXPECT_EQ(ff::runStudyCaseInChild(s, victim, out, true).status, ff::CaseStatus::Converged);
  fs::remove_all(dir);
}

TEST(CaseProcess, IsolatedStudyGivesTheSameSummaryAsInProcess) {
  const std::string dir = fftest::freshTestDir("case_process");
  const ff::Study s = ff::loadStudy(fftest::writeSmallStudy(dir));
  ff::StudyOptions o;
  o.jobs = 2;
  ff::runStudy(s, dir + "/here", o);
  o.isolate = true;
  const ff::StudyRunResult r = ff::runStudy(s, dir + "/isolated", o);
  EXPECT_EQ(r.failed, 1);
  EXPECT_EQ(r.skipped, 0);
  const json a = ff::readJsonFile(dir + "/here/summary.json"), b = ff::readJsonFile(dir + "/isolated/summary.json");
  ASSERT_EQ(a["cases"].size(), b["cases"].size());
  for (size_t k = 0; k < a["cases"].size(); ++k) EXPECT_EQ(withoutSeconds(a["cases"][k]), withoutSeconds(b["cases"][k]));
  EXPECT_EQ(ff::runStudy(s, dir + "/isolated", o).skipped, static_cast<int>(s.cases.size()) - 1);
  fs::remove_all(dir);
}

}  // namespace
