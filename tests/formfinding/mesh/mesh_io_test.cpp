// Mesh reading and writing (mesh_io.h and the readers of each format): round trips through every
// format, every bad input gives a one-line ff::Error naming the problem, the fixture meshes are valid.
#include "formfinding/mesh/mesh_io.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <random>
#include <set>
#include <sstream>

#include <Eigen/Geometry>

#include "formfinding/base/error.h"
#include "formfinding/mesh/obj_reader.h"
#include "formfinding/mesh/off_reader.h"
#include "formfinding/mesh/ply_reader.h"
#include "formfinding/mesh/stl_reader.h"
#include "support/fixtures.h"
#include "support/test_files.h"

namespace {

namespace fs = std::filesystem;

std::string freshDir() { return fftest::freshTestDir("ff_mesh_io"); }

using fftest::expectError;
using fftest::writeTestFile;

void expectReadError(const std::string& path, const std::vector<std::string>& words) {
  std::vector<std::string> all = words;
  all.push_back(path);
  expectError([&] { ff::readTriangleSoup(path); }, all);
}

bool bitwiseEqual(const Eigen::MatrixX3d& a, const Eigen::MatrixX3d& b) {
  if (a.rows() != b.rows()) return false;
  for (Eigen::Index i = 0; i < a.rows(); ++i)
    for (int c = 0; c < 3; ++c)
      if (std::memcmp(&a(i, c), &b(i, c), sizeof(double)) != 0) return false;
  return true;
}

std::vector<std::pair<std::string, ff::TriMesh>> allMeshes() {
  auto meshes = fftest::fixtureMeshes();
  meshes.emplace_back("torus", fftest::torus());
  return meshes;
}

// A vertex position that does not print exactly in few digits, to exercise %.17g.
ff::TriMesh withUglyCoordinates(const ff::TriMesh& mesh) {
  Eigen::MatrixX3d V = ff::vertexMatrix(mesh);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1e-3, 1e-3);
  for (Eigen::Index i = 0; i < V.rows(); ++i)
    for (int c = 0; c < 3; ++c) V(i, c) = V(i, c) * (1 + u(rng)) + 1e-300 * (c == 0);
  V(0, 0) = 1.0 / 3.0;
  return ff::buildMesh(V, ff::faceMatrix(mesh));
}

// ---------------------------------------------------------------------------------------------
// Round trips

TEST(MeshIoRoundTrip, TextFormatsKeepVerticesBitwiseAndFacesExactly) {
  const std::string dir = freshDir();
  for (const auto& [name, base] : allMeshes()) {
    const ff::TriMesh mesh = withUglyCoordinates(base);
    const Eigen::MatrixX3d V = ff::vertexMatrix(mesh);
    const Eigen::MatrixX3i F = ff::faceMatrix(mesh);
    for (const std::string ext : {".obj", ".off", ".ply", ".OBJ", ".Ply"}) {
      const std::string path = dir + "/" + name + ext;
      ff::saveMesh(mesh, path);
      const ff::TriangleSoup s = ff::readTriangleSoup(path);
      EXPECT_TRUE(bitwiseEqual(s.V, V)) << name << ext;
      EXPECT_EQ(s.F, F) << name << ext;
      const ff::TriMesh back = ff::loadMesh(path);
      EXPECT_TRUE(bitwiseEqual(ff::vertexMatrix(back), V)) << name << ext;
      EXPECT_EQ(ff::faceMatrix(back), F) << name << ext;
    }
  }
}

TEST(MeshIoRoundTrip, StlKeepsFacesAtFloatPrecision) {
  const std::string dir = freshDir();
  for (const auto& [name, mesh] : allMeshes()) {
    const Eigen::MatrixX3d V = ff::vertexMatrix(mesh);
    const Eigen::MatrixX3i F = ff::faceMatrix(mesh);
    const std::string path = dir + "/" + name + ".stl";
    ff::saveMesh(mesh, path);
    EXPECT_EQ(fs::file_size(path), 84u + 50u * static_cast<unsigned>(F.rows()));
    const ff::TriangleSoup s = ff::readTriangleSoup(path);
    ASSERT_EQ(s.V.rows(), V.rows()) << name << ": welding lost or added vertices";
    ASSERT_EQ(s.F.rows(), F.rows()) << name;
    double worst = 0;
    for (Eigen::Index f = 0; f < F.rows(); ++f)
      for (int c = 0; c < 3; ++c) worst = std::max(worst, (s.V.row(s.F(f, c)) - V.row(F(f, c))).norm());
    EXPECT_LT(worst, 1e-6) << name;
    // Welded vertices are numbered by first appearance in the face list.
    std::vector<bool> seen(static_cast<size_t>(s.V.rows()), false);
    int next = 0;
    for (Eigen::Index f = 0; f < s.F.rows(); ++f)
      for (int c = 0; c < 3; ++c)
        if (!seen[static_cast<size_t>(s.F(f, c))]) {
          EXPECT_EQ(s.F(f, c), next);
          seen[static_cast<size_t>(s.F(f, c))] = true;
          ++next;
        }
    EXPECT_NO_THROW(ff::loadMesh(path)) << name;
  }
}

TEST(MeshIoRoundTrip, BuildMeshAndFaceMatrixKeepCornerOrder) {
  // Faces in a shuffled order, each with its corners rotated: buildMesh + faceMatrix must give
  // back exactly the same rows (OpenMesh's fv_range starts at the face's first vertex).
  const ff::TriMesh sphere = fftest::closedSphere(1);
  Eigen::MatrixX3i F = ff::faceMatrix(sphere);
  std::mt19937 rng(3);
  std::vector<int> order(static_cast<size_t>(F.rows()));
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  Eigen::MatrixX3i G(F.rows(), 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const int r = static_cast<int>(rng() % 3);
    for (int c = 0; c < 3; ++c) G(f, c) = F(order[static_cast<size_t>(f)], (c + r) % 3);
  }
  const ff::TriMesh mesh = ff::buildMesh(ff::vertexMatrix(sphere), G);
  EXPECT_EQ(ff::faceMatrix(mesh), G);
}

TEST(MeshIoRoundTrip, SavePlyWritesVertexProperties) {
  const std::string dir = freshDir();
  const ff::TriMesh mesh = fftest::delaunayDisk(3);
  const Eigen::Index n = static_cast<Eigen::Index>(mesh.n_vertices());
  Eigen::VectorXd weight = Eigen::VectorXd::LinSpaced(n, -1.0, 1.0 / 3.0);
  Eigen::VectorXd height = Eigen::VectorXd::Constant(n, M_PI);
  const std::string path = dir + "/props.ply";
  ff::savePly(mesh, path, {{"weight", weight}, {"height", height}});
  const ff::TriangleSoup s = ff::readTriangleSoup(path);
  EXPECT_TRUE(bitwiseEqual(s.V, ff::vertexMatrix(mesh)));
  EXPECT_EQ(s.F, ff::faceMatrix(mesh));
  // The property values read back exactly.
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line) && line != "end_header") {
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    ASSERT_TRUE(std::getline(in, line));
    std::istringstream fields(line);
    std::string x, y, z, w, h;
    fields >> x >> y >> z >> w >> h;
    EXPECT_EQ(std::strtod(w.c_str(), nullptr), weight[i]);
    EXPECT_EQ(std::strtod(h.c_str(), nullptr), height[i]);
  }
  expectError([&] { ff::savePly(mesh, dir + "/bad.ply", {{"weight", Eigen::VectorXd::Zero(3)}}); },
              {"weight", "3 values", std::to_string(n) + " vertices"});
  expectError([&] { ff::savePly(mesh, dir + "/bad.ply", {{"x", weight}}); }, {"not a valid PLY property name"});
  expectError([&] { ff::savePly(mesh, dir + "/bad.ply", {{"two words", weight}}); }, {"not a valid PLY property"});
  EXPECT_FALSE(fs::exists(dir + "/bad.ply"));
}

TEST(MeshIoRoundTrip, SaveFailsCleanly) {
  const std::string dir = freshDir();
  const ff::TriMesh mesh = fftest::delaunayDisk(2);
  expectError([&] { ff::saveMesh(mesh, dir + "/mesh.xyz"); }, {"mesh.xyz", "unknown file type", ".obj", ".stl"});
  expectError([&] { ff::saveMesh(mesh, dir + "/no/such/folder/mesh.obj"); }, {"mesh.obj"});
  // An earlier result survives a failed save and nothing temporary is left behind.
  ff::saveMesh(mesh, dir + "/keep.obj");
  const auto before = fs::file_size(dir + "/keep.obj");
  ff::TriMesh deleted = mesh;
  deleted.request_face_status();
  deleted.request_edge_status();
  deleted.request_vertex_status();
  deleted.delete_face(*deleted.faces_begin());
  expectError([&] { ff::saveMesh(deleted, dir + "/keep.obj"); }, {"deleted elements"});
  EXPECT_EQ(fs::file_size(dir + "/keep.obj"), before);
  int files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1);
}

// ---------------------------------------------------------------------------------------------
// Readers on hand-written files

TEST(MeshIoRead, ObjVariants) {
  const std::string dir = freshDir();
  const std::string path = writeTestFile(dir, "variants.obj",
                                     "# comment\r\n"
                                     "mtllib x.mtl\n"
                                     "o thing\n"
                                     "v 0 0 0\n"
                                     "v 1 0 0 1.0\n"
                                     "v 1 1 0\n"
                                     "v 0 1 0  # trailing comment\n"
                                     "vt 0 0\nvt 1 0\nvt 1 1\n"
                                     "vn 0 0 1\n"
                                     "g group\nusemtl m\ns off\n"
                                     "f 1/1 2/2 3/3\n"
                                     "f 1//1 3//1 4//1\n"
                                     "v 2 0 0\n"
                                     "f -4/1/1 -1/2/1 -3/3/1\n"
                                     "\n");
  const ff::TriangleSoup s = ff::readTriangleSoup(path);
  ASSERT_EQ(s.V.rows(), 5);
  ASSERT_EQ(s.F.rows(), 3);
  EXPECT_EQ(s.F.row(0), Eigen::RowVector3i(0, 1, 2));
  EXPECT_EQ(s.F.row(1), Eigen::RowVector3i(0, 2, 3));
  EXPECT_EQ(s.F.row(2), Eigen::RowVector3i(1, 4, 2));
  EXPECT_EQ(s.V(4, 0), 2.0);
}

TEST(MeshIoRead, OffVariants) {
  const std::string dir = freshDir();
  const ff::TriangleSoup a = ff::readTriangleSoup(
      writeTestFile(dir, "a.off", "OFF\n# comment\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0.1e1 1 -0\n3 0 1 2\n3 0 2 3\n"));
  const ff::TriangleSoup b =
      ff::readTriangleSoup(writeTestFile(dir, "b.OFF", "OFF 4 2 5\r\n0 0 0\r\n1 0 0\r\n1 1 0\r\n1 1 0\r\n3 0 1 2\r\n3 0 2 3\r\n"));
  EXPECT_EQ(a.F, b.F);
  EXPECT_EQ(a.V.rows(), 4);
  EXPECT_EQ(a.V(3, 0), 1.0);
  EXPECT_EQ(a.F.row(1), Eigen::RowVector3i(0, 2, 3));
}

// Little helpers to write binary PLY bodies in either byte order.
template <class T>
void put(std::string& out, T value, bool big_endian) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  if (big_endian) std::reverse(bytes, bytes + sizeof(T));
  out.append(bytes, sizeof(T));
}

std::string binaryPly(bool big_endian, bool truncate = false) {
  std::string out = std::string("ply\nformat ") + (big_endian ? "binary_big_endian" : "binary_little_endian") +
                    " 1.0\ncomment made by hand\n"
                    "element vertex 4\nproperty float x\nproperty uchar red\nproperty double y\nproperty short z\n"
                    "element face 2\nproperty int flags\nproperty list ushort uint vertex_index\n"
                    "property list uchar float texcoord\n"
                    "element edge 1\nproperty int vertex1\nproperty int vertex2\n"
                    "end_header\n";
  const double xs[4] = {0, 1.5, 1, 0}, ys[4] = {0, 0, 1.0 / 3.0, 1};
  const int16_t zs[4] = {0, -2, 3, 0};
  for (int i = 0; i < 4; ++i) {
    put<float>(out, static_cast<float>(xs[i]), big_endian);
    put<uint8_t>(out, 200, big_endian);
    put<double>(out, ys[i], big_endian);
    put<int16_t>(out, zs[i], big_endian);
  }
  const uint32_t faces[2][3] = {{0, 1, 2}, {0, 2, 3}};
  for (const auto& f : faces) {
    put<int32_t>(out, 7, big_endian);
    put<uint16_t>(out, 3, big_endian);
    for (uint32_t v : f) put<uint32_t>(out, v, big_endian);
    put<uint8_t>(out, 2, big_endian);
    put<float>(out, 0.5f, big_endian);
    put<float>(out, 0.25f, big_endian);
  }
  put<int32_t>(out, 0, big_endian);
  put<int32_t>(out, 1, big_endian);
  if (truncate) out.resize(out.size() - 30);
  return out;
}

TEST(MeshIoRead, PlyBinaryBothEndiansAndAnyTypes) {
  const std::string dir = freshDir();
  for (bool big : {false, true}) {
    const ff::TriangleSoup s = ff::readTriangleSoup(writeTestFile(dir, big ? "big.ply" : "little.ply", binaryPly(big)));
    ASSERT_EQ(s.V.rows(), 4);
    ASSERT_EQ(s.F.rows(), 2);
    EXPECT_EQ(s.V(1, 0), 1.5);
    EXPECT_EQ(s.V(2, 1), 1.0 / 3.0);
    EXPECT_EQ(s.V(1, 2), -2.0);
    EXPECT_EQ(s.V(2, 2), 3.0);
    EXPECT_EQ(s.F.row(1), Eigen::RowVector3i(0, 2, 3));
  }
  expectReadError(writeTestFile(dir, "truncated.ply", binaryPly(false, true)), {"truncated", "face"});
}

TEST(MeshIoRead, PlyAsciiWithExtraElementsAndProperties) {
  const std::string dir = freshDir();
  const std::string path = writeTestFile(dir, "a.ply",
                                     "ply\r\nformat ascii 1.0\r\nelement material 1\r\nproperty list uchar uchar name\r\n"
                                     "element vertex 3\r\nproperty double x\r\nproperty double y\r\nproperty double z\r\n"
                                     "property float confidence\r\nelement face 1\r\nproperty list uchar int vertex_indices\r\n"
                                     "end_header\r\n2 65 66\r\n0 0 0 1\r\n1 0 0 0.5\r\n0.1 1 0 0\r\n3 0 1 2\r\n");
  const ff::TriangleSoup s = ff::readTriangleSoup(path);
  ASSERT_EQ(s.V.rows(), 3);
  EXPECT_EQ(s.V(2, 0), 0.1);
  EXPECT_EQ(s.F.row(0), Eigen::RowVector3i(0, 1, 2));
}

TEST(MeshIoRead, StlAsciiAndBinaryWeldInFirstAppearanceOrder) {
  const std::string dir = freshDir();
  const std::string ascii =
      "solid square\n"
      " facet normal 0 0 1\n  outer loop\n   vertex 1 1 0\n   vertex 0 0 0\n   vertex 1 0 0\n  endloop\n endfacet\n"
      " facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 1 0\n   vertex 0 1 -0\n  endloop\n endfacet\n"
      "endsolid square\n";
  const ff::TriangleSoup a = ff::readTriangleSoup(writeTestFile(dir, "a.stl", ascii));
  ASSERT_EQ(a.V.rows(), 4);
  EXPECT_EQ(a.V.row(0), Eigen::RowVector3d(1, 1, 0));
  EXPECT_EQ(a.F.row(0), Eigen::RowVector3i(0, 1, 2));
  EXPECT_EQ(a.F.row(1), Eigen::RowVector3i(1, 0, 3));
  EXPECT_NO_THROW(ff::meshFromSoup(a));
  // A binary STL whose 80-byte header starts with "solid" (as some exporters write).
  std::string bin = "solid but binary";
  bin.resize(80, ' ');
  put<uint32_t>(bin, 2, false);
  const float tris[2][3][3] = {{{1, 1, 0}, {0, 0, 0}, {1, 0, 0}}, {{0, 0, 0}, {1, 1, 0}, {0, 1, 0}}};
  for (const auto& t : tris) {
    for (int k = 0; k < 3; ++k) put<float>(bin, k == 2 ? 1.f : 0.f, false);
    for (const auto& p : t)
      for (float c : p) put<float>(bin, c, false);
    put<uint16_t>(bin, 0, false);
  }
  const ff::TriangleSoup b = ff::readTriangleSoup(writeTestFile(dir, "b.STL", bin));
  EXPECT_EQ(b.F, a.F);
  EXPECT_EQ(b.V, a.V);
  expectReadError(writeTestFile(dir, "cut.stl", bin.substr(0, bin.size() - 7)), {"2 triangles", "bytes", "truncated"});
}

TEST(MeshIoRead, EachFormatsReaderParsesABuffer) {
  // The per-format readers take the file's bytes; the path only names it in messages.
  const ff::TriangleSoup obj = ff::readObj("a.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -1\n");
  const ff::TriangleSoup off = ff::readOff("a.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  const ff::TriangleSoup ply = ff::readPly(
      "a.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
               "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  const ff::TriangleSoup stl = ff::readStl(
      "a.stl", "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n"
               "endsolid s\n");
  for (const ff::TriangleSoup* s : {&obj, &off, &ply, &stl}) {
    ASSERT_EQ(s->V.rows(), 3);
    ASSERT_EQ(s->F.rows(), 1);
    EXPECT_EQ(s->V(1, 0), 1.0);
    EXPECT_EQ(s->V(2, 1), 1.0);
    EXPECT_EQ(s->F.row(0), Eigen::RowVector3i(0, 1, 2));
  }
  expectError([] { ff::readOff("b.off", "OFF\n3 1 0\n0 0 0\n"); }, {"b.off:3", "ends after 1 of 3 vertices"});
}

// ---------------------------------------------------------------------------------------------
// Bad input

TEST(MeshIoErrors, MissingEmptyAndUnknownFiles) {
  const std::string dir = freshDir();
  expectReadError(dir + "/nothing.obj", {"no such file"});
  for (const std::string ext : {".obj", ".off", ".ply", ".stl"}) expectReadError(writeTestFile(dir, "e" + ext, ""), {"empty"});
  expectReadError(writeTestFile(dir, "blank.obj", "\n  \n"), {"empty"});
  expectReadError(writeTestFile(dir, "m.xyz", "v 0 0 0\n"), {"unknown file type '.xyz'", ".obj, .off, .ply, .stl"});
  expectReadError(writeTestFile(dir, "noext", "v 0 0 0\n"), {"unknown file type"});
  fs::create_directories(dir + "/folder.obj");
  expectReadError(dir + "/folder.obj", {"folder"});
  expectError([&] { ff::loadMesh(dir + "/nothing.off"); }, {"nothing.off", "no such file"});
}

TEST(MeshIoErrors, Garbage) {
  const std::string dir = freshDir();
  std::string junk;
  std::mt19937 rng(9);
  for (int i = 0; i < 1000; ++i) junk += static_cast<char>(rng() % 256);
  expectReadError(writeTestFile(dir, "g.obj", "hello world\n"), {":1:", "'hello' is not an OBJ statement"});
  expectReadError(writeTestFile(dir, "g2.obj", junk), {"not an OBJ statement"});
  expectReadError(writeTestFile(dir, "g.off", "hello world\n"), {":1:", "not an OFF header"});
  expectReadError(writeTestFile(dir, "g.ply", junk), {"not a PLY file"});
  expectReadError(writeTestFile(dir, "g.stl", junk), {"bytes"});
  expectReadError(writeTestFile(dir, "g2.stl", "solid x\nfacet normal 0 0 1\nbanana\n"), {":3:", "banana"});
  expectReadError(writeTestFile(dir, "s.stl", "short"), {"too short"});
  expectReadError(writeTestFile(dir, "v.obj", "v 0 0\n"), {":1:", "3 coordinates"});
  expectReadError(writeTestFile(dir, "v2.obj", "v 0 0 1,5\n"), {":1:", "'1,5' is not a number"});
  expectReadError(writeTestFile(dir, "h.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty double x\nend_header\n0\n"),
                  {"no property y"});
  expectReadError(writeTestFile(dir, "h2.ply", "ply\nformat ascii 1.0\nelement vertex 1\n"), {"end_header"});
  expectReadError(writeTestFile(dir, "h3.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty double x\nproperty double y\n"
                                           "property double z\nend_header\n0 0 zero\n"),
                  {":8:", "'zero' is not a number"});
  expectReadError(writeTestFile(dir, "c.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n"), {"ends after 2 of 3 vertices"});
  expectReadError(writeTestFile(dir, "c2.off", "OFF\n3000000000 1 0\n0 0 0\n"), {"more than the file can hold"});
  expectReadError(writeTestFile(dir, "c.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\n"
                                          "property double z\nend_header\n0 0 0\n1 0 0\n"),
                  {"truncated", "vertex 2 of 3"});
  expectReadError(writeTestFile(dir, "huge.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 2000000000\n"
                                             "property double x\nproperty double y\nproperty double z\nend_header\n"),
                  {"truncated", "2000000000"});
}

TEST(MeshIoErrors, NonFiniteCoordinates) {
  const std::string dir = freshDir();
  expectReadError(writeTestFile(dir, "n.obj", "v 0 0 0\nv nan 0 0\n"), {":2:", "vertex 1", "non-finite", "nan"});
  expectReadError(writeTestFile(dir, "n.off", "OFF\n3 1 0\n0 0 0\n1 inf 0\n0 1 0\n3 0 1 2\n"), {":4:", "vertex 1", "inf"});
  expectReadError(writeTestFile(dir, "n.ply", "ply\nformat ascii 1.0\nelement vertex 2\nproperty double x\nproperty double y\n"
                                          "property double z\nend_header\n0 0 0\n0 -inf 0\n"),
                  {":9:", "vertex 1", "non-finite"});
  expectReadError(writeTestFile(dir, "n.stl", "solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex nan 0 0\n"),
                  {":5:", "non-finite"});
  std::string bin(80, ' ');
  put<uint32_t>(bin, 1, false);
  for (int k = 0; k < 12; ++k) put<float>(bin, k == 7 ? std::numeric_limits<float>::infinity() : 0.f, false);
  put<uint16_t>(bin, 0, false);
  expectReadError(writeTestFile(dir, "n2.stl", bin), {"non-finite"});
}

TEST(MeshIoErrors, BadIndicesAndPolygons) {
  const std::string dir = freshDir();
  const std::string square = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n";
  expectReadError(writeTestFile(dir, "q.obj", square + "f 1 2 3 4\n"),
                  {":5:", "face 0 has 4 vertices: only triangles are supported (triangulate it first)"});
  expectReadError(writeTestFile(dir, "r.obj", square + "f 1 2 3\nf 1 3 9\n"), {":6:", "face 1 refers to vertex 9", "4 vertices"});
  expectReadError(writeTestFile(dir, "z.obj", square + "f 0 1 2\n"), {":5:", "index 0"});
  expectReadError(writeTestFile(dir, "neg.obj", square + "f -1 -2 -5\n"), {":5:", "relative index -5"});
  expectReadError(writeTestFile(dir, "l.obj", square + "f 1 2\n"), {"face 0 has 2 vertices"});
  expectReadError(writeTestFile(dir, "x.obj", square + "f 1 2 x\n"), {"'x' is not a vertex index"});
  expectReadError(writeTestFile(dir, "q.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n"),
                  {":7:", "face 0 has 4 vertices", "triangulate"});
  expectReadError(writeTestFile(dir, "r.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n1 1 0\n3 0 1 3\n"), {"refers to vertex 3"});
  const std::string ply_head = "ply\nformat ascii 1.0\nelement vertex 4\nproperty double x\nproperty double y\n"
                               "property double z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                               "0 0 0\n1 0 0\n1 1 0\n0 1 0\n";
  expectReadError(writeTestFile(dir, "q.ply", ply_head + "4 0 1 2 3\n"), {":14:", "face 0 has 4 vertices", "triangulate"});
  expectReadError(writeTestFile(dir, "r.ply", ply_head + "3 0 1 4\n"), {":14:", "refers to vertex 4"});
  expectReadError(writeTestFile(dir, "r2.ply", ply_head + "3 0 -1 2\n"), {"refers to vertex -1"});
  expectReadError(writeTestFile(dir, "e.ply", ply_head + "3 0 1 2 5\n"), {":14:", "extra value"});
  expectReadError(writeTestFile(dir, "q.stl",
                            "solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 1 1 0\n"
                            "vertex 0 1 0\nendloop\nendfacet\nendsolid a\n"),
                  {":7:", "only triangles"});
}

// Polygons::Fan (a target surface): quads and n-gons become their fans, in file order, for OBJ, OFF and
// PLY; a face of fewer than 3 vertices is still refused; Refuse (the default) is unchanged above.
TEST(MeshIoRead, PolygonsBecomeFansWhenAsked) {
  const std::string dir = freshDir();
  const std::string pentagon = "v 0 0 0\nv 2 0 0\nv 3 1 1\nv 1 2 1\nv -1 1 0\nv 5 5 5\n";
  const std::string ply_head = "ply\nformat ascii 1.0\nelement vertex 6\nproperty double x\nproperty double y\n"
                               "property double z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n"
                               "0 0 0\n2 0 0\n3 1 1\n1 2 1\n-1 1 0\n5 5 5\n";
  const std::vector<std::string> files = {
      writeTestFile(dir, "p.obj", pentagon + "f 1 2 3 4 5\nf 2/1 6/1 3/1\n"),
      writeTestFile(dir, "p.off", "OFF\n6 2 0\n0 0 0\n2 0 0\n3 1 1\n1 2 1\n-1 1 0\n5 5 5\n5 0 1 2 3 4\n3 1 5 2\n"),
      writeTestFile(dir, "p.ply", ply_head + "5 0 1 2 3 4\n3 1 5 2\n")};
  for (const std::string& f : files) {
    SCOPED_TRACE(f);
    const ff::TriangleSoup s = ff::readTriangleSoup(f, ff::Polygons::Fan);
    ASSERT_EQ(s.V.rows(), 6);
    ASSERT_EQ(s.F.rows(), 4);
    Eigen::MatrixX3i expected(4, 3);
    expected << 0, 1, 2, 0, 2, 3, 0, 3, 4, 1, 5, 2;
    EXPECT_EQ(s.F, expected);
    expectReadError(f, {"face 0 has 5 vertices", "triangulate"});  // the default refuses
  }
  const std::string square = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n";
  EXPECT_THROW(ff::readTriangleSoup(writeTestFile(dir, "l.obj", square + "f 1 2\n"), ff::Polygons::Fan), ff::Error);
  EXPECT_THROW(ff::readTriangleSoup(writeTestFile(dir, "o.obj", square + "f 1 2 3 9\n"), ff::Polygons::Fan), ff::Error);
}

// ---------------------------------------------------------------------------------------------
// validateTriangles through the readers (the checks themselves: mesh_validation_test.cpp)

TEST(MeshIoValidate, LoadMeshNamesTheFile) {
  const std::string dir = freshDir();
  const std::string path = writeTestFile(dir, "bowtie.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv -1 0 0\nv -1 -1 0\nf 1 2 3\nf 1 4 5\n");
  expectError([&] { ff::loadMesh(path); }, {path, "vertex 0 is non-manifold", "MeshLab"});
}

TEST(MeshIoValidate, LargeMeshRoundTripAndDeepError) {
  // A 300 x 300 grid (90k vertices, 178k faces): validation, build, save and read back keep
  // everything bitwise; timings belong in bench/, not here.
  const int n = 300;
  ff::TriangleSoup s;
  s.V.resize(n * n, 3);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) s.V.row(j * n + i) << i, j, 0.01 * std::sin(i + j);
  s.F.resize(2 * (n - 1) * (n - 1), 3);
  int f = 0;
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const int a = j * n + i, b = a + 1, c = a + n + 1, d = a + n;
      s.F.row(f++) << a, b, c;
      s.F.row(f++) << a, c, d;
    }
  EXPECT_NO_THROW(ff::validateTriangles(s));
  const std::string dir = freshDir();
  const ff::TriMesh mesh = ff::meshFromSoup(s);
  for (const std::string ext : {".obj", ".ply"}) {
    const std::string path = dir + "/big" + ext;
    ff::saveMesh(mesh, path);
    const ff::TriangleSoup back = ff::readTriangleSoup(path);
    EXPECT_TRUE(bitwiseEqual(back.V, s.V));
    EXPECT_EQ(back.F, s.F);
  }
  fs::remove_all(dir);
  // One bad face deep inside is still found.
  s.F(s.F.rows() / 2, 2) = 0;
  expectError([&] { ff::validateTriangles(s); }, {"(repair the mesh"});
}

// ---------------------------------------------------------------------------------------------
// The fixture meshes

int boundaryLoops(const ff::TriMesh& mesh) {
  std::set<int> visited;
  int loops = 0;
  for (auto h : mesh.halfedges()) {
    if (!mesh.is_boundary(h) || visited.count(h.idx())) continue;
    ++loops;
    auto g = h;
    do {
      visited.insert(g.idx());
      g = mesh.next_halfedge_handle(g);
    } while (g != h);
  }
  return loops;
}

double signedVolume(const ff::TriMesh& mesh) {
  const Eigen::MatrixX3d V = ff::vertexMatrix(mesh);
  const Eigen::MatrixX3i F = ff::faceMatrix(mesh);
  double volume = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    volume += V.row(F(f, 0)).dot(V.row(F(f, 1)).cross(V.row(F(f, 2)))) / 6;
  return volume;
}

// Cotan weight (cot alpha + cot beta) / 2 of every interior edge.
std::vector<double> interiorCotanWeights(const ff::TriMesh& mesh) {
  std::vector<double> weights;
  for (auto e : mesh.edges()) {
    if (mesh.is_boundary(e)) continue;
    double w = 0;
    for (int side = 0; side < 2; ++side) {
      const auto h = mesh.halfedge_handle(e, static_cast<unsigned>(side));
      const auto& a = mesh.point(mesh.from_vertex_handle(h));
      const auto& b = mesh.point(mesh.to_vertex_handle(h));
      const auto& c = mesh.point(mesh.to_vertex_handle(mesh.next_halfedge_handle(h)));
      w += 0.5 * OpenMesh::dot(a - c, b - c) / OpenMesh::cross(a - c, b - c).norm();
    }
    weights.push_back(w);
  }
  return weights;
}

TEST(MeshIoFixtures, AllFixturesAreValidAndOriented) {
  for (const auto& [name, mesh] : allMeshes()) {
    ff::TriangleSoup s{ff::vertexMatrix(mesh), ff::faceMatrix(mesh)};
    EXPECT_NO_THROW(ff::validateTriangles(s)) << name;
    const int chi = static_cast<int>(mesh.n_vertices()) - static_cast<int>(mesh.n_edges()) + static_cast<int>(mesh.n_faces());
    const int expected_chi = name == "delaunay_disk" || name == "open_cap" ? 1 : name == "closed_sphere" ? 2 : 0;
    EXPECT_EQ(chi, expected_chi) << name;
    const int expected_loops = name == "delaunay_disk" || name == "open_cap" ? 1 : name == "obtuse_with_hole" ? 2 : 0;
    EXPECT_EQ(boundaryLoops(mesh), expected_loops) << name;
  }
  EXPECT_EQ(fftest::fixtureMeshes().size(), 4u);
}

TEST(MeshIoFixtures, PlanarFixturesFaceUpAndDiskIsDelaunay) {
  for (const ff::TriMesh& mesh : {fftest::delaunayDisk(), fftest::obtuseWithHole(), fftest::delaunayDisk(1)}) {
    const Eigen::MatrixX3d V = ff::vertexMatrix(mesh);
    const Eigen::MatrixX3i F = ff::faceMatrix(mesh);
    EXPECT_EQ(V.col(2).cwiseAbs().maxCoeff(), 0.0);
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
      const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
      EXPECT_GT((b - a).cross(c - a).z(), 0) << "face " << f;
    }
  }
  const ff::TriMesh disk = fftest::delaunayDisk(8);
  EXPECT_EQ(disk.n_vertices(), 1u + 3u * 8u * 9u);
  EXPECT_NEAR(ff::meshArea(disk), M_PI, 0.03);  // inscribed 48-gon: pi * sin(2pi/48) * 48 / (2pi)
  for (auto v : disk.vertices())
    if (disk.is_boundary(v)) EXPECT_NEAR(disk.point(v).norm(), 1.0, 1e-15);
  const auto disk_weights = interiorCotanWeights(disk);
  EXPECT_GE(*std::min_element(disk_weights.begin(), disk_weights.end()), -1e-12);
}

TEST(MeshIoFixtures, ObtuseWithHoleHasNegativeCotanWeights) {
  const ff::TriMesh mesh = fftest::obtuseWithHole();
  const auto weights = interiorCotanWeights(mesh);
  const int negative = static_cast<int>(std::count_if(weights.begin(), weights.end(), [](double w) { return w < -1e-3; }));
  std::printf("obtuseWithHole: %zu vertices, %zu faces, %d of %zu interior edges with negative cotan weight, min %.3f\n",
              mesh.n_vertices(), mesh.n_faces(), negative, weights.size(),
              *std::min_element(weights.begin(), weights.end()));
  EXPECT_GE(negative, 1);
  int obtuse = 0;
  for (auto f : mesh.faces()) {
    std::vector<OpenMesh::Vec3d> p;
    for (auto v : mesh.fv_range(f)) p.push_back(mesh.point(v));
    for (int c = 0; c < 3; ++c)
      if (OpenMesh::dot(p[(c + 1) % 3] - p[c], p[(c + 2) % 3] - p[c]) < 0) ++obtuse;
  }
  EXPECT_GE(obtuse, 1);
  EXPECT_NEAR(ff::meshArea(mesh), 4.0 - 0.25, 1e-12);
}

TEST(MeshIoFixtures, ClosedSurfacesPointOutwards) {
  const ff::TriMesh sphere = fftest::closedSphere(2);
  EXPECT_EQ(sphere.n_vertices(), 162u);
  EXPECT_EQ(sphere.n_faces(), 320u);
  for (auto v : sphere.vertices()) EXPECT_NEAR(sphere.point(v).norm(), 1.0, 1e-15);
  EXPECT_GT(signedVolume(sphere), 0.9 * 4 * M_PI / 3);
  EXPECT_LT(signedVolume(sphere), 4 * M_PI / 3);
  const ff::TriMesh t = fftest::torus(24, 16);
  EXPECT_NEAR(signedVolume(t), 2 * M_PI * M_PI * 1.0 * 0.4 * 0.4, 0.06 * 2 * M_PI * M_PI * 0.16);
  // The open cap: every face normal points away from the sphere's centre.
  const ff::TriMesh cap = fftest::openCap();
  for (auto f : cap.faces()) {
    std::vector<OpenMesh::Vec3d> p;
    for (auto v : cap.fv_range(f)) p.push_back(cap.point(v));
    const OpenMesh::Vec3d n = OpenMesh::cross(p[1] - p[0], p[2] - p[0]);
    EXPECT_GT(OpenMesh::dot(n, p[0] + p[1] + p[2]), 0);
  }
  for (auto v : cap.vertices()) {
    EXPECT_NEAR(cap.point(v).norm(), 1.0, 1e-15);
    if (cap.is_boundary(v)) EXPECT_NEAR(cap.point(v)[2], 0.5, 1e-15);
  }
}

}  // namespace
