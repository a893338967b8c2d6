#include "formfinding/export/mesh_export.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <utility>
#include <vector>

#include "formfinding/base/error.h"
#include "formfinding/mesh/mesh_io.h"
#include "formfinding/io/result_folder_reader.h"

namespace ff {

void writeMeshExport(const ResultFolder& result, const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".obj" || ext == ".stl") {
    saveMesh(result.shell, path);
  } else if (ext == ".ply") {
    std::vector<std::pair<std::string, Eigen::VectorXd>> properties;
    if (result.has_solve_data) {
      properties.emplace_back("weight", result.weights);
      properties.emplace_back("load", result.loads);
      Eigen::VectorXd support(result.numVertices());
      for (int v = 0; v < result.numVertices(); ++v) support[v] = result.support[v] ? 1.0 : 0.0;
      properties.emplace_back("support", support);
      properties.emplace_back("reaction_x", result.reactions.col(0));
      properties.emplace_back("reaction_y", result.reactions.col(1));
      properties.emplace_back("reaction_z", result.reactions.col(2));
    }
    if (result.has_spheres) properties.emplace_back("radius", result.sphere_radius);
    savePly(result.shell, path, properties);
  } else {
    throw Error("mesh export file " + path + " must end in .obj, .ply or .stl");
  }
}

}  // namespace ff
