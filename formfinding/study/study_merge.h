#pragma once
// Joining the output folders of a study's shards (study_runner.h) into one.
#include <string>
#include <vector>

namespace ff {

struct MergeResult {
  int cases = 0;          // rows in the merged summary
  int duplicates = 0;     // identical rows found in more than one input
  int total_cases = 0;    // the study's case count
  std::vector<std::string> missing;  // case indices not present in any input (names unknown): "#3"
};

// Joins shard folders: case folders are copied into out_dir/cases/ (each case.json last, so an
// interrupted merge never leaves a folder that looks complete), summaries joined in index order
// (study_summary.h, shard "merged"). The same case in two inputs must have the same input hash
// and row (ignoring seconds), else ff::Error names it; inputs from different studies (base,
// columns, sweep keys or case count differ) are refused, as is a folder without summary.json.
MergeResult mergeStudies(const std::vector<std::string>& input_dirs, const std::string& out_dir);

}  // namespace ff
