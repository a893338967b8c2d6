// formfind export DIR --format step|iges|dxf|obj|ply|stl|csv [--thickness T] [--spheres] [--members] [--force-diagram]
//                     [--unit m] -o FILE: a result folder to CAD and mesh formats (export.h).
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

#include <nlohmann/json.hpp>

#include "formfinding/base/format_number.h"
#include "formfinding/cli/command_registry.h"
#include "formfinding/export/export.h"
#include "formfinding/export/members_csv.h"
#include "formfinding/io/result_folder_reader.h"

namespace {

// The export itself does not refuse a result marked "converged": false (a designer may want to
// look at it in CAD), but says so.
void warnIfNotConverged(const std::string& dir) {
  std::ifstream in(std::filesystem::path(dir) / "report.json");
  const nlohmann::json report = nlohmann::json::parse(in, nullptr, false);
  if (report.is_object() && report.value("converged", true) == false)
    std::fprintf(stderr, "formfind export: warning: %s is marked \"converged\": false (see its report.json); exporting it anyway\n",
                 dir.c_str());
}

struct ExportArgs {
  std::string dir, format, out, unit = "m";
  double thickness = 0;
  bool spheres = false, members = false, force_diagram = false;
};

ff::cli::CommandRegistrar registrar(
    "export", "Export a solve or packing result folder to STEP, IGES, DXF, OBJ, PLY, STL or CSV",
    [](CLI::App& sub) {
      auto args = std::make_shared<ExportArgs>();
      sub.add_option("DIR", args->dir, "result folder of formfind solve (or formfind pack)")->required();
      sub.add_option("--format", args->format,
                     "step, iges, dxf, obj, ply, stl or csv (default: from the -o extension)");
      sub.add_option("-o,--output", args->out,
                     "output file; for csv, FILE.csv gives FILE_members.csv and FILE_supports.csv")
          ->required();
      sub.add_option("--thickness", args->thickness,
                     "step/iges: a closed solid this thick (result units), the shell as its middle surface");
      sub.add_flag("--spheres", args->spheres, "step/iges/dxf: add the packing's spheres (spheres.csv)");
      sub.add_flag("--members", args->members, "dxf: one LINE per member on layer MEMBERS");
      sub.add_flag("--force-diagram", args->force_diagram,
                   "dxf: the force diagram (z = 0) on FORCE_* layers, with the free edges' dual points p_c");
      sub.add_option("--unit", args->unit, "length unit stated in the file: m, mm, cm, ft, in (default m)");
      return [args]() {
        const auto start = std::chrono::steady_clock::now();
        ff::ExportOptions options;
        options.format = args->format.empty() ? ff::exportFormatFromFileName(args->out)
                                              : ff::parseExportFormat(args->format);
        options.thickness = args->thickness;
        options.spheres = args->spheres;
        options.members = args->members;
        options.force_diagram = args->force_diagram;
        options.unit = args->unit;
        options.validate();
        ff::exportResult(args->dir, options, args->out);
        warnIfNotConverged(args->dir);
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        std::string written = args->out;
        if (options.format == ff::ExportFormat::Csv) {
          const auto [m, s] = ff::membersCsvPaths(args->out);
          written = m + " and " + s;
        }
        std::printf("export: %s%s%s%s%s -> %s (%.2f s)\n", ff::exportFormatName(options.format).c_str(),
                    options.thickness > 0 ? (", solid of thickness " + ff::formatNumber(options.thickness)).c_str() : "",
                    options.spheres ? ", spheres" : "", options.members ? ", members" : "",
                    options.force_diagram ? ", force diagram" : "", written.c_str(), seconds);
        return 0;
      };
    });

}  // namespace
