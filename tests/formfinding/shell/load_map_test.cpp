// Vertex loads from intensities (load_map.h): consistent (hat function) loads, PNG load maps.
#include "formfinding/shell/load_map.h"

#include <gtest/gtest.h>
#include <png.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "formfinding/base/error.h"
#include "support/fixtures.h"

namespace {

namespace fs = std::filesystem;

std::string tempDir(const std::string& name) {
  const fs::path dir = fs::path(FF_BINARY_DIR) / "test_tmp" / ("load_map_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

// Writes a PNG straight with libpng (independent of the code under test). `samples` holds
// height rows of width * channels samples (8 or 16 bit values), channels from the colour type.
void writeRawPng(const std::string& path, int width, int height, int color_type, int bit_depth,
                 const std::vector<unsigned>& samples, const std::vector<png_color>& palette = {}) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    std::fclose(f);
    FAIL() << "libpng write failed";
  }
  png_init_io(png, f);
  png_set_IHDR(png, info, width, height, bit_depth, color_type, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  if (color_type == PNG_COLOR_TYPE_PALETTE) png_set_PLTE(png, info, palette.data(), static_cast<int>(palette.size()));
  png_write_info(png, info);
  const int channels = samples.size() / (size_t(width) * height);
  std::vector<png_byte> row(size_t(width) * channels * 2);
  for (int r = 0; r < height; ++r) {
    size_t k = 0;
    for (int i = 0; i < width * channels; ++i) {
      const unsigned v = samples[size_t(r) * width * channels + i];
      if (bit_depth == 16) {
        row[k++] = static_cast<png_byte>(v >> 8);
        row[k++] = static_cast<png_byte>(v & 0xff);
      } else {
        row[k++] = static_cast<png_byte>(v);
      }
    }
    png_write_row(png, row.data());
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  std::fclose(f);
}

double faceArea(const ff::TriMesh& m, ff::TriMesh::FaceHandle f, int ids[3]) {
  Eigen::Vector3d p[3];
  int k = 0;
  for (const auto& v : m.fv_range(f)) {
    ids[k] = v.idx();
    p[k++] = ff::toEigen(m.point(v));
  }
  return 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).norm();
}

TEST(LoadMap, UniformLoadIsOneThirdOfIncidentAreaAndSumsToQTimesArea) {
  for (const ff::TriMesh& mesh : {fftest::delaunayDisk(6), fftest::obtuseWithHole()}) {
    const double q = 2.5;
    const Eigen::VectorXd rho = ff::uniformVertexLoads(mesh, q);
    Eigen::VectorXd expected = Eigen::VectorXd::Zero(mesh.n_vertices());
    for (const auto& f : mesh.faces()) {
      int ids[3];
      const double a = faceArea(mesh, f, ids);
      for (int c = 0; c < 3; ++c) expected[ids[c]] += q * a / 3;
    }
    EXPECT_LT((rho - expected).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_NEAR(rho.sum(), q * ff::meshArea(mesh), 1e-12 * q * ff::meshArea(mesh));
    EXPECT_NEAR(ff::vertexAreaShares(mesh).sum(), ff::meshArea(mesh), 1e-12);
  }
}

TEST(LoadMap, LinearIntensityIntegratesExactly) {
  // For q linear over a triangle: integral of q psi_i = A/12 (2 q_i + q_j + q_k).
  const ff::TriMesh mesh = fftest::obtuseWithHole();
  auto q = [](double x, double y) { return 3.0 + 2.0 * x - 1.5 * y; };
  Eigen::VectorXd expected = Eigen::VectorXd::Zero(mesh.n_vertices());
  for (const auto& f : mesh.faces()) {
    int ids[3];
    const double a = faceArea(mesh, f, ids);
    double qv[3];
    for (int c = 0; c < 3; ++c) {
      const auto& p = mesh.point(mesh.vertex_handle(ids[c]));
      qv[c] = q(p[0], p[1]);
    }
    for (int c = 0; c < 3; ++c) expected[ids[c]] += a / 12 * (2 * qv[c] + qv[(c + 1) % 3] + qv[(c + 2) % 3]);
  }
  for (int n : {1, 2, 5}) {
    const Eigen::VectorXd rho = ff::integrateVertexLoads(mesh, q, n);
    EXPECT_LT((rho - expected).cwiseAbs().maxCoeff(), 1e-13 * expected.cwiseAbs().maxCoeff()) << "n = " << n;
  }
}

TEST(LoadMap, ConstantGreyImageGivesTheUniformLoad) {
  const std::string dir = tempDir("constant");
  const std::string path = dir + "/grey.png";
  writeRawPng(path, 7, 5, PNG_COLOR_TYPE_GRAY, 8, std::vector<unsigned>(35, 200));
  const ff::GreyImage image = ff::readGreyPng(path);
  ASSERT_EQ(image.width, 7);
  ASSERT_EQ(image.height, 5);
  for (double g : image.grey) EXPECT_DOUBLE_EQ(g, 200.0 / 255.0);
  const ff::TriMesh mesh = fftest::delaunayDisk(6);
  const double a = 1.0, b = 4.0, q = a + (b - a) * 200.0 / 255.0;
  const Eigen::VectorXd rho = ff::imageVertexLoads(mesh, image, a, b);
  const Eigen::VectorXd uniform = ff::uniformVertexLoads(mesh, q);
  EXPECT_LT((rho - uniform).cwiseAbs().maxCoeff(), 1e-13 * uniform.maxCoeff());
}

TEST(LoadMap, TopRowOfTheImageIsTheLargestY) {
  // Two colours, RGB: top half white, bottom half black. Vertices high in y carry "max" per area.
  const std::string dir = tempDir("orientation");
  const int W = 4, H = 8;
  std::vector<unsigned> rgb;
  for (int r = 0; r < H; ++r)
    for (int c = 0; c < W; ++c)
      for (int ch = 0; ch < 3; ++ch) rgb.push_back(r < H / 2 ? 255 : 0);
  writeRawPng(dir + "/two.png", W, H, PNG_COLOR_TYPE_RGB, 8, rgb);
  const ff::TriMesh mesh = fftest::delaunayDisk(10);
  const Eigen::VectorXd rho = ff::imageVertexLoads(mesh, ff::readGreyPng(dir + "/two.png"), 1.0, 5.0);
  const Eigen::VectorXd share = ff::vertexAreaShares(mesh);
  int top = 0, bottom = 0;
  for (const auto& v : mesh.vertices()) {
    const double y = mesh.point(v)[1], per_area = rho[v.idx()] / share[v.idx()];
    if (y > 0.5) {
      EXPECT_NEAR(per_area, 5.0, 1e-9) << "vertex " << v.idx() << " y = " << y;
      ++top;
    } else if (y < -0.5) {
      EXPECT_NEAR(per_area, 1.0, 1e-9) << "vertex " << v.idx() << " y = " << y;
      ++bottom;
    }
  }
  EXPECT_GT(top, 10);
  EXPECT_GT(bottom, 10);
}

TEST(LoadMap, ReadsEveryPngLayoutAsLuminance) {
  const std::string dir = tempDir("layouts");
  const double r = 0.2126, g = 0.7152, b = 0.0722;
  // RGB 8 bit: pure red, green, blue pixels.
  writeRawPng(dir + "/rgb.png", 3, 1, PNG_COLOR_TYPE_RGB, 8, {255, 0, 0, 0, 255, 0, 0, 0, 255});
  ff::GreyImage im = ff::readGreyPng(dir + "/rgb.png");
  EXPECT_NEAR(im.at(0, 0), r, 1e-12);
  EXPECT_NEAR(im.at(0, 1), g, 1e-12);
  EXPECT_NEAR(im.at(0, 2), b, 1e-12);
  // RGBA 8 bit: alpha is ignored.
  writeRawPng(dir + "/rgba.png", 2, 1, PNG_COLOR_TYPE_RGB_ALPHA, 8, {255, 255, 255, 0, 0, 255, 0, 128});
  im = ff::readGreyPng(dir + "/rgba.png");
  EXPECT_NEAR(im.at(0, 0), 1.0, 1e-12);
  EXPECT_NEAR(im.at(0, 1), g, 1e-12);
  // Grey 16 bit and grey + alpha.
  writeRawPng(dir + "/g16.png", 2, 1, PNG_COLOR_TYPE_GRAY, 16, {65535, 16384});
  im = ff::readGreyPng(dir + "/g16.png");
  EXPECT_NEAR(im.at(0, 0), 1.0, 1e-15);
  EXPECT_NEAR(im.at(0, 1), 16384.0 / 65535.0, 1e-15);
  writeRawPng(dir + "/ga.png", 2, 1, PNG_COLOR_TYPE_GRAY_ALPHA, 8, {51, 0, 102, 255});
  im = ff::readGreyPng(dir + "/ga.png");
  EXPECT_NEAR(im.at(0, 0), 0.2, 1e-12);
  EXPECT_NEAR(im.at(0, 1), 0.4, 1e-12);
  // RGB 16 bit.
  writeRawPng(dir + "/rgb16.png", 1, 1, PNG_COLOR_TYPE_RGB, 16, {65535, 0, 65535});
  EXPECT_NEAR(ff::readGreyPng(dir + "/rgb16.png").at(0, 0), r + b, 1e-12);
  // Palette.
  writeRawPng(dir + "/pal.png", 2, 2, PNG_COLOR_TYPE_PALETTE, 8, {0, 1, 1, 0}, {{0, 0, 0}, {0, 255, 0}});
  im = ff::readGreyPng(dir + "/pal.png");
  EXPECT_NEAR(im.at(0, 0), 0.0, 1e-12);
  EXPECT_NEAR(im.at(0, 1), g, 1e-12);
  EXPECT_NEAR(im.at(1, 0), g, 1e-12);
  // 1-bit grey: pixels packed into one byte, most significant bit first.
  writeRawPng(dir + "/g1.png", 2, 1, PNG_COLOR_TYPE_GRAY, 1, {128, 0});
  im = ff::readGreyPng(dir + "/g1.png");
  EXPECT_EQ(im.at(0, 0), 1.0);
  EXPECT_EQ(im.at(0, 1), 0.0);
}

TEST(LoadMap, WriteReadRoundTripsSixteenBit) {
  const std::string dir = tempDir("roundtrip");
  ff::GreyImage image;
  image.width = 5;
  image.height = 3;
  for (int i = 0; i < 15; ++i) image.grey.push_back(std::round(i / 14.0 * 65535) / 65535);
  ff::writeGreyPng(image, dir + "/a.png", 16);
  const ff::GreyImage back = ff::readGreyPng(dir + "/a.png");
  ASSERT_EQ(back.grey.size(), image.grey.size());
  for (size_t i = 0; i < image.grey.size(); ++i) EXPECT_NEAR(back.grey[i], image.grey[i], 1e-15);
}

TEST(LoadMap, ImageLoadsConvergeAndSumToTheIntegral) {
  // A smooth but non-linear map: the default quadrature must agree with a much finer one.
  const std::string dir = tempDir("converge");
  ff::GreyImage image;
  image.width = 64;
  image.height = 48;
  for (int r = 0; r < image.height; ++r)
    for (int c = 0; c < image.width; ++c)
      image.grey.push_back(0.5 + 0.5 * std::sin(0.3 * c) * std::cos(0.2 * r));
  const ff::TriMesh mesh = fftest::delaunayDisk(8);
  const Eigen::VectorXd rho = ff::imageVertexLoads(mesh, image, 0.5, 2.0);
  const ff::ImageLoadMap map(image, -1, -1, 1, 1, 0.5, 2.0);
  const Eigen::VectorXd fine =
      ff::integrateVertexLoads(mesh, [&](double x, double y) { return map.intensity(x, y); }, 64);
  EXPECT_LT((rho - fine).cwiseAbs().maxCoeff(), 2e-3 * fine.maxCoeff());
  EXPECT_NEAR(rho.sum(), fine.sum(), 1e-4 * fine.sum());
  EXPECT_GT(rho.minCoeff(), 0.0);
}

TEST(LoadMap, RefusesFilesThatAreNotPng) {
  const std::string dir = tempDir("notpng");
  std::ofstream(dir + "/map.png") << "P2\n2 2\n255\n0 0 0 0\n";
  try {
    ff::readGreyPng(dir + "/map.png");
    FAIL() << "no error";
  } catch (const ff::Error& e) {
    EXPECT_NE(std::string(e.what()).find("is not a PNG"), std::string::npos) << e.what();
  }
  // Truncated PNG: signature only.
  std::ofstream(dir + "/cut.png", std::ios::binary) << "\x89PNG\r\n\x1a\n";
  EXPECT_THROW(ff::readGreyPng(dir + "/cut.png"), ff::Error);
  EXPECT_THROW(ff::readGreyPng(dir + "/missing.png"), ff::Error);
}

TEST(LoadMap, InvalidLoadsNameTheVertex) {
  Eigen::VectorXd loads = Eigen::VectorXd::Ones(5);
  loads[3] = std::nan("");
  try {
    ff::checkLoads(loads, "loads.csv");
    FAIL();
  } catch (const ff::Error& e) {
    EXPECT_NE(std::string(e.what()).find("vertex 3 has load nan"), std::string::npos) << e.what();
  }
  loads[3] = -1;
  try {
    ff::checkLoads(loads, "x");
    FAIL();
  } catch (const ff::Error& e) {
    EXPECT_NE(std::string(e.what()).find("vertex 3 has negative load"), std::string::npos) << e.what();
  }
  loads[3] = HUGE_VAL;
  EXPECT_THROW(ff::checkLoads(loads, "x"), ff::Error);
  const ff::TriMesh mesh = fftest::delaunayDisk(3);
  EXPECT_THROW(ff::uniformVertexLoads(mesh, -1), ff::Error);
  EXPECT_THROW(ff::uniformVertexLoads(mesh, std::nan("")), ff::Error);
  // Finite inputs whose sum overflows.
  ff::LoadSpec spec;
  spec.kind = ff::LoadSpec::Kind::None;
  spec.point_loads = {{1, 1.7e308}, {1, 1.7e308}};
  try {
    ff::computeVertexLoads(mesh, spec);
    FAIL();
  } catch (const ff::Error& e) {
    EXPECT_NE(std::string(e.what()).find("vertex 1 has load inf"), std::string::npos) << e.what();
  }
}

TEST(LoadMap, CsvAndPointLoads) {
  const std::string dir = tempDir("csv");
  const ff::TriMesh mesh = fftest::delaunayDisk(2);
  const int n = static_cast<int>(mesh.n_vertices());
  {
    std::ofstream out(dir + "/loads.csv");
    out << "id,load\n";
    for (int i = 0; i < n; ++i) out << i << "," << 0.5 * i << "\n";
  }
  ff::LoadSpec spec;
  spec.kind = ff::LoadSpec::Kind::Csv;
  spec.csv_path = dir + "/loads.csv";
  spec.point_loads = {{0, 10.0}};
  const Eigen::VectorXd rho = ff::computeVertexLoads(mesh, spec);
  EXPECT_DOUBLE_EQ(rho[0], 10.0);
  EXPECT_DOUBLE_EQ(rho[5], 2.5);
  {
    std::ofstream out(dir + "/neg.csv");
    out << "id,load\n";
    for (int i = 0; i < n; ++i) out << i << "," << (i == 4 ? -1 : 1) << "\n";
  }
  spec.csv_path = dir + "/neg.csv";
  try {
    ff::computeVertexLoads(mesh, spec);
    FAIL();
  } catch (const ff::Error& e) {
    EXPECT_NE(std::string(e.what()).find("vertex 4"), std::string::npos) << e.what();
  }
  spec.kind = ff::LoadSpec::Kind::Uniform;
  spec.point_loads = {{n, 1.0}};
  EXPECT_THROW(ff::computeVertexLoads(mesh, spec), ff::Error);
  spec.point_loads = {{1, -1.0}};
  EXPECT_THROW(ff::computeVertexLoads(mesh, spec), ff::Error);
}

}  // namespace
