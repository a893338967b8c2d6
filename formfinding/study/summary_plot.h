#pragma once
// The figure of a study (study.h): DIR/summary.svg, drawn here without any plotting library.
//
// Small multiples, one panel per main figure: max_height, min_dual_length, max_axial_force and
// equilibrium_residual (log10 axis), each against the first swept key (a numeric axis with nice
// ticks when all its values are numbers, else one category per value in sweep order), one line
// per combination of the other swept keys (colour, legend below the panels). Converged cases are
// filled markers, shells that did not converge hollow ones; failed cases have no values and are
// listed under the legend with their error. Without a sweep, the x axis is the case (by index).
// Only rows with "from_sweep": true are plotted when there is a sweep (explicit cases are listed
// as a note). Rows are summary row objects as written to summary.json (keys = columns, plus
// "parameters": {key: value}, "from_sweep", "index").
// Non-finite values and, on the log axis, values <= 0 are left out.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace ff {

// A complete standalone SVG 1.1 document (UTF-8, all text XML-escaped).
std::string summaryPlotSvg(const std::vector<std::string>& sweep_keys, const std::vector<nlohmann::json>& rows,
                           const std::string& title = "");

}  // namespace ff
