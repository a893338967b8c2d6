#include "formfinding/base/run_program.h"

#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>

#include "support/test_files.h"

namespace {

TEST(RunProgram, FindProgramLooksUpPathAndChecksExplicitPaths) {
  const auto sh = ff::findProgram("sh");
  ASSERT_TRUE(sh.has_value());
  EXPECT_TRUE(std::filesystem::path(*sh).is_absolute()) << *sh;
  EXPECT_EQ(ff::findProgram("/bin/sh"), std::optional<std::string>("/bin/sh"));
  EXPECT_FALSE(ff::findProgram("ff-no-such-program-on-path").has_value());
  EXPECT_FALSE(ff::findProgram("").has_value());
  const std::string dir = fftest::freshTestDir("run_program");
  const std::string plain = fftest::writeTestFile(dir, "not-executable", "#!/bin/sh\n");
  EXPECT_FALSE(ff::findProgram(plain).has_value());  // a file without x permission
  EXPECT_FALSE(ff::findProgram(dir).has_value());    // a folder
  std::filesystem::remove_all(dir);
}

TEST(RunProgram, ReturnsExitStatusAndBothStreams) {
  const ff::ProgramResult r = ff::runProgram({"sh", "-c", "echo out; echo err >&2; exit 3"});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(r.signal, 0);
  EXPECT_EQ(r.out, "out\n");
  EXPECT_EQ(r.err, "err\n");
  const ff::ProgramResult ok = ff::runProgram({"true"});
  EXPECT_EQ(ok.exit_code, 0);
  EXPECT_TRUE(ok.out.empty() && ok.err.empty());
}

TEST(RunProgram, ReadsLargeOutputOnBothStreamsAndGivesNoInput) {
  // 2 MB on each stream: more than a pipe holds, so both must be drained while the child runs.
  const ff::ProgramResult r =
      ff::runProgram({"sh", "-c", "head -c 2000000 /dev/zero | tr '\\0' a; head -c 2000000 /dev/zero | tr '\\0' b >&2"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out.size(), 2000000u);
  EXPECT_EQ(r.err.size(), 2000000u);
  EXPECT_EQ(r.out.find_first_not_of('a'), std::string::npos);
  const ff::ProgramResult in = ff::runProgram({"cat"});  // stdin is /dev/null: cat ends at once
  EXPECT_EQ(in.exit_code, 0);
  EXPECT_TRUE(in.out.empty());
}

TEST(RunProgram, ReportsTheSignalThatEndedTheProgram) {
  const ff::ProgramResult r = ff::runProgram({"sh", "-c", "kill -TERM $$"});
  EXPECT_EQ(r.exit_code, -1);
  EXPECT_EQ(r.signal, SIGTERM);
}

TEST(RunProgram, AProgramThatCannotStartIsAnError) {
  fftest::expectError([] { ff::runProgram({"ff-no-such-program-on-path", "x"}); },
                      {"ff-no-such-program-on-path", "not found on PATH"});
  fftest::expectError([] { ff::runProgram({}); }, {"no program"});
}

}  // namespace
