// Reading and writing JSON files (json_file.h): one-line errors for every way a file can be unusable.
#include "formfinding/base/json_file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>

#include "formfinding/base/error.h"
#include "support/test_files.h"

namespace {

namespace fs = std::filesystem;

std::string freshDir() { return fftest::freshTestDir("ff_json"); }

using fftest::writeTestFile;

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ff::Error& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    return message;
  }
  ADD_FAILURE() << "no ff::Error";
  return "";
}

TEST(JsonFile, ReadsPlainAndOrdered) {
  const std::string dir = freshDir();
  const std::string path = writeTestFile(dir, "a.json", "{\"z\": 1, \"a\": [true, null, 2.5]}\n");
  const nlohmann::json j = ff::readJsonFile(path);
  EXPECT_EQ(j["z"], 1);
  EXPECT_EQ(j["a"][2], 2.5);
  const nlohmann::ordered_json o = ff::readOrderedJsonFile(path);
  EXPECT_EQ(o.begin().key(), "z");  // file order kept
}

TEST(JsonFile, OneLineErrorsNameTheFileAndTheProblem) {
  const std::string dir = freshDir();
  EXPECT_EQ(errorOf([&] { ff::readJsonFile(dir + "/missing.json", "project"); }),
            "cannot open project " + dir + "/missing.json: no such file");
  EXPECT_EQ(errorOf([&] { ff::readJsonFile(dir); }), "cannot open " + dir + ": it is a folder, not a file");
  const std::string broken = writeTestFile(dir, "broken.json", "{\"a\": 1,\n \"b\": }\n");
  const std::string message = errorOf([&] { ff::readOrderedJsonFile(broken, "study"); });
  EXPECT_EQ(message.rfind(broken + " is not valid JSON: parse error at line 2, column 7", 0), 0u) << message;
  EXPECT_EQ(message.find("[json.exception"), std::string::npos) << message;
  const std::string empty = writeTestFile(dir, "empty.json", "");
  EXPECT_NE(errorOf([&] { ff::readJsonFile(empty); }).find("line 1, column 1"), std::string::npos);
  const std::string huge = writeTestFile(dir, "huge.json", "[1e999]");
  EXPECT_NE(errorOf([&] { ff::readJsonFile(huge); }).find("is not valid JSON: number overflow"), std::string::npos);
  if (::geteuid() != 0) {  // root reads any file
    const std::string locked = writeTestFile(dir, "locked.json", "{}");
    fs::permissions(locked, fs::perms::none);
    EXPECT_EQ(errorOf([&] { ff::readJsonFile(locked, "outline"); }), "cannot open outline " + locked + ": not readable");
  }
}

TEST(JsonFile, WritesIndentedWithANewlineAndReadsBack) {
  const std::string dir = freshDir();
  const nlohmann::json j = {{"b", {1, 2}}, {"a", "x"}};
  ff::writeJsonFile(dir + "/out.json", j);
  std::ifstream in(dir + "/out.json");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, j.dump(2) + "\n");
  EXPECT_EQ(ff::readJsonFile(dir + "/out.json"), j);
  EXPECT_THROW(ff::writeJsonFile(dir + "/no/such/folder/out.json", j), ff::Error);
}

TEST(JsonFile, ErrorTextDropsOnlyNlohmannsTag) {
  EXPECT_EQ(ff::jsonErrorText("[json.exception.parse_error.101] parse error at line 1"), "parse error at line 1");
  EXPECT_EQ(ff::jsonErrorText("something [else] here"), "something [else] here");
}

}  // namespace
