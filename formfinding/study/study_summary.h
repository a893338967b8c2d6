#pragma once
// The summaries of a study's output folder DIR (study.h), written through atomic_file.h:
//   DIR/summary.csv   one row per case: summaryColumns(keys) (CSV, RFC 4180 quoting, %.17g numbers,
//                     empty cells for values a failed case does not have, and for non-finite ones)
//   DIR/summary.json  {"study", "columns", "cases": [row objects + "index", "from_sweep",
//                     "parameters", "input_hash"]}
//   DIR/summary.svg   summary_plot.h
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "formfinding/study/study_file.h"

namespace ff {

// "case,method,H,rise,converged,max_height,min_dual_length,equilibrium_residual,total_load,
// total_reaction,max_axial_force,seconds,error": every study's first columns.
const std::vector<std::string>& fixedSummaryColumns();
// fixedSummaryColumns(), then for a fit study (study_file.h "command": "fit") max_deviation,
// rms_deviation, rms_deviation_relative (lengths; relative: / the plan's diameter), then the swept
// keys not already among them.
std::vector<std::string> summaryColumns(const std::vector<std::string>& sweep_keys,
                                        StudyCommand command = StudyCommand::Solve);

// Writes summary.csv, summary.json and summary.svg for rows (index order) into out_dir.
// study_info is the "study" object of summary.json ("name" titles the plot, "sweep_keys" sets
// its axes). Throws ff::Error when a file cannot be written.
void writeStudySummary(const std::string& out_dir, const nlohmann::json& study_info,
                       const std::vector<std::string>& columns, const std::vector<nlohmann::json>& rows);

}  // namespace ff
