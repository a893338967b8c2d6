#pragma once
// A small strict CSV reader for our input files (loads, supports, per-vertex values): a header
// line, then rows of comma-separated fields. No quoting: fields must not contain commas.
// Whitespace (and a trailing \r) around every field is trimmed; blank lines and lines whose first
// non-blank character is '#' are skipped. Every error is an ff::Error naming file:line.
#include <string>
#include <vector>

#include <Eigen/Core>

namespace ff {

struct CsvTable {
  std::vector<std::string> header;             // trimmed column names
  std::vector<std::vector<std::string>> rows;  // each of header.size() trimmed fields
  std::vector<int> line_numbers;               // 1-based file line of each row
  std::string path;                            // the file it came from (for messages)

  // Index of the column called `name` (exact match); throws ff::Error naming the missing column
  // and the header found.
  int column(const std::string& name) const;
  // Strict parse of rows[row][col] as a finite double (the whole field must be a number);
  // junk, empty, NaN or inf throw ff::Error naming file:line and the column.
  double number(size_t row, int col) const;
  // Strict parse as an integer (no fraction, no exponent, in range of long); errors as number().
  long integer(size_t row, int col) const;
};

// Reads a CSV file. Throws ff::Error if the file is missing, unreadable, empty (no header), has an
// empty or duplicate column name, or a row whose field count differs from the header's.
CsvTable readCsv(const std::string& path);

// Reads a per-vertex value file with header "id,<value_column>" (other columns allowed and
// ignored; ids 0-based). Returns a vector of size num_vertices; vertices without a row get NaN
// when require_all is false. Throws ff::Error for an id that is not an integer or out of
// [0, num_vertices), a duplicate id, a non-finite value, or (require_all) a missing vertex:
// "FILE has 9 rows but the mesh has 10 vertices: vertex 7 has no value".
Eigen::VectorXd readVertexValues(const std::string& path, const std::string& value_column, int num_vertices,
                                 bool require_all = true);

// Text that reads back to exactly the same double (%.17g, locale-independent; "nan"/"inf"/"-inf"
// for non-finite values).
std::string formatDouble(double value);

}  // namespace ff
