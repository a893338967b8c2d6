#pragma once
// What another command adds to a solve's result folder (result_folder.h), e.g. formfind fit's
// target heights and deviations: vertices.csv columns after the solve's (a name and #V values
// each, written with %.17g) and report.json keys (merged over solveReport's, replacing a key of the
// same name). Without extras the files are exactly writeResultFolder's.
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "formfinding/shell/self_supporting.h"

namespace ff {

class AtomicFileSet;

struct ResultExtras {
  std::vector<std::pair<std::string, Eigen::VectorXd>> vertex_columns;
  nlohmann::json report = nlohmann::json::object();
};

// Stages the four files of result_folder.h with the extras in `files` (the caller commits).
// Throws ff::Error when a column does not have #V values (and as writeResultFolder).
void writeResultFolder(AtomicFileSet& files, const std::string& dir, const SelfSupportingResult& result,
                       const ResultExtras& extras);

}  // namespace ff
