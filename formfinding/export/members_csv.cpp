#include "formfinding/export/members_csv.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <ostream>

#include "formfinding/base/atomic_file.h"
#include "formfinding/base/csv.h"
#include "formfinding/base/error.h"
#include "formfinding/io/result_folder_reader.h"

namespace ff {

std::pair<std::string, std::string> membersCsvPaths(const std::string& output_file) {
  std::string stem = output_file;
  if (stem.size() >= 4) {
    std::string ext = stem.substr(stem.size() - 4);
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (ext == ".csv") stem.resize(stem.size() - 4);
  }
  return {stem + "_members.csv", stem + "_supports.csv"};
}

namespace {

void requireForces(const ResultFolder& r) {
  if (!r.has_solve_data)
    throw Error(r.dir + " is a packing folder without forces: export csv from the folder of formfind solve");
}

}  // namespace

void writeMembersTable(const ResultFolder& r, std::ostream& out) {
  requireForces(r);
  CsvWriter csv(out);
  csv.row("i", "j", "length", "force_density", "axial_force");
  for (Eigen::Index e = 0; e < r.edges.rows(); ++e) {
    const int i = r.edges(e, 0), j = r.edges(e, 1);
    csv.row(i, j, (r.positions.row(j) - r.positions.row(i)).norm(), r.force_densities[e], r.axial_forces[e]);
  }
}

void writeSupportsTable(const ResultFolder& r, std::ostream& out) {
  requireForces(r);
  CsvWriter csv(out);
  csv.row("id", "x", "y", "z", "reaction_x", "reaction_y", "reaction_z");
  for (int i = 0; i < r.numVertices(); ++i)
    if (r.support[i])
      csv.row(i, r.positions(i, 0), r.positions(i, 1), r.positions(i, 2), r.reactions(i, 0), r.reactions(i, 1),
              r.reactions(i, 2));
}

void writeMembersCsv(const ResultFolder& r, const std::string& output_file) {
  requireForces(r);
  // Named, not a structured binding: the lambda below captures supports_path (C++17).
  const std::pair<std::string, std::string> paths = membersCsvPaths(output_file);
  const std::string &members_path = paths.first, &supports_path = paths.second;
  auto writeMembers = [&](std::ostream& out) { writeMembersTable(r, out); };
  auto writeSupports = [&](std::ostream& out) { writeSupportsTable(r, out); };
  // The members file is complete and checked in its temporary before the supports file is
  // written; only then are both renamed (supports first). A failure anywhere before leaves both
  // names untouched.
  writePathAtomically(
      members_path,
      [&](const std::string& tmp) {
        {
          std::ofstream out(tmp, std::ios::trunc);
          if (!out) return false;
          writeMembers(out);
          out.close();
          if (out.fail()) return false;
        }
        writeFileAtomically(supports_path, writeSupports);
        return true;
      },
      "members CSV");
}

}  // namespace ff
