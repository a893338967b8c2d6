#include "formfinding/export/export.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "formfinding/base/atomic_file.h"
#include "formfinding/base/atomic_file_set.h"
#include "formfinding/export/dxf_export.h"
#include "formfinding/base/error.h"
#include "formfinding/base/format_number.h"
#include "formfinding/export/members_csv.h"
#include "formfinding/export/mesh_export.h"
#include "formfinding/io/result_folder_reader.h"
#include "formfinding/export/step_export.h"

namespace ff {

namespace fs = std::filesystem;

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

bool knownUnit(const std::string& unit) {
  return unit == "m" || unit == "mm" || unit == "cm" || unit == "ft" || unit == "in";
}

bool isCad(ExportFormat f) { return f == ExportFormat::Step || f == ExportFormat::Iges; }

// Extensions accepted for each format (first = the default).
std::vector<std::string> extensions(ExportFormat f) {
  switch (f) {
    case ExportFormat::Step: return {".step", ".stp"};
    case ExportFormat::Iges: return {".iges", ".igs"};
    case ExportFormat::Dxf: return {".dxf"};
    case ExportFormat::Obj: return {".obj"};
    case ExportFormat::Ply: return {".ply"};
    case ExportFormat::Stl: return {".stl"};
    case ExportFormat::Csv: return {".csv"};
  }
  return {};
}

}  // namespace

ExportFormat parseExportFormat(const std::string& name) {
  const std::string n = lower(name);
  if (n == "step" || n == "stp") return ExportFormat::Step;
  if (n == "iges" || n == "igs") return ExportFormat::Iges;
  if (n == "dxf") return ExportFormat::Dxf;
  if (n == "obj") return ExportFormat::Obj;
  if (n == "ply") return ExportFormat::Ply;
  if (n == "stl") return ExportFormat::Stl;
  if (n == "csv") return ExportFormat::Csv;
  throw Error("unknown export format \"" + name + "\": use step, iges, dxf, obj, ply, stl or csv");
}

std::string exportFormatName(ExportFormat format) {
  switch (format) {
    case ExportFormat::Step: return "step";
    case ExportFormat::Iges: return "iges";
    case ExportFormat::Dxf: return "dxf";
    case ExportFormat::Obj: return "obj";
    case ExportFormat::Ply: return "ply";
    case ExportFormat::Stl: return "stl";
    case ExportFormat::Csv: return "csv";
  }
  return "?";
}

ExportFormat exportFormatFromFileName(const std::string& file) {
  const std::string ext = lower(fs::path(file).extension().string());
  for (ExportFormat f : {ExportFormat::Step, ExportFormat::Iges, ExportFormat::Dxf, ExportFormat::Obj,
                         ExportFormat::Ply, ExportFormat::Stl, ExportFormat::Csv})
    for (const auto& e : extensions(f))
      if (e == ext) return f;
  throw Error("cannot tell the export format from \"" + file +
              "\": give --format, or end the name in .step, .iges, .dxf, .obj, .ply, .stl or .csv");
}

void ExportOptions::validate() const {
  if (!std::isfinite(thickness) || thickness < 0)
    throw Error("thickness must be a number >= 0 (0 = the surface), not " + formatNumber(thickness));
  if (thickness > 0 && !isCad(format))
    throw Error("thickness applies to step and iges exports only, not " + exportFormatName(format));
  if (spheres && !(isCad(format) || format == ExportFormat::Dxf))
    throw Error("spheres apply to step, iges and dxf exports only, not " + exportFormatName(format));
  if (members && format != ExportFormat::Dxf)
    throw Error(std::string("members apply to dxf exports only") +
                (format == ExportFormat::Csv ? " (csv always writes the members)" : ""));
  if (force_diagram && format != ExportFormat::Dxf)
    throw Error("the force diagram applies to dxf exports only, not " + exportFormatName(format));
  if (!knownUnit(unit)) throw Error("unknown length unit \"" + unit + "\": use m, mm, cm, ft or in");
}

namespace {

// Fails fast, before reading and building anything, when output_file cannot be written.
void checkOutputFile(const ExportOptions& options, const std::string& output_file) {
  options.validate();
  if (output_file.empty()) throw Error("no output file given: pass -o FILE");
  const auto allowed = extensions(options.format);
  const std::string ext = lower(fs::path(output_file).extension().string());
  if (std::find(allowed.begin(), allowed.end(), ext) == allowed.end())
    throw Error("output file " + output_file + " does not end in " + allowed.front() + " for a " +
                exportFormatName(options.format) + " export: rename it or change the format");
  std::error_code ec;
  if (fs::is_directory(output_file, ec)) throw Error("output file " + output_file + " is a folder: name a file");
  const fs::path parent = fs::absolute(fs::path(output_file)).parent_path();
  if (!fs::is_directory(parent, ec))
    throw Error("cannot write " + output_file + ": folder " + parent.string() + " does not exist");
  if (::access(parent.c_str(), W_OK) != 0)
    throw Error("cannot write " + output_file + ": folder " + parent.string() + " is not writable");
}

void requireSpheres(const ResultFolder& result, const ExportOptions& options) {
  if (options.spheres && !result.has_spheres)
    throw Error("spheres requested but " + result.dir + " has no spheres.csv: run formfind pack on the shell first");
}

// Writes one export file (csv: see writeMembersCsv) from a result read or staged.
void writeExport(const ResultFolder& result, const ExportOptions& options, const std::string& output_file) {
  switch (options.format) {
    case ExportFormat::Step:
    case ExportFormat::Iges: {
      CadExportOptions cad;
      cad.thickness = options.thickness;
      cad.spheres = options.spheres;
      cad.unit = options.unit;
      if (options.format == ExportFormat::Step)
        writeStep(result, cad, output_file);
      else
        writeIges(result, cad, output_file);
      break;
    }
    case ExportFormat::Dxf: {
      DxfExportOptions dxf;
      dxf.members = options.members;
      dxf.force_diagram = options.force_diagram;
      dxf.spheres = options.spheres;
      dxf.unit = options.unit;
      writeDxf(result, dxf, output_file);
      break;
    }
    case ExportFormat::Obj:
    case ExportFormat::Ply:
    case ExportFormat::Stl: writeMeshExport(result, output_file); break;
    case ExportFormat::Csv: writeMembersCsv(result, output_file); break;
  }
}

fs::path requestPath(const std::string& result_dir, const ExportRequest& request) {
  fs::path file(request.file);
  if (file.is_relative()) file = fs::path(result_dir) / file;
  return file;
}

}  // namespace

void exportResult(const std::string& result_dir, const ExportOptions& options, const std::string& output_file) {
  checkOutputFile(options, output_file);
  const ResultFolder result = readResultFolder(result_dir);
  requireSpheres(result, options);
  writeExport(result, options, output_file);
}

std::vector<ExportRequest> parseExportList(const nlohmann::json& list, const std::string& default_unit) {
  if (list.is_null()) return {};
  if (!list.is_array()) throw Error("\"export\" must be a list of {\"format\": ..., \"file\": ...} objects");
  std::vector<ExportRequest> requests;
  for (size_t k = 0; k < list.size(); ++k) {
    const std::string where = "export[" + std::to_string(k) + "]";
    const nlohmann::json& entry = list[k];
    if (!entry.is_object()) throw Error(where + " must be an object like {\"format\": \"step\", \"file\": \"shell.step\"}");
    ExportRequest request;
    request.options.unit = default_unit;
    bool has_format = false;
    for (auto it = entry.begin(); it != entry.end(); ++it) {
      const std::string& key = it.key();
      const nlohmann::json& v = it.value();
      auto typeError = [&](const char* type) { return Error(where + "." + key + " must be " + type); };
      if (key == "format") {
        if (!v.is_string()) throw typeError("a string (step, iges, dxf, obj, ply, stl, csv)");
        request.options.format = parseExportFormat(v.get<std::string>());
        has_format = true;
      } else if (key == "file") {
        if (!v.is_string() || v.get<std::string>().empty()) throw typeError("a non-empty file name");
        request.file = v.get<std::string>();
      } else if (key == "thickness") {
        if (!v.is_number()) throw typeError("a number");
        request.options.thickness = v.get<double>();
      } else if (key == "spheres") {
        if (!v.is_boolean()) throw typeError("true or false");
        request.options.spheres = v.get<bool>();
      } else if (key == "members") {
        if (!v.is_boolean()) throw typeError("true or false");
        request.options.members = v.get<bool>();
      } else if (key == "force_diagram") {
        if (!v.is_boolean()) throw typeError("true or false");
        request.options.force_diagram = v.get<bool>();
      } else if (key == "unit") {
        if (!v.is_string()) throw typeError("a string (m, mm, cm, ft, in)");
        request.options.unit = v.get<std::string>();
      } else {
        throw Error(where + " has an unknown key \"" + key +
                    "\": use format, file, thickness, spheres, members, force_diagram, unit");
      }
    }
    if (!has_format && request.file.empty()) throw Error(where + " needs \"format\" or \"file\"");
    try {
      if (!has_format) request.options.format = exportFormatFromFileName(request.file);
      if (request.file.empty()) request.file = "shell" + extensions(request.options.format).front();
      request.options.validate();
    } catch (const Error& e) {
      throw Error(where + ": " + e.what());
    }
    requests.push_back(std::move(request));
  }
  return requests;
}

std::vector<std::string> exportFiles(const std::string& result_dir, const ExportRequest& request) {
  const std::string file = requestPath(result_dir, request).string();
  if (request.options.format != ExportFormat::Csv) return {file};
  const auto [members, supports] = membersCsvPaths(file);
  return {members, supports};
}

std::vector<std::string> runExports(const std::string& result_dir, const std::vector<ExportRequest>& requests) {
  std::vector<std::string> written;
  for (const auto& request : requests) {
    exportResult(result_dir, request.options, requestPath(result_dir, request).string());
    for (const std::string& file : exportFiles(result_dir, request)) written.push_back(file);
  }
  return written;
}

std::vector<std::string> stageExports(AtomicFileSet& files, const ResultFolder& result,
                                      const std::vector<ExportRequest>& requests) {
  std::vector<std::string> staged;
  for (const auto& request : requests) {
    const std::vector<std::string> paths = exportFiles(result.dir, request);
    checkOutputFile(request.options, requestPath(result.dir, request).string());
    requireSpheres(result, request.options);
    if (request.options.format == ExportFormat::Csv) {
      // The two tables are two files of the set (writeMembersCsv would derive its names from the
      // staging name).
      files.write(paths[0], [&](const std::string& staging) {
        writeFileAtomically(staging, [&](std::ostream& out) { writeMembersTable(result, out); });
      });
      files.write(paths[1], [&](const std::string& staging) {
        writeFileAtomically(staging, [&](std::ostream& out) { writeSupportsTable(result, out); });
      });
    } else {
      files.write(paths[0], [&](const std::string& staging) { writeExport(result, request.options, staging); });
    }
    staged.insert(staged.end(), paths.begin(), paths.end());
  }
  return staged;
}

}  // namespace ff
