#pragma once
// CSV files.
// Reading: a small strict reader for our input files (loads, supports, per-vertex values): a header
// line, then rows of comma-separated fields. No quoting: fields must not contain commas.
// Whitespace (and a trailing \r) around every field is trimmed; blank lines and lines whose first
// non-blank character is '#' are skipped. Every error is an ff::Error naming file:line.
// Writing: CsvWriter, rows of numbers and text in the form the reader and the snapshot tests expect.
#include <charconv>
#include <ostream>
#include <string>
#include <string_view>
#include <type_traits>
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

// Writes CSV rows to a stream, buffered (the stream gets the text every few MiB, at flush() and at
// destruction; check the stream's state after flush()). One row is one line ending in '\n', fields
// joined by the separator: ',' for CSV, ' ' for whitespace-separated text such as OBJ's "v x y z"
// lines. A field is an integer (decimal), a floating-point number (as printf's "%.17g",
// locale-independent: reads back bitwise-equal; non-finite values as printf prints them: "nan",
// "-nan", "inf", "-inf") or text, written as given: quote text that may hold ',', '"' or a line
// break with csvQuoted() first.
class CsvWriter {
 public:
  explicit CsvWriter(std::ostream& out, char separator = ',') : out_(out), separator_(separator) {}
  ~CsvWriter() { flush(); }
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  template <typename... Fields>
  void row(const Fields&... fields) {
    bool first = true;
    ((separate(first), append(fields)), ...);
    endRow();
  }
  void row(const std::vector<std::string>& fields);
  void flush();

 private:
  void separate(bool& first) {
    if (!first) buffer_ += separator_;
    first = false;
  }
  template <typename T>
  void append(const T& value) {
    static_assert(!std::is_same_v<T, bool>, "write a bool as 0/1 or as text");
    if constexpr (std::is_integral_v<T>) {
      char text[24];
      buffer_.append(text, std::to_chars(text, text + sizeof text, value).ptr);
    } else if constexpr (std::is_floating_point_v<T>) {
      appendDouble(static_cast<double>(value));
    } else {
      buffer_ += std::string_view(value);
    }
  }
  void appendDouble(double value);
  void endRow();

  std::ostream& out_;
  char separator_;
  std::string buffer_;
};

// RFC 4180 quoting: `text` as it is unless it holds ',', '"', '\n' or '\r'; then in double
// quotes, with every '"' doubled.
std::string csvQuoted(const std::string& text);

}  // namespace ff
