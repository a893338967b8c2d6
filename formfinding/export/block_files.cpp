#include "formfinding/export/block_files.h"

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <ostream>
#include <unordered_map>
#include <unordered_set>
#include <utility>

#include <dl_attributes.h>
#include <dl_dxf.h>
#include <dl_writer_ascii.h>

#include "formfinding/base/atomic_file.h"
#include "formfinding/base/atomic_file_set.h"
#include "formfinding/base/csv.h"
#include "formfinding/base/error.h"
#include "formfinding/base/json_file.h"
#include "formfinding/export/block_cut.h"
#include "formfinding/export/block_step.h"
#include "formfinding/export/dxf_document.h"

namespace ff {

namespace fs = std::filesystem;

std::vector<std::string> blockFileNames() {
  return {"blocks.step", "blocks.dxf", "blocks.obj", "blocks.ply", "blocks.csv", "report.json"};
}

namespace {

std::uint64_t edgeKey(int a, int b) { return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b); }

// The points the blocks use, numbered in order of first use.
std::vector<int> usedPoints(const Voussoirs& v, std::vector<int>& index) {
  index.assign(v.points.size(), -1);
  std::vector<int> used;
  for (const Block& b : v.blocks)
    for (const BlockFace& f : b.faces)
      for (int p : f.loop)
        if (index[p] < 0) {
          index[p] = static_cast<int>(used.size());
          used.push_back(p);
        }
  return used;
}

void writeObj(const Voussoirs& v, std::ostream& out) {
  std::vector<int> index;
  const std::vector<int> used = usedPoints(v, index);
  out << "# masonry blocks (formfind blocks): " << v.blocks.size() << " blocks, " << used.size() << " vertices\n";
  for (int p : used)
    out << "v " << formatDouble(v.points[p].x()) << ' ' << formatDouble(v.points[p].y()) << ' '
        << formatDouble(v.points[p].z()) << '\n';
  for (size_t b = 0; b < v.blocks.size(); ++b) {
    out << "o block_" << b << '\n';
    for (const BlockFace& f : v.blocks[b].faces) {
      out << 'f';
      for (int p : f.loop) out << ' ' << index[p] + 1;
      out << '\n';
    }
  }
}

void writePly(const Voussoirs& v, std::ostream& out) {
  std::vector<int> index;
  const std::vector<int> used = usedPoints(v, index);
  size_t faces = 0;
  for (const Block& b : v.blocks) faces += b.faces.size();
  out << "ply\nformat ascii 1.0\ncomment masonry blocks (formfind blocks); kind: 0 top, 1 bottom, 2 joint, 3 side, 4 cut\n"
      << "element vertex " << used.size() << "\nproperty double x\nproperty double y\nproperty double z\n"
      << "element face " << faces << "\nproperty list int int vertex_indices\nproperty int block\nproperty uchar kind\n"
      << "end_header\n";
  for (int p : used)
    out << formatDouble(v.points[p].x()) << ' ' << formatDouble(v.points[p].y()) << ' ' << formatDouble(v.points[p].z())
        << '\n';
  for (size_t b = 0; b < v.blocks.size(); ++b)
    for (const BlockFace& f : v.blocks[b].faces) {
      out << f.loop.size();
      for (int p : f.loop) out << ' ' << index[p];
      out << ' ' << b << ' ' << static_cast<int>(f.kind) << '\n';
    }
}

void writeCsv(const BlockCut& cut, double density, std::ostream& out) {
  CsvWriter csv(out);
  csv.row("block", "vertex", "volume", "mass", "top_area", "max_joint_angle_deg");
  for (size_t b = 0; b < cut.blocks.blocks.size(); ++b) {
    const Block& block = cut.blocks.blocks[b];
    csv.row(static_cast<long>(b), block.vertex, block.volume, density * block.volume, block.top_area,
            block.max_joint_angle_deg);
  }
}

// The outlines of a block's faces of one kind: their edges that no other face of that kind runs
// the other way, chained into closed loops.
std::vector<std::vector<int>> outlines(const Block& block, BlockFaceKind kind) {
  std::unordered_set<std::uint64_t> edges;
  for (const BlockFace& f : block.faces)
    if (f.kind == kind)
      for (size_t k = 0; k < f.loop.size(); ++k) edges.insert(edgeKey(f.loop[k], f.loop[(k + 1) % f.loop.size()]));
  std::unordered_map<int, int> next;
  for (std::uint64_t e : edges) {
    const int a = static_cast<int>(e >> 32), b = static_cast<int>(e & 0xffffffffu);
    if (!edges.count(edgeKey(b, a))) next[a] = b;
  }
  std::vector<std::vector<int>> loops;
  std::unordered_set<int> done;
  for (const BlockFace& f : block.faces) {
    if (f.kind != kind) continue;
    for (int start : f.loop) {
      if (!next.count(start) || done.count(start)) continue;
      std::vector<int> loop;
      for (int p = start; !done.count(p) && next.count(p); p = next[p]) {
        done.insert(p);
        loop.push_back(p);
      }
      if (loop.size() >= 3) loops.push_back(std::move(loop));
    }
  }
  return loops;
}

void writePolyline3d(DL_WriterA& dw, const DL_Attributes& layer, const std::vector<Eigen::Vector3d>& points,
                     const std::vector<int>& loop) {
  dw.entity("POLYLINE");
  dw.dxfString(100, "AcDbEntity");
  dw.entityAttributes(layer);
  dw.dxfString(100, "AcDb3dPolyline");
  dw.dxfInt(66, 1);
  dw.coord(10, 0.0, 0.0, 0.0);
  dw.dxfInt(70, 9);  // closed, 3D
  for (int p : loop) {
    dw.entity("VERTEX");
    dw.dxfString(100, "AcDbEntity");
    dw.entityAttributes(layer);
    dw.dxfString(100, "AcDbVertex");
    dw.dxfString(100, "AcDb3dPolylineVertex");
    dw.coord(10, points[p].x(), points[p].y(), points[p].z());
    dw.dxfInt(70, 32);
  }
  dw.entity("SEQEND");
  dw.dxfString(100, "AcDbEntity");
  dw.entityAttributes(layer);
}

void writeDxfOutlines(const Voussoirs& v, const std::string& unit, const std::string& path) {
  struct Layer {
    const char* name;
    BlockFaceKind kind;
  };
  const Layer layers[] = {{"BLOCK_TOP", BlockFaceKind::Top}, {"BLOCK_BOTTOM", BlockFaceKind::Bottom},
                          {"SUPPORT_CUT", BlockFaceKind::Cut}};
  std::vector<std::pair<int, std::vector<int>>> polylines;  // (layer, loop)
  long entities = 0;
  for (int l = 0; l < 3; ++l)
    for (const Block& b : v.blocks)
      for (auto& loop : outlines(b, layers[l].kind)) {
        entities += 2 + static_cast<long>(loop.size());
        polylines.emplace_back(l, std::move(loop));
      }
  if (entities > 0x3FFFFFFFL) throw Error("too many DXF entities for one file");
  writeDxfFile(path, unit, {{"BLOCK_TOP", 3}, {"BLOCK_BOTTOM", 4}, {"SUPPORT_CUT", 1}}, entities,
               [&](DL_Dxf&, DL_WriterA& dw) {
                 dw.sectionEntities();
                 for (const auto& [l, loop] : polylines) writePolyline3d(dw, dxfOnLayer(layers[l].name), v.points, loop);
                 dw.sectionEnd();
               });
}

}  // namespace

nlohmann::json blockReport(const BlockCut& cut, const BlockOptions& options, const BlockSource& source) {
  const Voussoirs& v = cut.blocks;
  double volume = 0;
  int springers = 0;
  for (const Block& b : v.blocks) {
    volume += b.volume;
    springers += b.springer ? 1 : 0;
  }
  nlohmann::json thickness = {{"min", cut.thickness.minCoeff()}, {"max", cut.thickness.maxCoeff()}};
  if (!options.thickness_csv.empty()) thickness["file"] = options.thickness_csv;
  return {{"source", source.dir},
          {"surface", cut.surface_file},
          {"source_converged", source.converged},
          {"cells", toString(v.cells)},
          {"unit", source.unit},
          {"thickness", thickness},
          {"friction_deg", options.friction_deg},
          {"density", options.density},
          {"blocks", v.blocks.size()},
          {"springers", springers},
          {"joints", cut.joints.count},
          {"joints_without_member", cut.joints.without_member},
          {"joint_angle_deg", {{"max", cut.joints.max_deg}, {"p95", cut.joints.p95_deg}, {"over_friction", cut.joints.over_friction}}},
          {"volume",
           {{"blocks", volume},
            {"cut_at_supports", v.cut_volume},
            {"shell_solid", v.shell_solid_volume},
            {"relative_difference", std::abs(volume + v.cut_volume - v.shell_solid_volume) / v.shell_solid_volume}}},
          {"mass", options.density * volume},
          {"free_blocks_below_support", v.free_blocks_below_support},
          {"files", blockFileNames()},
          {"seconds", source.seconds}};
}

void writeBlockFolder(const std::string& dir, const BlockCut& cut, const BlockOptions& options, BlockSource source) {
  std::error_code ec;
  if (!source.dir.empty() && fs::equivalent(dir, source.dir, ec))
    throw Error("-o " + dir + " is the result folder itself, whose report.json the blocks' report would replace: "
                "write the blocks to a folder of their own");
  const bool created = !fs::exists(dir, ec);
  try {
    prepareOutputFolder(dir);
    AtomicFileSet files;
    auto in = [&](const char* name) { return (fs::path(dir) / name).string(); };
    files.write(in("blocks.step"), [&](const std::string& p) { writeBlocksStep(cut.blocks, source.unit, p); });
    files.write(in("blocks.dxf"), [&](const std::string& p) { writeDxfOutlines(cut.blocks, source.unit, p); });
    files.write(in("blocks.obj"), [&](const std::string& p) {
      writeFileAtomically(p, [&](std::ostream& out) { writeObj(cut.blocks, out); });
    });
    files.write(in("blocks.ply"), [&](const std::string& p) {
      writeFileAtomically(p, [&](std::ostream& out) { writePly(cut.blocks, out); });
    });
    files.write(in("blocks.csv"), [&](const std::string& p) {
      writeFileAtomically(p, [&](std::ostream& out) { writeCsv(cut, options.density, out); });
    });
    files.write(in("report.json"), [&](const std::string& p) { writeJsonFile(p, blockReport(cut, options, source)); });
    files.commit();
  } catch (...) {
    if (created) fs::remove(dir, ec);  // only if it is still empty
    throw;
  }
}

}  // namespace ff
