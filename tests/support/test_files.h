#pragma once
// Small helpers of the tests that read and write files: a fresh folder per test, a file with given
// bytes, and the check that a call fails with a one-line ff::Error.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "formfinding/base/error.h"

namespace fftest {

// A new, empty folder under the system's temporary folder, named after `prefix`, the process and
// the running test (a counter keeps several folders of one test apart).
inline std::string freshTestDir(const std::string& prefix) {
  static int counter = 0;
  const auto* info = testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      (prefix + "_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) + "_" + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

// Writes `content` (any bytes) to dir/name and returns that path.
inline std::string writeTestFile(const std::string& dir, const std::string& name, const std::string& content) {
  const std::string path = dir + "/" + name;
  std::ofstream out(path, std::ios::binary);
  out.write(content.data(), static_cast<std::streamsize>(content.size()));
  return path;
}

// Runs f, expects an ff::Error whose single-line message contains every one of `words`.
template <class F>
void expectError(F&& f, const std::vector<std::string>& words) {
  try {
    f();
    ADD_FAILURE() << "no ff::Error thrown; expected one mentioning '" << words.front() << "'";
  } catch (const ff::Error& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.find('\n'), std::string::npos) << "message is not one line: " << message;
    for (const auto& w : words) EXPECT_NE(message.find(w), std::string::npos) << "'" << w << "' not in: " << message;
  }
}

}  // namespace fftest
