// formfind study --slurm without a Slurm cluster: the plan, the job scripts (run here with bash as
// Slurm would run them, task by task), and the submission against stand-ins for sbatch and squeue.
// tests/cli/study_slurm_cli.sh runs the same on real slurmctld/slurmd daemons.
#include "formfinding/study/slurm_array.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "formfinding/base/atomic_file.h"
#include "formfinding/base/json_file.h"
#include "formfinding/base/run_program.h"
#include "formfinding/study/study_file.h"
#include "support/small_study.h"
#include "support/test_files.h"

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

ff::SlurmArrayOptions options(int shards) {
  ff::SlurmArrayOptions o;
  o.shards = shards;
  o.formfind = FF_FORMFIND;
  return o;
}

json withoutSeconds(json row) {
  row.erase("seconds");
  return row;
}

// Prepends a folder of stand-in programs to PATH for the test's lifetime.
class FakeCommands {
 public:
  explicit FakeCommands(const std::string& dir, bool keep_path = true) : dir_(dir) {
    old_ = std::getenv("PATH") ? std::getenv("PATH") : "";
    fs::create_directories(dir);
    ::setenv("PATH", (keep_path ? dir + ":" + old_ : dir).c_str(), 1);
  }
  ~FakeCommands() { ::setenv("PATH", old_.c_str(), 1); }
  void add(const std::string& name, const std::string& body) const {
    const std::string path = fftest::writeTestFile(dir_, name, "#!/bin/sh\n" + body);
    ::chmod(path.c_str(), 0755);
  }
  FakeCommands(const FakeCommands&) = delete;
  FakeCommands& operator=(const FakeCommands&) = delete;

 private:
  std::string dir_, old_;
};

TEST(SlurmArray, ArrayListsAreSlurmRanges) {
  EXPECT_EQ(ff::slurmArrayList({}), "");
  EXPECT_EQ(ff::slurmArrayList({1}), "1");
  EXPECT_EQ(ff::slurmArrayList({0, 1, 2}), "0-2");
  EXPECT_EQ(ff::slurmArrayList({0, 3, 4, 5}), "0,3-5");
  EXPECT_EQ(ff::slurmArrayList({0, 2, 4, 5}), "0,2,4-5");
}

TEST(SlurmArray, BadOptionsAreRefusedInOneLine) {
  const std::string dir = fftest::freshTestDir("slurm_array");
  const ff::Study s = ff::loadStudy(fftest::writeSmallStudy(dir));  // 8 cases
  fftest::expectError([&] { options(9).validate(s); }, {"--shards 9", "8 case(s)"});
  fftest::expectError([&] { options(-1).validate(s); }, {"--shards"});
  ff::Study unnamed = s;
  unnamed.path.clear();
  fftest::expectError([&] { options(2).validate(unnamed); }, {"study file"});
  ff::SlurmArrayOptions relative = options(2);
  relative.formfind = "formfind";
  fftest::expectError([&] { relative.validate(s); }, {"absolute path"});
  for (const char* own : {"--array=0-3", "-a 0-3", "--dependency=afterok:1", "--parsable", "--wrap=true", "-d singleton"}) {
    ff::SlurmArrayOptions o = options(2);
    o.sbatch_options = std::string("--time=5 ") + own;
    fftest::expectError([&] { o.validate(s); }, {"must not set"});
  }
  ff::SlurmArrayOptions quote = options(2);
  quote.sbatch_options = "--comment='open";
  fftest::expectError([&] { quote.validate(s); }, {"unbalanced"});
  ff::SlurmArrayOptions word = options(2);
  word.sbatch_options = "short --time=5";
  fftest::expectError([&] { word.validate(s); }, {"must start with an sbatch option"});
  fs::remove_all(dir);
}

TEST(SlurmArray, ScriptsRunOneShardPerTaskAndMergeAfter) {
  const std::string dir = fftest::freshTestDir("slurm_array");
  const ff::Study s = ff::loadStudy(fftest::writeSmallStudy(dir));
  ff::SlurmArrayOptions o = options(3);
  o.sbatch_options = "--partition=short --time 30 -A proj --comment=\"two words\"";
  const std::string out = dir + "/out";
  const ff::SlurmArrayPlan plan = ff::planSlurmArray(s, out, o);
  EXPECT_EQ(plan.shard_count, 3);
  EXPECT_EQ(plan.pending_shards, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(plan.pending_cases, 8);
  EXPECT_TRUE(plan.completed.empty());
  EXPECT_EQ(plan.sbatch_lines,
            (std::vector<std::string>{"--partition=short", "--time 30", "-A proj", "--comment=\"two words\""}));
  EXPECT_FALSE(fs::exists(out));  // planning reads, writes nothing

  const std::string array = ff::slurmArrayScript(s, out, o, plan), merge = ff::slurmMergeScript(s, out, o, plan);
  EXPECT_EQ(array.rfind("#!/bin/bash\n", 0), 0u);
  for (const std::string& line : {std::string("#SBATCH --array=0-2\n"), std::string("#SBATCH --partition=short\n"),
                                  std::string("#SBATCH -A proj\n"), std::string("--shard \"$SLURM_ARRAY_TASK_ID/3\""),
                                  std::string("--isolate"), std::string("'" + s.path + "'"),
                                  std::string("--jobs \"${SLURM_CPUS_PER_TASK:-1}\"")})
    EXPECT_NE(array.find(line), std::string::npos) << line << " not in\n" << array;
  EXPECT_EQ(array.find("--no-resume"), std::string::npos);
  EXPECT_EQ(merge.find("--array"), std::string::npos);
  EXPECT_NE(merge.find("study --merge"), std::string::npos);
  EXPECT_NE(merge.find("#SBATCH --time 30\n"), std::string::npos);

  // Slurm's part, by hand: each task with its SLURM_ARRAY_TASK_ID, then the merge.
  ff::writeSlurmScripts(s, out, o, plan);
  for (int k : plan.pending_shards) {
    const ff::ProgramResult r = ff::runProgram(
        {"env", "SLURM_ARRAY_TASK_ID=" + std::to_string(k), "bash", out + "/slurm/study.sbatch"});
    ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
    EXPECT_TRUE(fs::exists(out + "/slurm/shards/" + std::to_string(k) + "/summary.json"));
  }
  const ff::ProgramResult m = ff::runProgram({"bash", out + "/slurm/merge.sbatch"});
  ASSERT_EQ(m.exit_code, 0) << m.out << m.err;
  EXPECT_NE(m.out.find("8 of 8 case(s)"), std::string::npos) << m.out;

  ff::StudyOptions one;
  one.jobs = 1;
  ff::runStudy(s, dir + "/jobs1", one);
  const json a = ff::readJsonFile(out + "/summary.json"), b = ff::readJsonFile(dir + "/jobs1/summary.json");
  ASSERT_EQ(a["cases"].size(), b["cases"].size());
  for (size_t k = 0; k < a["cases"].size(); ++k) EXPECT_EQ(withoutSeconds(a["cases"][k]), withoutSeconds(b["cases"][k]));

  // Everything is complete now but the failed case: only its shard is pending.
  const ff::SlurmArrayPlan again = ff::planSlurmArray(s, out, o);
  const int failed_shard = 1 % 3;  // "infeasible_H" is case #1
  EXPECT_EQ(again.pending_shards, std::vector<int>{failed_shard});
  EXPECT_EQ(again.pending_cases, 1);
  EXPECT_EQ(again.completed.size(), 7u);
  EXPECT_NE(ff::slurmArrayScript(s, out, o, again).find("#SBATCH --array=1\n"), std::string::npos);
  ff::SlurmArrayOptions fresh = o;
  fresh.resume = false;
  const ff::SlurmArrayPlan all = ff::planSlurmArray(s, out, fresh);
  EXPECT_EQ(all.pending_shards.size(), 3u);
  EXPECT_NE(ff::slurmArrayScript(s, out, fresh, all).find("--no-resume"), std::string::npos);
  fs::remove_all(dir);
}

TEST(SlurmArray, SubmissionChainsTheMergeAfterTheArrayAndReportsRefusals) {
  const std::string dir = fftest::freshTestDir("slurm_array");
  const ff::Study s = ff::loadStudy(fftest::writeSmallStudy(dir));
  const std::string out = dir + "/out", bin = dir + "/bin";
  const ff::SlurmArrayOptions o = options(4);
  {
    FakeCommands empty(dir + "/empty", /*keep_path=*/false);
    fftest::expectError([&] { ff::submitSlurmArray(s, out, o, ff::planSlurmArray(s, out, o)); },
                        {"--slurm needs sbatch", "not on PATH"});
    EXPECT_FALSE(fs::exists(out));
  }
  FakeCommands fake(bin);
  fake.add("sbatch", "echo \"$@\" >> " + bin + "/calls\necho $((100 + $(wc -l < " + bin + "/calls)))\n");
  fake.add("squeue", "cat " + bin + "/queue 2>/dev/null\n");
  const ff::SlurmSubmission jobs = ff::submitSlurmArray(s, out, o, ff::planSlurmArray(s, out, o));
  EXPECT_EQ(jobs.array_job, "101");
  EXPECT_EQ(jobs.merge_job, "102");
  std::ifstream calls(bin + "/calls");
  std::string first, second;
  std::getline(calls, first);
  std::getline(calls, second);
  EXPECT_EQ(first, "--parsable " + out + "/slurm/study.sbatch");
  EXPECT_EQ(second, "--parsable --dependency=afterany:101 " + out + "/slurm/merge.sbatch");
  EXPECT_EQ(ff::readJsonFile(out + "/slurm/jobs.json"), (json{{"array_job", "101"}, {"merge_job", "102"}}));
  EXPECT_TRUE(fs::is_directory(out + "/cases"));

  // While a job of that submission is queued, another is refused.
  fftest::writeTestFile(bin, "queue", "102\n");
  fftest::expectError([&] { ff::submitSlurmArray(s, out, o, ff::planSlurmArray(s, out, o)); },
                      {"still queued or running", "101,102"});
  fs::remove(bin + "/queue");

  // sbatch's own refusal, in one line.
  fake.add("sbatch", "echo 'sbatch: error: invalid partition specified: nope' >&2\necho 'sbatch: error: Batch job "
                     "submission failed' >&2\nexit 1\n");
  fftest::expectError([&] { ff::submitSlurmArray(s, out, o, ff::planSlurmArray(s, out, o)); },
                      {"sbatch refused", "study.sbatch", "invalid partition specified: nope"});
  fs::remove_all(dir);
}

TEST(SlurmArray, ACompleteStudySubmitsOnlyTheMergeWithItsShardSummaries) {
  const std::string dir = fftest::freshTestDir("slurm_array");
  const ff::Study s = ff::loadStudy(fftest::writeSmallStudy(dir, "small", "[1.0, 2.0, 3.0]", "[1.0]"));
  const std::string out = dir + "/out", bin = dir + "/bin";
  ff::runStudy(s, out);
  // the failed case is pending forever; take it out of the study for this test
  ff::Study ok = s;
  ok.cases.erase(ok.cases.begin() + 1);
  for (size_t k = 0; k < ok.cases.size(); ++k) ok.cases[k].index = static_cast<int>(k);
  ff::prepareOutputFolder(out + "/cases");
  const ff::SlurmArrayOptions o = options(2);
  const ff::SlurmArrayPlan plan = ff::planSlurmArray(ok, out, o);
  EXPECT_TRUE(plan.pending_shards.empty());
  EXPECT_EQ(plan.completed.size(), ok.cases.size());
  FakeCommands fake(bin);
  fake.add("sbatch", "echo \"$@\" >> " + bin + "/calls\necho 7\n");
  const ff::SlurmSubmission jobs = ff::submitSlurmArray(ok, out, o, plan);
  EXPECT_EQ(jobs.array_job, "");
  EXPECT_EQ(jobs.merge_job, "7");
  std::ifstream calls(bin + "/calls");
  std::string only;
  std::getline(calls, only);
  EXPECT_EQ(only, "--parsable " + out + "/slurm/merge.sbatch");
  for (int k = 0; k < 2; ++k) {
    const json shard = ff::readJsonFile(out + "/slurm/shards/" + std::to_string(k) + "/summary.json");
    for (const auto& row : shard["cases"]) EXPECT_EQ(row["index"].get<int>() % 2, k);
  }
  fs::remove_all(dir);
}

}  // namespace
