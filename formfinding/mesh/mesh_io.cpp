#include "formfinding/mesh/mesh_io.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <ostream>

#include "formfinding/base/atomic_file.h"
#include "formfinding/base/error.h"
#include "formfinding/mesh/mesh_geometry.h"
#include "formfinding/mesh/mesh_text.h"
#include "formfinding/mesh/obj_reader.h"
#include "formfinding/mesh/off_reader.h"
#include "formfinding/mesh/ply_reader.h"
#include "formfinding/mesh/stl_reader.h"

namespace ff {

namespace {

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

std::string extensionList() {
  std::string list;
  for (const auto& e : supportedMeshExtensions()) list += (list.empty() ? "" : ", ") + e;
  return list;
}

void appendDouble(std::string& out, double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::general, 17);
  out.append(buffer, result.ptr);
}

void appendInt(std::string& out, long long value) {
  char buffer[24];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
}

// Writes `out` to the stream when it grows large (keeps memory bounded on big meshes).
void flushIfLarge(std::ostream& os, std::string& out, bool force = false) {
  if (force || out.size() > (1u << 20)) {
    os.write(out.data(), static_cast<std::streamsize>(out.size()));
    out.clear();
  }
}

void checkNoGarbage(const TriMesh& mesh, const std::string& path) {
  bool garbage = false;
  if (mesh.has_vertex_status())
    for (auto v : mesh.all_vertices()) garbage = garbage || mesh.status(v).deleted();
  if (mesh.has_face_status())
    for (auto f : mesh.all_faces()) garbage = garbage || mesh.status(f).deleted();
  if (garbage)
    throw Error("cannot write " + path + ": the mesh has deleted elements (call garbage_collection() first)");
}

void writeText(const TriMesh& mesh, const std::string& path, const std::string& ext,
               const std::vector<std::pair<std::string, Eigen::VectorXd>>& props) {
  const Eigen::MatrixX3d V = vertexMatrix(mesh);
  const Eigen::MatrixX3i F = faceMatrix(mesh);
  writeFileAtomically(path, [&](std::ostream& os) {
    std::string out;
    out.reserve(1u << 21);
    if (ext == ".obj") {
      out += "# " + std::to_string(V.rows()) + " vertices, " + std::to_string(F.rows()) + " triangles\n";
    } else if (ext == ".off") {
      out += "OFF\n" + std::to_string(V.rows()) + " " + std::to_string(F.rows()) + " 0\n";
    } else {
      out += "ply\nformat ascii 1.0\nelement vertex " + std::to_string(V.rows()) +
             "\nproperty double x\nproperty double y\nproperty double z\n";
      for (const auto& p : props) out += "property double " + p.first + "\n";
      out += "element face " + std::to_string(F.rows()) + "\nproperty list uchar int vertex_indices\nend_header\n";
    }
    for (Eigen::Index i = 0; i < V.rows(); ++i) {
      if (ext == ".obj") out += "v ";
      for (int c = 0; c < 3; ++c) {
        if (c) out += ' ';
        appendDouble(out, V(i, c));
      }
      for (const auto& p : props) {
        out += ' ';
        appendDouble(out, p.second[i]);
      }
      out += '\n';
      flushIfLarge(os, out);
    }
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
      out += ext == ".obj" ? "f" : "3";
      for (int c = 0; c < 3; ++c) {
        out += ' ';
        appendInt(out, F(f, c) + (ext == ".obj" ? 1 : 0));
      }
      out += '\n';
      flushIfLarge(os, out);
    }
    flushIfLarge(os, out, true);
  });
}

void writeStl(const TriMesh& mesh, const std::string& path) {
  const Eigen::MatrixX3d V = vertexMatrix(mesh);
  const Eigen::MatrixX3i F = faceMatrix(mesh);
  if (F.rows() > std::numeric_limits<uint32_t>::max())
    throw Error("cannot write " + path + ": too many faces for STL");
  writeFileAtomically(
      path,
      [&](std::ostream& os) {
        std::string out(80, ' ');
        const std::string title = "binary STL written by formfind";
        out.replace(0, title.size(), title);
        const uint32_t n = static_cast<uint32_t>(F.rows());
        auto put32 = [&](uint32_t u) {  // little endian regardless of host
          for (int b = 0; b < 4; ++b) out += static_cast<char>((u >> (8 * b)) & 0xFF);
        };
        auto putFloat = [&](double d) {
          const float f = static_cast<float>(d);
          uint32_t u;
          std::memcpy(&u, &f, 4);
          put32(u);
        };
        put32(n);
        for (Eigen::Index f = 0; f < F.rows(); ++f) {
          const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
          const Eigen::Vector3d normal = unitTriangleNormal(a, b, c);
          for (int k = 0; k < 3; ++k) putFloat(normal[k]);
          for (const Eigen::Vector3d* p : {&a, &b, &c})
            for (int k = 0; k < 3; ++k) putFloat((*p)[k]);
          out += '\0';
          out += '\0';
          flushIfLarge(os, out);
        }
        flushIfLarge(os, out, true);
      },
      true);
}

}  // namespace

// ---------------------------------------------------------------------------------------------

const std::vector<std::string>& supportedMeshExtensions() {
  static const std::vector<std::string> extensions = {".obj", ".off", ".ply", ".stl"};
  return extensions;
}

TriangleSoup readTriangleSoup(const std::string& path, Polygons polygons) {
  const std::string ext = lowerExtension(path);
  if (std::find(supportedMeshExtensions().begin(), supportedMeshExtensions().end(), ext) ==
      supportedMeshExtensions().end())
    throw Error("cannot read mesh " + path + ": unknown file type '" + ext + "' (supported: " + extensionList() + ")");
  const std::string data = mesh_text::readWholeFile(path);
  if (ext == ".obj") return readObj(path, data, polygons);
  if (ext == ".off") return readOff(path, data, polygons);
  if (ext == ".ply") return readPly(path, data, polygons);
  return readStl(path, data);
}

TriMesh meshFromSoup(const TriangleSoup& soup) {
  validateTriangles(soup);
  return buildMesh(soup.V, soup.F);
}

TriMesh loadMesh(const std::string& path) {
  const TriangleSoup soup = readTriangleSoup(path);
  try {
    return meshFromSoup(soup);
  } catch (const Error& e) {
    throw Error(path + ": " + e.what());
  }
}

void saveMesh(const TriMesh& mesh, const std::string& path) {
  const std::string ext = lowerExtension(path);
  checkNoGarbage(mesh, path);
  if (ext == ".obj" || ext == ".off" || ext == ".ply") return writeText(mesh, path, ext, {});
  if (ext == ".stl") return writeStl(mesh, path);
  throw Error("cannot write mesh " + path + ": unknown file type '" + ext + "' (supported: " + extensionList() + ")");
}

void savePly(const TriMesh& mesh, const std::string& path,
             const std::vector<std::pair<std::string, Eigen::VectorXd>>& vertex_properties) {
  checkNoGarbage(mesh, path);
  for (size_t k = 0; k < vertex_properties.size(); ++k) {
    const auto& [name, values] = vertex_properties[k];
    bool valid = !name.empty() && !std::isdigit(static_cast<unsigned char>(name[0]));
    for (char c : name) valid = valid && (std::isalnum(static_cast<unsigned char>(c)) || c == '_');
    if (!valid || name == "x" || name == "y" || name == "z")
      throw Error("cannot write " + path + ": '" + mesh_text::printable(name) +
                  "' is not a valid PLY property name (letters, digits and _; not x, y or z)");
    for (size_t j = 0; j < k; ++j)
      if (vertex_properties[j].first == name)
        throw Error("cannot write " + path + ": property '" + name + "' is given twice");
    if (values.size() != static_cast<Eigen::Index>(mesh.n_vertices()))
      throw Error("cannot write " + path + ": property '" + name + "' has " + std::to_string(values.size()) +
                  " values but the mesh has " + std::to_string(mesh.n_vertices()) + " vertices");
  }
  const std::string ext = lowerExtension(path);
  if (ext != ".ply") throw Error("cannot write " + path + ": savePly writes .ply files only");
  writeText(mesh, path, ".ply", vertex_properties);
}

}  // namespace ff
