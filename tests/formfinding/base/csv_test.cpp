// The strict CSV reader, per-vertex value files, round-trippable number formatting and the writer.
#include "formfinding/base/csv.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

#include "formfinding/base/error.h"
#include "support/test_files.h"

namespace {

namespace fs = std::filesystem;

std::string freshDir() { return fftest::freshTestDir("ff_csv"); }

using fftest::expectError;
using fftest::writeTestFile;

TEST(CsvRead, TrimsSkipsBlankLinesAndCountsLines) {
  const std::string dir = freshDir();
  const std::string path = writeTestFile(dir, "t.csv",
                                     "# a comment before the header\r\n"
                                     " id , value ,note\r\n"
                                     "\r\n"
                                     "0, 1.5 ,a b\r\n"
                                     "   \n"
                                     "1,-2e-3,\n"
                                     "2,+7,x");
  const ff::CsvTable t = ff::readCsv(path);
  EXPECT_EQ(t.path, path);
  ASSERT_EQ(t.header, (std::vector<std::string>{"id", "value", "note"}));
  ASSERT_EQ(t.rows.size(), 3u);
  EXPECT_EQ(t.line_numbers, (std::vector<int>{4, 6, 7}));
  EXPECT_EQ(t.rows[0][2], "a b");
  EXPECT_EQ(t.rows[1][2], "");
  const int v = t.column("value");
  EXPECT_EQ(v, 1);
  EXPECT_EQ(t.number(0, v), 1.5);
  EXPECT_EQ(t.number(1, v), -2e-3);
  EXPECT_EQ(t.number(2, v), 7.0);
  EXPECT_EQ(t.integer(2, t.column("id")), 2);
  EXPECT_EQ(t.integer(2, v), 7);
}

TEST(CsvRead, HeaderOnlyGivesNoRows) {
  const std::string dir = freshDir();
  const ff::CsvTable t = ff::readCsv(writeTestFile(dir, "h.csv", "id,value\n\n"));
  EXPECT_EQ(t.header.size(), 2u);
  EXPECT_TRUE(t.rows.empty());
}

TEST(CsvErrors, FileAndShapeErrors) {
  const std::string dir = freshDir();
  expectError([&] { ff::readCsv(dir + "/missing.csv"); }, {"missing.csv", "no such file"});
  expectError([&] { ff::readCsv(writeTestFile(dir, "empty.csv", "")); }, {"empty.csv", "empty"});
  expectError([&] { ff::readCsv(writeTestFile(dir, "blank.csv", "\n \r\n# only a comment\n")); }, {"blank.csv", "empty"});
  expectError([&] { ff::readCsv(dir); }, {"folder"});
  expectError([&] { ff::readCsv(writeTestFile(dir, "fields.csv", "id,value\n0,1\n1,2,3\n")); },
              {"fields.csv:3:", "3 fields", "'id,value' has 2"});
  expectError([&] { ff::readCsv(writeTestFile(dir, "few.csv", "id,value\n0\n")); }, {"few.csv:2:", "1 fields"});
  expectError([&] { ff::readCsv(writeTestFile(dir, "dup.csv", "id,id\n")); }, {"dup.csv:1:", "'id' appears twice"});
  expectError([&] { ff::readCsv(writeTestFile(dir, "noname.csv", "id,,value\n")); }, {"noname.csv:1:", "column 2", "no name"});
}

TEST(CsvErrors, ColumnAndNumberErrors) {
  const std::string dir = freshDir();
  const std::string path =
      writeTestFile(dir, "n.csv", "id,value\n0,1.5x\n1,nan\n2,inf\n3,\n4,1e999\n5,1.0\n6,0x10\n7,1,5\n");
  // The last line has 3 fields: the file is rejected as a whole.
  expectError([&] { ff::readCsv(path); }, {"n.csv:9:"});
  const ff::CsvTable t = ff::readCsv(writeTestFile(dir, "m.csv", "id,value\n0,1.5x\n1,nan\n2,-inf\n3,\n4,1e999\n5,1.0\n6,0x10\n"));
  expectError([&] { t.column("load"); }, {"m.csv", "no column 'load'", "'id,value'"});
  expectError([&] { t.number(0, 1); }, {"m.csv:2:", "column value", "'1.5x' is not a number"});
  expectError([&] { t.number(1, 1); }, {"m.csv:3:", "column value", "not a finite number"});
  expectError([&] { t.number(2, 1); }, {"m.csv:4:", "not a finite number"});
  expectError([&] { t.number(3, 1); }, {"m.csv:5:", "empty field"});
  expectError([&] { t.number(4, 1); }, {"m.csv:6:", "out of the range"});
  EXPECT_EQ(t.number(5, 1), 1.0);
  expectError([&] { t.integer(5, 1); }, {"m.csv:7:", "'1.0' is not an integer"});
  expectError([&] { t.number(6, 1); }, {"m.csv:8:", "not a number"});
  expectError([&] { t.integer(0, 1); }, {"m.csv:2:", "not an integer"});
}

TEST(CsvVertexValues, ReadsValuesInAnyOrder) {
  const std::string dir = freshDir();
  const std::string path = writeTestFile(dir, "loads.csv", "load,id\n3.5,2\n1,0\n-2,1\n");
  const Eigen::VectorXd v = ff::readVertexValues(path, "load", 3);
  EXPECT_EQ(v, Eigen::Vector3d(1, -2, 3.5));
  const Eigen::VectorXd partial = ff::readVertexValues(path, "load", 5, false);
  EXPECT_EQ(partial.size(), 5);
  EXPECT_EQ(partial[2], 3.5);
  EXPECT_TRUE(std::isnan(partial[3]) && std::isnan(partial[4]));
}

TEST(CsvVertexValues, Errors) {
  const std::string dir = freshDir();
  std::string nine = "id,value\n";
  for (int i = 0; i < 10; ++i)
    if (i != 7) nine += std::to_string(i) + ",1\n";
  const std::string p9 = writeTestFile(dir, "nine.csv", nine);
  expectError([&] { ff::readVertexValues(p9, "value", 10); },
              {p9 + " has 9 rows but the mesh has 10 vertices: vertex 7 has no value"});
  expectError([&] { ff::readVertexValues(p9, "weight", 10); }, {"no column 'weight'", "'id,value'"});
  expectError([&] { ff::readVertexValues(writeTestFile(dir, "noid.csv", "vertex,value\n0,1\n"), "value", 1); },
              {"no column 'id'"});
  expectError([&] { ff::readVertexValues(writeTestFile(dir, "range.csv", "id,value\n0,1\n3,1\n"), "value", 3); },
              {"range.csv:3:", "vertex id 3 is out of range", "3 vertices"});
  expectError([&] { ff::readVertexValues(writeTestFile(dir, "neg.csv", "id,value\n-1,1\n"), "value", 3); },
              {"neg.csv:2:", "vertex id -1 is out of range"});
  expectError([&] { ff::readVertexValues(writeTestFile(dir, "frac.csv", "id,value\n0.5,1\n"), "value", 3); },
              {"frac.csv:2:", "column id", "not an integer"});
  expectError([&] { ff::readVertexValues(writeTestFile(dir, "dup.csv", "id,value\n0,1\n1,2\n\n0,3\n"), "value", 2); },
              {"dup.csv:5:", "vertex 0 appears twice", "line 2"});
  expectError([&] { ff::readVertexValues(writeTestFile(dir, "nan.csv", "id,value\n0,1\n1,NaN\n"), "value", 2); },
              {"nan.csv:3:", "column value"});
}

TEST(CsvFormatDouble, RoundTripsBitwise) {
  std::mt19937_64 rng(42);
  std::vector<double> values = {0.0,
                                -0.0,
                                0.1,
                                1.0 / 3.0,
                                -2.5e-308,
                                std::numeric_limits<double>::denorm_min(),
                                std::numeric_limits<double>::max(),
                                std::numeric_limits<double>::min(),
                                123456789012345678.0};
  for (int i = 0; i < 10000; ++i) {
    const uint64_t bits = rng();
    double d;
    std::memcpy(&d, &bits, sizeof d);
    if (std::isfinite(d)) values.push_back(d);
  }
  for (double v : values) {
    const std::string text = ff::formatDouble(v);
    const double back = std::strtod(text.c_str(), nullptr);
    EXPECT_EQ(std::memcmp(&back, &v, sizeof v), 0) << text;
  }
  EXPECT_EQ(ff::formatDouble(0.5), "0.5");
  EXPECT_EQ(ff::formatDouble(1e300), "1.0000000000000001e+300");
  EXPECT_EQ(ff::formatDouble(std::nan("")), "nan");
  EXPECT_EQ(ff::formatDouble(-std::numeric_limits<double>::infinity()), "-inf");
}

TEST(CsvWriter, NumbersAsPrintfAndTextAsGiven) {
  std::ostringstream out;
  {
    ff::CsvWriter csv(out);
    csv.row("id", "x", "name");
    csv.row(7, 0.1, std::string("a b"));
    csv.row(-3L, 1e300, "z");
    csv.row(static_cast<Eigen::Index>(12), -0.0, "");
  }
  EXPECT_EQ(out.str(), "id,x,name\n7,0.10000000000000001,a b\n-3,1.0000000000000001e+300,z\n12,-0,\n");
}

TEST(CsvWriter, DoublesAreBytewiseThoseOfPercent17g) {
  std::mt19937_64 rng(7);
  std::vector<double> values = {0.0, -0.0, std::nan(""), -std::nan(""), std::numeric_limits<double>::infinity(),
                                -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::denorm_min(),
                                std::numeric_limits<double>::max(), 123456789012345678.0};
  for (int i = 0; i < 20000; ++i) {
    const uint64_t bits = rng();
    double d;
    std::memcpy(&d, &bits, sizeof d);
    values.push_back(d);
  }
  std::ostringstream out;
  std::string expected;
  {
    ff::CsvWriter csv(out);
    for (double v : values) {
      csv.row(1, v);
      char line[64];
      std::snprintf(line, sizeof line, "%d,%.17g\n", 1, v);
      expected += line;
    }
  }
  EXPECT_EQ(out.str(), expected);
}

TEST(CsvWriter, FlushesLargeTablesAndAtTheEnd) {
  std::ostringstream out;
  ff::CsvWriter csv(out);
  for (int i = 0; i < 300000; ++i) csv.row(i, i * 0.5, i * 0.25);
  EXPECT_GT(out.str().size(), 0u);  // flushed on the way
  csv.flush();
  const std::string text = out.str();
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 300000);
  const std::string last = "299999,149999.5,74999.75\n";
  EXPECT_EQ(text.substr(text.size() - last.size()), last);
}

TEST(CsvWriter, OtherSeparatorsJoinTheFields) {
  std::ostringstream out;
  {
    ff::CsvWriter obj(out, ' ');
    obj.row("# 2 vertices");
    obj.row("v", 0.1, -2.0, 3);
    obj.row("f", 1, 2, 3);
    obj.row(std::vector<std::string>{"a", "b"});
  }
  EXPECT_EQ(out.str(), "# 2 vertices\nv 0.10000000000000001 -2 3\nf 1 2 3\na b\n");
}

TEST(CsvWriter, RowsOfTextAndRfc4180Quoting) {
  EXPECT_EQ(ff::csvQuoted("plain"), "plain");
  EXPECT_EQ(ff::csvQuoted("a,b"), "\"a,b\"");
  EXPECT_EQ(ff::csvQuoted("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(ff::csvQuoted("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(ff::csvQuoted(""), "");
  std::ostringstream out;
  {
    ff::CsvWriter csv(out);
    csv.row(std::vector<std::string>{"a", ff::csvQuoted("b,c"), ""});
    csv.row(std::vector<std::string>{});
  }
  EXPECT_EQ(out.str(), "a,\"b,c\",\n\n");
}

}  // namespace
