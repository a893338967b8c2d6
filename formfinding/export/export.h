#pragma once
// Export of a result folder (see result_folder_reader.h) to CAD and mesh formats: the one entry
// point the `formfind export` command, the solve's project "export" list and the GUI call.
//
//   step, iges  the shell as one B-rep shell of planar faces (one per triangle, edges shared),
//               or with thickness > 0 one closed solid; with spheres the packing's spheres as
//               named solids in an assembly "spheres" beside it (step_export.h)
//   dxf         3DFACEs on layer SHELL, members as LINEs on MEMBERS, spheres as CIRCLEs on
//               SPHERES, the force diagram on FORCE_* layers (dxf_export.h)
//   obj, ply, stl  the triangle mesh; PLY with per-vertex properties (mesh_export.h)
//   csv         FILE_members.csv and FILE_supports.csv for -o FILE.csv (members_csv.h)
//
// Lengths are written as they are in the result (the project's unit); `unit` only states that
// unit in the file (STEP/IGES unit entities, DXF $INSUNITS), nothing is rescaled.
// Every file is written to a temporary name and renamed, so a failure leaves no partial file
// and keeps an earlier file of the same name. formfind solve stages its exports in the result's
// AtomicFileSet instead (stageExports), so they are replaced together with the result.
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace ff {

class AtomicFileSet;
struct ResultFolder;

enum class ExportFormat { Step, Iges, Dxf, Obj, Ply, Stl, Csv };

// "step" (also "stp"), "iges" ("igs"), "dxf", "obj", "ply", "stl", "csv", case-insensitive;
// throws ff::Error listing the formats otherwise.
ExportFormat parseExportFormat(const std::string& name);
std::string exportFormatName(ExportFormat format);   // "step", "iges", ...
// The format an output file name implies by its extension (.step/.stp, .iges/.igs, .dxf, ...);
// throws ff::Error when the extension is not one of them.
ExportFormat exportFormatFromFileName(const std::string& file);

struct ExportOptions {
  ExportFormat format = ExportFormat::Step;
  // > 0: a closed solid of this thickness (result length unit), offset by ±thickness/2 along
  // the vertex normals, the result shell being its middle surface. step and iges only. 0: the
  // shell surface.
  double thickness = 0;
  bool spheres = false;  // the packing's spheres (spheres.csv in the folder): step, iges, dxf
  bool members = false;  // one LINE per edge on layer MEMBERS: dxf (csv always has members)
  bool force_diagram = false;  // the force diagram with the free chains' p_c on FORCE_* layers: dxf (dxf_export.h)
  std::string unit = "m";  // "m", "mm", "cm", "ft", "in": the length unit stated in the file

  // Throws ff::Error naming the option: negative/non-finite thickness, thickness, spheres,
  // members or force_diagram with a format that cannot carry them, an unknown unit.
  void validate() const;
};

// Reads result_dir, checks options against it (e.g. --spheres needs spheres.csv, csv needs a
// solve folder) and writes output_file (for csv: the two files derived from it, see
// membersCsvPaths in members_csv.h). The file extension must match the format. Throws ff::Error
// (one line) on any failure; nothing is left at output_file then.
void exportResult(const std::string& result_dir, const ExportOptions& options, const std::string& output_file);

// One entry of a project's "export" list:
//   {"format": "step", "file": "shell.step", "thickness": 0.12, "spheres": false,
//    "members": false, "force_diagram": false, "unit": "m"}
// "format" or "file" is required (the other is derived: file = "shell.<format>", format from
// the file's extension); "unit" defaults to the project's unit.
struct ExportRequest {
  ExportOptions options;
  std::string file;  // relative paths are relative to the result folder
};

// Parses the "export" list; unknown keys, wrong types and invalid options throw ff::Error
// naming the entry ("export[2].thickness: ...").
std::vector<ExportRequest> parseExportList(const nlohmann::json& list, const std::string& default_unit = "m");

// The files a request writes for result_dir (relative files resolved against result_dir; csv:
// the members and the supports file, see membersCsvPaths).
std::vector<std::string> exportFiles(const std::string& result_dir, const ExportRequest& request);

// Runs every request on result_dir (relative files resolved against result_dir) and returns
// the paths written. Each file is replaced on its own: a failure at the second request leaves
// the first one written.
std::vector<std::string> runExports(const std::string& result_dir, const std::vector<ExportRequest>& requests);

// Stages every request in `files`, written from `result` (relative files resolved against
// result.dir): the result that is committed with them, e.g. read back from the same set with
// readResultFolder(dir, locate) before its commit. The checks are those of exportResult. Nothing
// is visible before files.commit(); a failure throws ff::Error (naming the final file) before
// anything is committed, and the uncommitted set removes what it staged, so an earlier result and
// its exports stay as they were. Returns the paths staged, in the order of runExports.
std::vector<std::string> stageExports(AtomicFileSet& files, const ResultFolder& result,
                                      const std::vector<ExportRequest>& requests);

}  // namespace ff
