#pragma once
// A study as a Slurm job array (formfind study --slurm): one array task per shard, then a merge.
//
// Task K of N runs
//   formfind study STUDY -o DIR --shard K/N --summary-dir DIR/slurm/shards/K --jobs J --isolate
// so every task writes its cases straight into DIR/cases (study_runner.h), each case in a process of
// its own (a case that crashes is recorded as failed, the task goes on), and its shard's summaries
// apart. The merge job depends on the array with afterany (it runs when every task has ended, a
// failed or cancelled one included) and joins the shard summaries that exist into DIR/summary.*
// (study_merge.h: it names the cases still missing). Files under DIR/slurm/:
//   study.sbatch   the array job: #SBATCH --job-name, --array (the shards submitted), --output,
//                  then one line per option of --slurm-opts
//   merge.sbatch   the merge job (--job-name, --output, the same --slurm-opts lines)
//   shards/K/      shard K's summary.csv, summary.json, summary.svg
//   logs/          the jobs' output: ARRAYJOB_TASK.out, merge-JOB.out
//   jobs.json      {"array_job", "merge_job"} of the last submission ("" when none)
// Every node must see DIR, the study, its projects' files and formfind at the same paths (a
// shared file system).
//
// Submitting again resubmits only the shards that hold a case without a complete result of its
// current inputs (study_runner.h's resume: failed, cancelled, never run); their tasks skip the
// shard's complete cases. A complete shard's summaries are written at submission; with no case
// missing only the merge job is submitted.
#include <string>
#include <vector>

#include "formfinding/study/study_file.h"
#include "formfinding/study/study_runner.h"

namespace ff {

struct SlurmArrayOptions {
  int shards = 0;              // array tasks; 0: one per case, at most 1000 (Slurm's default MaxArraySize)
  std::string sbatch_options;  // --slurm-opts: sbatch options for both jobs, as shell words
                               // ("--partition=short --time=30 -A proj"); a value that starts with '-'
                               // must be written --option=value
  int jobs = 0;                // each task's --jobs; 0: $SLURM_CPUS_PER_TASK, else 1
  bool resume = true;          // false: tasks run --no-resume, every shard is submitted
  std::string formfind;        // the executable the tasks run (an absolute path)
  // Throws ff::Error naming the problem: more shards than cases, a study without a file, options
  // that formfind sets itself (--array, --dependency, --parsable, --wrap), unbalanced quotes.
  void validate(const Study& study) const;
};

struct SlurmArrayPlan {
  int shard_count = 0;
  std::vector<int> pending_shards;     // shards to submit, ascending
  int pending_cases = 0;               // cases in them without a complete result
  std::vector<CaseOutcome> completed;  // the complete cases (Skipped outcomes), index order
  std::vector<std::string> sbatch_lines;  // the "#SBATCH ..." lines of the options
};

// What a submission into out_dir would run; reads out_dir, writes nothing. Calls validate.
SlurmArrayPlan planSlurmArray(const Study& study, const std::string& out_dir, const SlurmArrayOptions& options);

// The two job scripts' text, and writing both into out_dir/slurm/ (atomic_file.h). The array
// script lists plan.pending_shards (all shards when none is pending: it is then not submitted).
std::string slurmArrayScript(const Study& study, const std::string& out_dir, const SlurmArrayOptions& options,
                             const SlurmArrayPlan& plan);
std::string slurmMergeScript(const Study& study, const std::string& out_dir, const SlurmArrayOptions& options,
                             const SlurmArrayPlan& plan);
void writeSlurmScripts(const Study& study, const std::string& out_dir, const SlurmArrayOptions& options,
                       const SlurmArrayPlan& plan);

struct SlurmSubmission {
  std::string array_job;  // "" when no shard was pending
  std::string merge_job;
};

// Writes the scripts, refuses (ff::Error) while a job of the last submission into out_dir is still
// in squeue, replaces out_dir/slurm/shards/ by the complete shards' summaries, submits the array
// (`sbatch --parsable`) when a shard is pending and the merge job after it, and records the ids in
// jobs.json. Throws ff::Error with sbatch's own message when it refuses a job.
SlurmSubmission submitSlurmArray(const Study& study, const std::string& out_dir, const SlurmArrayOptions& options,
                                 const SlurmArrayPlan& plan);

// "0-2", "1", "0,3-5": Slurm's --array list of ascending shard numbers.
std::string slurmArrayList(const std::vector<int>& shards);

}  // namespace ff
