// readDxfShapes: the entities of a good file, and the malformed counts that crash Debian's
// dxflib 3.26 refused before it sees them, however the lines are laid out.
#include "formfinding/plan/dxf_reader.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "formfinding/base/error.h"

namespace {

std::string writeDxf(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / "ff_dxf_reader_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

const std::string kHead = "0\nSECTION\n2\nENTITIES\n0\nLWPOLYLINE\n";
const std::string kSquare = "70\n1\n10\n0\n20\n0\n42\n0.5\n10\n2\n20\n0\n10\n2\n20\n2\n10\n0\n20\n2\n";
const std::string kTail = "0\nENDSEC\n0\nEOF\n";

std::string errorOf(const std::string& path) {
  try {
    ff::readDxfShapes(path);
  } catch (const ff::Error& e) {
    return e.what();
  }
  return "";
}

TEST(DxfReader, ReadsPolylinesCirclesAndCountsOtherEntities) {
  const std::string text = kHead + "8\n0\n90\n4\n" + kSquare +
                           "0\nCIRCLE\n8\n0\n10\n5\n20\n6\n40\n1.5\n0\nLINE\n8\n0\n10\n0\n20\n0\n11\n1\n21\n1\n" + kTail;
  const ff::DxfShapes s = ff::readDxfShapes(writeDxf("good.dxf", text));
  ASSERT_EQ(s.polylines.size(), 1u);
  const auto& p = s.polylines[0];
  EXPECT_TRUE(p.closed);
  ASSERT_EQ(p.points.size(), 4u);
  EXPECT_EQ(p.points[2], Eigen::Vector2d(2, 2));
  EXPECT_EQ(p.bulges[0], 0.5);
  EXPECT_EQ(p.bulges[1], 0.0);
  ASSERT_EQ(s.circles.size(), 1u);
  EXPECT_EQ(s.circles[0].centre, Eigen::Vector2d(5, 6));
  EXPECT_EQ(s.circles[0].radius, 1.5);
  EXPECT_EQ(s.other_entities, 1);
}

TEST(DxfReader, ReadsManyVertices) {  // more than a pipe buffer of answer
  std::string text = kHead + "8\n0\n90\n20000\n70\n1\n";
  for (int i = 0; i < 20000; ++i) text += "10\n" + std::to_string(i) + "\n20\n" + std::to_string(i % 7) + "\n";
  const ff::DxfShapes s = ff::readDxfShapes(writeDxf("many.dxf", text + kTail));
  ASSERT_EQ(s.polylines.size(), 1u);
  ASSERT_EQ(s.polylines[0].points.size(), 20000u);
  EXPECT_EQ(s.polylines[0].points[19999], Eigen::Vector2d(19999, 19999 % 7));
}

TEST(DxfReader, RefusesAVertexCountDxflibWouldOverflowOn) {
  // dxflib truncates 4999999999999998 to the int 937459710 and allocates 4x that: overflow.
  const std::string e = errorOf(writeDxf("huge.dxf", kHead + "8\n0\n90\n4999999999999998\n" + kSquare + kTail));
  EXPECT_NE(e.find("line 10"), std::string::npos) << e;
  EXPECT_NE(e.find("group 90"), std::string::npos) << e;
  EXPECT_NE(e.find("4999999999999998"), std::string::npos) << e;
}

TEST(DxfReader, FindsACountHiddenBehindALongLine) {
  // dxflib reads lines in pieces of 1023 bytes: the "90" after 1023 bytes of layer name is a group
  // code to it, and the next line the count (a line-by-line reader pairs them differently).
  const std::string text = kHead + "8\n" + std::string(1023, 'A') + "90\n1234567890\n" + kSquare + kTail;
  const std::string e = errorOf(writeDxf("hidden.dxf", text));
  EXPECT_NE(e.find("line 9"), std::string::npos) << e;
  EXPECT_NE(e.find("1234567890"), std::string::npos) << e;
}

TEST(DxfReader, LargeGroup90ValuesOutsideAPolylineAreData) {
  // An XRECORD's group 90 is any 32-bit integer; dxflib allocates nothing for it.
  const std::string text = "0\nSECTION\n2\nOBJECTS\n0\nXRECORD\n5\n1F\n90\n2000000000\n0\nENDSEC\n0\nSECTION\n2\nENTITIES\n0\nLWPOLYLINE\n8\n0\n90\n4\n" +
                           kSquare + kTail;
  EXPECT_EQ(ff::readDxfShapes(writeDxf("xrecord.dxf", text)).polylines.size(), 1u);
}

TEST(DxfReader, RefusesHugeSplineCounts) {
  const std::string text = "0\nSECTION\n2\nENTITIES\n0\nSPLINE\n8\n0\n73\n900000000\n" + kTail;
  EXPECT_NE(errorOf(writeDxf("spline.dxf", text)).find("SPLINE element count (group 73)"), std::string::npos);
}

TEST(DxfReader, MissingFileNamesIt) {
  const std::string e = errorOf("/nonexistent/plan.dxf");
  EXPECT_NE(e.find("cannot open DXF /nonexistent/plan.dxf"), std::string::npos) << e;
}

}  // namespace
