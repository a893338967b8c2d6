// AtomicFileSet (formfinding/atomic_file_set.h): staged files are invisible until commit(),
// removals happen only in commit(), staged() finds a file before its commit, a path written twice
// is refused, and a failing writer removes everything staged.
#include "formfinding/base/atomic_file_set.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>

#include "formfinding/base/atomic_file.h"
#include "formfinding/base/error.h"

namespace fs = std::filesystem;

namespace {

class AtomicFileSetTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("ff_atomic_file_set_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  void put(const std::string& name, const std::string& text) const { std::ofstream(path(name)) << text; }
  std::string get(const std::string& name) const {
    std::ifstream in(path(name));
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  int files() const { return static_cast<int>(std::distance(fs::directory_iterator(dir_), fs::directory_iterator())); }
  // Stages name with the given text through writeFileAtomically, as the result writers do.
  void stage(ff::AtomicFileSet& set, const std::string& name, const std::string& text) const {
    set.write(path(name), [&](const std::string& staging) {
      ff::writeFileAtomically(staging, [&](std::ostream& s) { s << text; });
    });
  }

  fs::path dir_;
};

TEST_F(AtomicFileSetTest, CommitReplacesAndRemovesTogether) {
  put("a.obj", "old a");
  put("stale.csv", "old stale");
  ff::AtomicFileSet set;
  stage(set, "a.obj", "new a");
  stage(set, "b.csv", "new b");
  set.remove(path("stale.csv"));
  set.remove(path("never_there.csv"));  // a missing file is not an error
  // Before the commit nothing is visible and nothing is removed.
  EXPECT_EQ(get("a.obj"), "old a");
  EXPECT_FALSE(fs::exists(path("b.csv")));
  EXPECT_TRUE(fs::exists(path("stale.csv")));
  // staged() finds the new file under a differently spelled final path, and nothing else.
  const std::string staged_a = set.staged(dir_.string() + "//./a.obj");
  ASSERT_FALSE(staged_a.empty());
  EXPECT_EQ(fs::path(staged_a).extension(), ".obj");  // extension kept for dispatching writers
  EXPECT_EQ(get(fs::path(staged_a).filename().string()), "new a");
  EXPECT_EQ(set.staged(path("stale.csv")), "");
  set.commit();
  EXPECT_EQ(get("a.obj"), "new a");
  EXPECT_EQ(get("b.csv"), "new b");
  EXPECT_FALSE(fs::exists(path("stale.csv")));
  EXPECT_EQ(files(), 2);  // no staging file left
  EXPECT_EQ(set.staged(path("a.obj")), "");
}

TEST_F(AtomicFileSetTest, NoCommitChangesNothing) {
  put("a.obj", "old a");
  put("stale.csv", "old stale");
  {
    ff::AtomicFileSet set;
    stage(set, "a.obj", "new a");
    set.remove(path("stale.csv"));
  }
  EXPECT_EQ(get("a.obj"), "old a");
  EXPECT_EQ(get("stale.csv"), "old stale");
  EXPECT_EQ(files(), 2);
}

TEST_F(AtomicFileSetTest, WriterFailureRemovesEverythingStagedAndNamesTheFinalFile) {
  put("a.obj", "old a");
  ff::AtomicFileSet set;
  stage(set, "a.obj", "new a");
  std::string message;
  try {
    set.write(path("b.step"), [](const std::string& staging) {
      std::ofstream(staging) << "partial";
      throw ff::Error("cannot write " + staging + ": disk full");
    });
  } catch (const ff::Error& e) {
    message = e.what();
  }
  EXPECT_EQ(message, "cannot write " + path("b.step") + ": disk full");
  EXPECT_EQ(set.staged(path("a.obj")), "");
  EXPECT_EQ(get("a.obj"), "old a");
  EXPECT_EQ(files(), 1);
}

TEST_F(AtomicFileSetTest, AFileWrittenTwiceIsRefused) {
  put("a.obj", "old a");
  ff::AtomicFileSet set;
  stage(set, "a.obj", "new a");
  bool called = false;
  EXPECT_THROW(set.write(dir_.string() + "/./a.obj", [&](const std::string&) { called = true; }), ff::Error);
  EXPECT_FALSE(called);
  EXPECT_EQ(get("a.obj"), "old a");
  EXPECT_EQ(files(), 1);
}

TEST_F(AtomicFileSetTest, AWrittenFileIsNotRemoved) {
  ff::AtomicFileSet set;
  set.remove(path("a.obj"));
  stage(set, "a.obj", "new a");
  set.commit();
  EXPECT_EQ(get("a.obj"), "new a");
}

}  // namespace
