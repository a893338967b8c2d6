#include "formfinding/study/study_summary.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "formfinding/base/atomic_file.h"
#include "formfinding/base/csv.h"
#include "formfinding/base/json_file.h"
#include "formfinding/study/summary_plot.h"

namespace ff {

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

std::string csvCell(const json& v) {
  if (v.is_null()) return "";
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number_integer() || v.is_number_unsigned()) return v.dump();
  if (v.is_number_float()) {
    const double d = v.get<double>();
    return std::isfinite(d) ? formatDouble(d) : "";
  }
  return csvQuoted(v.is_string() ? v.get<std::string>() : v.dump());
}

void writeSummaryCsv(const std::string& path, const std::vector<std::string>& columns, const std::vector<json>& rows) {
  writeFileAtomically(path, [&](std::ostream& os) {
    CsvWriter csv(os);
    std::vector<std::string> cells;
    for (const auto& column : columns) cells.push_back(csvCell(column));
    csv.row(cells);
    for (const json& row : rows) {
      cells.clear();
      for (const auto& column : columns) cells.push_back(csvCell(row.contains(column) ? row[column] : json(nullptr)));
      csv.row(cells);
    }
  });
}

}  // namespace

const std::vector<std::string>& fixedSummaryColumns() {
  static const std::vector<std::string> columns = {
      "case",       "method",         "H",          "rise",           "converged",       "max_height",
      "min_dual_length", "equilibrium_residual", "total_load", "total_reaction", "max_axial_force", "seconds",
      "error"};
  return columns;
}

std::vector<std::string> summaryColumns(const std::vector<std::string>& sweep_keys, StudyCommand command) {
  std::vector<std::string> cols = fixedSummaryColumns();
  if (command == StudyCommand::Fit) cols.insert(cols.end(), {"max_deviation", "rms_deviation", "rms_deviation_relative"});
  for (const auto& k : sweep_keys)
    if (std::find(cols.begin(), cols.end(), k) == cols.end()) cols.push_back(k);
  return cols;
}

void writeStudySummary(const std::string& out_dir, const json& info, const std::vector<std::string>& columns,
                       const std::vector<json>& rows) {
  writeSummaryCsv((fs::path(out_dir) / "summary.csv").string(), columns, rows);
  const json summary = {{"study", info}, {"columns", columns}, {"cases", rows}};
  writeJsonFile((fs::path(out_dir) / "summary.json").string(), summary);
  std::vector<std::string> keys;
  if (info.contains("sweep_keys")) keys = info["sweep_keys"].get<std::vector<std::string>>();
  const std::string title = info.value("name", std::string());
  writeFileAtomically((fs::path(out_dir) / "summary.svg").string(),
                      [&](std::ostream& os) { os << summaryPlotSvg(keys, rows, title); });
}

}  // namespace ff
