#include "formfinding/base/csv.h"

#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string_view>

#include "formfinding/base/error.h"

namespace ff {

namespace {

std::string_view trim(std::string_view s) {
  auto space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; };
  while (!s.empty() && space(s.front())) s.remove_prefix(1);
  while (!s.empty() && space(s.back())) s.remove_suffix(1);
  return s;
}

std::string quoteField(const std::string& s) {
  std::string out = "'";
  for (char c : s.substr(0, 40)) out += (c >= 32 && c < 127) ? c : '?';
  if (s.size() > 40) out += "...";
  return out + "'";
}

std::string joinHeader(const std::vector<std::string>& header) {
  std::string out;
  for (const auto& h : header) out += (out.empty() ? "" : ",") + h;
  return out;
}

// A field without its leading '+', and "FILE:LINE: column NAME" for messages.
struct Field {
  const std::string& text;
  std::string_view digits;
  std::string where;
};

Field fieldOf(const CsvTable& t, size_t row, int col) {
  const std::string& text = t.rows.at(row).at(static_cast<size_t>(col));
  std::string_view digits = text;
  if (!digits.empty() && digits[0] == '+') digits.remove_prefix(1);
  return {text, digits,
          t.path + ":" + std::to_string(t.line_numbers.at(row)) + ": column " + t.header[static_cast<size_t>(col)]};
}

}  // namespace

int CsvTable::column(const std::string& name) const {
  for (size_t c = 0; c < header.size(); ++c)
    if (header[c] == name) return static_cast<int>(c);
  throw Error(path + ": no column '" + name + "' (the header is '" + joinHeader(header) +
              "'; add the column or fix its name)");
}

double CsvTable::number(size_t row, int col) const {
  const auto [field, s, where] = fieldOf(*this, row, col);
  double value = 0;
  const auto result = std::from_chars(s.data(), s.data() + s.size(), value);
  if (s.empty() || result.ec == std::errc::invalid_argument || result.ptr != s.data() + s.size())
    throw Error(where + ": " + (field.empty() ? std::string("empty field") : quoteField(field) + " is not a number") +
                " (write a plain decimal number such as 1.5 or 2e-3)");
  if (result.ec == std::errc::result_out_of_range)
    throw Error(where + ": " + quoteField(field) + " is out of the range of double precision numbers");
  if (!std::isfinite(value))
    throw Error(where + ": " + quoteField(field) + " is not a finite number (give a finite value)");
  return value;
}

long CsvTable::integer(size_t row, int col) const {
  const auto [field, s, where] = fieldOf(*this, row, col);
  long value = 0;
  const auto result = std::from_chars(s.data(), s.data() + s.size(), value);
  if (s.empty() || result.ec == std::errc::invalid_argument || result.ptr != s.data() + s.size())
    throw Error(where + ": " + (field.empty() ? std::string("empty field") : quoteField(field) + " is not an integer") +
                " (write a whole number such as 12)");
  if (result.ec == std::errc::result_out_of_range) throw Error(where + ": " + quoteField(field) + " is too large");
  return value;
}

CsvTable readCsv(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw Error("cannot read " + path + ": no such file (check the path)");
  if (std::filesystem::is_directory(path, ec))
    throw Error("cannot read " + path + ": it is a folder, not a CSV file (give the file's path)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot read " + path + ": " + std::strerror(errno) + " (check the file's permissions)");
  CsvTable table;
  table.path = path;
  std::string line;
  int line_number = 0;
  bool have_header = false;
  std::vector<std::string> fields;
  while (std::getline(in, line)) {
    ++line_number;
    if (line_number == 1 && line.compare(0, 3, "\xEF\xBB\xBF") == 0) line.erase(0, 3);  // UTF-8 byte order mark
    const std::string_view content = trim(line);
    if (content.empty() || content[0] == '#') continue;
    fields.clear();
    size_t start = 0;
    while (true) {
      const size_t comma = content.find(',', start);
      const std::string_view field = content.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
      fields.emplace_back(trim(field));
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
    if (!have_header) {
      for (size_t c = 0; c < fields.size(); ++c) {
        if (fields[c].empty())
          throw Error(path + ":" + std::to_string(line_number) + ": column " + std::to_string(c + 1) +
                      " of the header has no name (the first line must name every column, e.g. 'id,value')");
        for (size_t d = 0; d < c; ++d)
          if (fields[d] == fields[c])
            throw Error(path + ":" + std::to_string(line_number) + ": column name " + quoteField(fields[c]) +
                        " appears twice in the header (rename one)");
      }
      table.header = fields;
      have_header = true;
      continue;
    }
    if (fields.size() != table.header.size())
      throw Error(path + ":" + std::to_string(line_number) + ": " + std::to_string(fields.size()) +
                  " fields but the header '" + joinHeader(table.header) + "' has " +
                  std::to_string(table.header.size()) + " (fields must not contain commas)");
    table.rows.push_back(fields);
    table.line_numbers.push_back(line_number);
  }
  if (in.bad()) throw Error("cannot read " + path + ": read failed");
  if (!have_header) throw Error(path + ": the file is empty (expected a header line such as 'id,value', then rows)");
  return table;
}

Eigen::VectorXd readVertexValues(const std::string& path, const std::string& value_column, int num_vertices,
                                 bool require_all) {
  const CsvTable table = readCsv(path);
  const int id_col = table.column("id");
  const int value_col = table.column(value_column);
  Eigen::VectorXd values = Eigen::VectorXd::Constant(num_vertices, std::numeric_limits<double>::quiet_NaN());
  std::vector<int> row_of(static_cast<size_t>(std::max(num_vertices, 0)), -1);
  for (size_t r = 0; r < table.rows.size(); ++r) {
    const std::string where = path + ":" + std::to_string(table.line_numbers[r]);
    const long id = table.integer(r, id_col);
    if (id < 0 || id >= num_vertices)
      throw Error(where + ": vertex id " + std::to_string(id) + " is out of range (the mesh has " +
                  std::to_string(num_vertices) + " vertices, ids 0 to " + std::to_string(num_vertices - 1) + ")");
    if (row_of[static_cast<size_t>(id)] >= 0)
      throw Error(where + ": vertex " + std::to_string(id) + " appears twice (also on line " +
                  std::to_string(table.line_numbers[static_cast<size_t>(row_of[static_cast<size_t>(id)])]) +
                  "; keep one row per vertex)");
    row_of[static_cast<size_t>(id)] = static_cast<int>(r);
    values[id] = table.number(r, value_col);
  }
  if (require_all)
    for (int i = 0; i < num_vertices; ++i)
      if (row_of[static_cast<size_t>(i)] < 0)
        throw Error(path + " has " + std::to_string(table.rows.size()) + " rows but the mesh has " +
                    std::to_string(num_vertices) + " vertices: vertex " + std::to_string(i) +
                    " has no value (give one row per vertex)");
  return values;
}

void CsvWriter::row(const std::vector<std::string>& fields) {
  for (size_t k = 0; k < fields.size(); ++k) {
    if (k) buffer_ += separator_;
    buffer_ += fields[k];
  }
  endRow();
}

void CsvWriter::flush() {
  out_.write(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
  buffer_.clear();
}

void CsvWriter::appendDouble(double value) {
  char text[32];
  buffer_.append(text, std::to_chars(text, text + sizeof text, value, std::chars_format::general, 17).ptr);
}

void CsvWriter::endRow() {
  buffer_ += '\n';
  if (buffer_.size() > (1u << 22)) flush();
}

std::string csvQuoted(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char ch : text) {
    if (ch == '"') quoted += '"';
    quoted += ch;
  }
  return quoted + "\"";
}

std::string formatDouble(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::general, 17);
  return std::string(buffer, result.ptr);
}

}  // namespace ff
