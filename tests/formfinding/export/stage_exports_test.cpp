// stageExports (formfinding/export.h), as formfind solve uses it: the exports of a result that is
// not yet in its folder (read through readResultFolder(dir, locate)) are staged in the result's
// AtomicFileSet, appear only with its commit, are byte-identical to runExports on the finished
// folder, and a failing request leaves the folder as it was.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "formfinding/base/atomic_file_set.h"
#include "formfinding/base/error.h"
#include "formfinding/export/export.h"
#include "formfinding/io/result_folder_reader.h"
#include "tests/formfinding/export/result_folder_fixture.h"

namespace ff {
namespace {

namespace fs = std::filesystem;

std::string bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

ExportRequest request(ExportFormat format, const std::string& file, bool spheres = false, bool members = false) {
  ExportRequest r;
  r.options.format = format;
  r.options.spheres = spheres;
  r.options.members = members;
  r.file = file;
  return r;
}

// The result files of `src` as if staged for `out`: locate() reads them from src.
ResultFolder stagedResult(const std::string& out, const std::string& src, bool with_spheres) {
  return readResultFolder(out, [&, with_spheres](const std::string& name) {
    if (name == "spheres.csv" && !with_spheres) return std::string();
    const std::string p = src + "/" + name;
    return fs::is_regular_file(p) ? p : std::string();
  });
}

int fileCount(const std::string& dir) {
  return static_cast<int>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

TEST(StageExports, AppearWithTheCommitAndEqualRunExports) {
  const test::DomeMesh mesh = test::makeDome(4);
  const std::string src = test::freshDir("stage_src"), out = test::freshDir("stage_out");
  test::writeResultFolder(src, mesh.V, mesh.F, mesh.boundary, true);
  const std::vector<ExportRequest> requests = {
      request(ExportFormat::Obj, "mesh.obj"),  request(ExportFormat::Ply, "shell.ply"),
      request(ExportFormat::Stl, "shell.stl"), request(ExportFormat::Csv, "net.csv"),
      request(ExportFormat::Dxf, "shell.dxf", true, true), request(ExportFormat::Step, "shell.step", true)};
  const std::vector<std::string> reference = runExports(src, requests);

  const ResultFolder result = stagedResult(out, src, true);
  EXPECT_EQ(result.dir, out);
  ASSERT_TRUE(result.has_solve_data && result.has_spheres);
  AtomicFileSet files;
  const std::vector<std::string> staged = stageExports(files, result, requests);
  ASSERT_EQ(staged.size(), reference.size());  // csv: two files
  EXPECT_EQ(fileCount(out), static_cast<int>(staged.size()));  // the staging files only
  for (const std::string& f : staged) {
    EXPECT_FALSE(fs::exists(f)) << f << " visible before the commit";
    EXPECT_FALSE(files.staged(f).empty()) << f;
  }
  files.commit();
  EXPECT_EQ(fileCount(out), static_cast<int>(staged.size()));  // no staging file left
  for (size_t k = 0; k < staged.size(); ++k) {
    EXPECT_EQ(fs::path(staged[k]).filename(), fs::path(reference[k]).filename());
    ASSERT_TRUE(fs::is_regular_file(staged[k])) << staged[k];
    if (fs::path(staged[k]).extension() == ".step") {  // the STEP header has a time stamp
      EXPECT_GT(fs::file_size(staged[k]), 1000u);
      continue;
    }
    EXPECT_EQ(bytes(staged[k]), bytes(reference[k])) << staged[k];
  }
}

TEST(StageExports, AFailingRequestLeavesTheFolderAsItWas) {
  const test::DomeMesh mesh = test::makeDome(3);
  const std::string src = test::freshDir("stage_fail_src"), out = test::freshDir("stage_fail_out");
  test::writeResultFolder(src, mesh.V, mesh.F, mesh.boundary, false);
  { std::ofstream(out + "/mesh.obj") << "an earlier export\n"; }
  const ResultFolder result = stagedResult(out, src, false);
  for (const ExportRequest& bad : {request(ExportFormat::Stl, "no_such_folder/shell.stl"),
                                   request(ExportFormat::Dxf, "spheres.dxf", true)}) {  // no spheres staged
    std::string message;
    {
      AtomicFileSet files;
      try {
        stageExports(files, result, {request(ExportFormat::Obj, "mesh.obj"), request(ExportFormat::Csv, "net.csv"), bad});
      } catch (const Error& e) {
        message = e.what();
      }
    }
    EXPECT_NE(message.find(bad.file.substr(0, 8)), std::string::npos) << message;
    EXPECT_EQ(fileCount(out), 1) << message;
    EXPECT_EQ(bytes(out + "/mesh.obj"), "an earlier export\n");
  }
}

}  // namespace
}  // namespace ff
