// formfind blocks DIR --thickness T|FILE.csv [--cells dual|packing] [--friction-deg A] [--density D]
//                 [--unit m] -o OUT: cut a result folder's shell into masonry blocks (block_cut.h) and
// write them to OUT (block_files.h).
#include <charconv>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "formfinding/base/error.h"
#include "formfinding/base/format_number.h"
#include "formfinding/cli/command_registry.h"
#include "formfinding/export/block_cut.h"
#include "formfinding/export/block_files.h"
#include "formfinding/export/occt_exchange.h"
#include "formfinding/io/result_folder_reader.h"

namespace {

struct BlocksArgs {
  std::string dir, out, thickness, cells = "dual", unit = "m";
  double friction_deg = 30, density = 1;
};

// --thickness is a number, or else the path of a per-vertex CSV file.
void parseThickness(const std::string& text, ff::BlockOptions& options) {
  double value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec == std::errc() && ptr == end) {
    options.thickness = value;
    return;
  }
  std::error_code fs_ec;
  if (!std::filesystem::is_regular_file(text, fs_ec))
    throw ff::Error("--thickness " + text + ": neither a number nor a CSV file (id,thickness) that exists");
  options.thickness_csv = text;
}

int runBlocks(const BlocksArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  ff::BlockOptions options;
  parseThickness(args.thickness, options);
  options.cells = ff::parseBlockCells(args.cells);
  options.friction_deg = args.friction_deg;
  options.density = args.density;
  options.validate();
  ff::occtUnit(args.unit);  // an unknown unit fails before any work
  const ff::ResultFolder result = ff::readResultFolder(args.dir);
  const ff::BlockCut cut = ff::cutIntoBlocks(result, options);
  ff::BlockSource source;
  source.dir = args.dir;
  source.converged = result.converged;
  source.unit = args.unit;
  source.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ff::writeBlockFolder(args.out, cut, options, source);
  if (!result.converged)
    std::fprintf(stderr, "formfind blocks: warning: %s is marked \"converged\": false (see its report.json); cut it anyway\n",
                 args.dir.c_str());
  const nlohmann::json report = ff::blockReport(cut, options, source);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("blocks: %zu blocks (%d springers, %s cells), %d joints: angle to the member max %s deg, p95 %s deg, "
              "%d over %s deg\n",
              cut.blocks.blocks.size(), report["springers"].get<int>(), args.cells.c_str(), cut.joints.count,
              ff::formatNumber(cut.joints.max_deg, 3).c_str(), ff::formatNumber(cut.joints.p95_deg, 3).c_str(),
              cut.joints.over_friction, ff::formatNumber(options.friction_deg).c_str());
  std::printf("  volume %s (+ %s cut at the supports; shell solid %s, relative difference %s) -> %s (%.2f s)\n",
              ff::formatNumber(report["volume"]["blocks"].get<double>()).c_str(),
              ff::formatNumber(cut.blocks.cut_volume).c_str(), ff::formatNumber(cut.blocks.shell_solid_volume).c_str(),
              ff::formatNumber(report["volume"]["relative_difference"].get<double>(), 2).c_str(), args.out.c_str(),
              seconds);
  return 0;
}

ff::cli::CommandRegistrar registrar(
    "blocks", "Cut a solve or packing result's shell into masonry blocks (voussoirs): STEP, DXF, OBJ, PLY, CSV",
    [](CLI::App& sub) {
      auto args = std::make_shared<BlocksArgs>();
      sub.add_option("DIR", args->dir, "result folder of formfind solve (or formfind pack)")->required();
      sub.add_option("--thickness", args->thickness,
                     "block thickness (result units) or a CSV file id,thickness with one row per vertex")
          ->required();
      sub.add_option("--cells", args->cells,
                     "dual: the force diagram's power cells (default); packing: the packing's incircle-tangent cells");
      sub.add_option("--friction-deg", args->friction_deg, "friction angle of the joints in degrees (default 30)");
      sub.add_option("--density", args->density, "mass per unit volume for blocks.csv's mass (default 1)");
      sub.add_option("--unit", args->unit, "length unit stated in the STEP and DXF files: m, mm, cm, ft, in (default m)");
      sub.add_option("-o,--output", args->out, "output folder (blocks.step, .dxf, .obj, .ply, .csv, report.json)")
          ->required();
      return [args]() { return runBlocks(*args); };
    });

}  // namespace
