#pragma once
// CSV export of the thrust network of a solve folder, for spreadsheets and structural tools.
//
//   <stem>_members.csv   i,j,length,force_density,axial_force   one row per edge (edges.csv
//                        order); length = 3D member length |X_j - X_i| (result unit);
//                        force_density q = stress_scale * star; axial_force = q * length
//                        (compression positive, as in edges.csv)
//   <stem>_supports.csv  id,x,y,z,reaction_x,reaction_y,reaction_z   one row per support vertex
//
// For -o FILE.csv the stem is FILE (FILE_members.csv and FILE_supports.csv are written, FILE.csv
// itself is not); without the .csv extension the stem is the whole name. Values use %.17g.
// Both files are written to temporary names first and renamed only when both succeeded.
// Throws ff::Error for a packing folder (no forces) or a write failure.
#include <ostream>
#include <string>
#include <utility>

namespace ff {

struct ResultFolder;

// {members path, supports path} for an output name.
std::pair<std::string, std::string> membersCsvPaths(const std::string& output_file);

void writeMembersCsv(const ResultFolder& result, const std::string& output_file);

// The two tables on their own (for a caller that stages both files itself, e.g. an
// AtomicFileSet); same content as writeMembersCsv, same ff::Error for a packing folder.
void writeMembersTable(const ResultFolder& result, std::ostream& out);
void writeSupportsTable(const ResultFolder& result, std::ostream& out);

}  // namespace ff
