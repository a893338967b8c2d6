#pragma once
// Load-case and parameter studies (issue 7): many self-supporting solves of one base project,
// run in parallel, resumable, splittable into shards and merged back.
//   study_file.h     the study file and its cases
//   study_runner.h   running the cases into an output folder (resume, shards, isolation)
//   study_merge.h    joining shard folders
//   study_summary.h  summary.csv / summary.json / summary.svg (summary_plot.h)
#include "formfinding/study/study_file.h"
#include "formfinding/study/study_merge.h"
#include "formfinding/study/study_runner.h"
#include "formfinding/study/study_summary.h"
