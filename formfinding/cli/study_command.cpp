// formfind study STUDY.json -o DIR [--jobs N] [--shard i/N [--summary-dir D]] [--no-resume] [--isolate]
// formfind study STUDY.json -o DIR --slurm [--slurm-opts "..."] [--shards N] [--dry-run]
// formfind study --merge DIR1 DIR2 ... -o DIR
// Runs a load-case / parameter study (formfinding/study.h): one result folder per case in
// DIR/cases/NAME, DIR/summary.csv, summary.json, summary.svg. Prints one line per finished case.
// --slurm writes DIR/slurm/study.sbatch (a job array, one task per shard) and merge.sbatch
// (slurm_array.h), submits both with sbatch and prints the job ids; --dry-run only writes them.
// Exit 0 when the study ran or was submitted (even if some cases failed: the last line says how
// many); 1 for a bad study file, bad options, an unusable DIR, a merge conflict, or sbatch missing
// or refusing a job.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "formfinding/base/error.h"
#include "formfinding/cli/command_registry.h"
#include "formfinding/study/slurm_array.h"
#include "formfinding/study/study.h"

namespace {

struct StudyArgs {
  std::string study, out, shard, summary_dir, slurm_opts;
  std::vector<std::string> merge;
  int jobs = 0, shards = 0;
  bool no_resume = false, slurm = false, dry_run = false, isolate = false;
};

void parseShard(const std::string& text, ff::StudyOptions& o) {
  const auto slash = text.find('/');
  try {
    if (slash == std::string::npos) throw std::invalid_argument("no slash");
    size_t used = 0;
    o.shard_index = std::stoi(text.substr(0, slash), &used);
    if (used != slash) throw std::invalid_argument("index");
    const std::string n = text.substr(slash + 1);
    o.shard_count = std::stoi(n, &used);
    if (used != n.size()) throw std::invalid_argument("count");
  } catch (const std::exception&) {
    throw ff::Error("--shard must be i/N with integers 0 <= i < N, e.g. --shard 0/4 (got \"" + text + "\")");
  }
}

int runMerge(const StudyArgs& a) {
  if (!a.study.empty()) throw ff::Error("give either a STUDY file to run or --merge DIR1 DIR2 ..., not both");
  const ff::MergeResult m = ff::mergeStudies(a.merge, a.out);
  std::printf("study: merged %zu folder(s): %d of %d case(s)%s into %s\n", a.merge.size(), m.cases, m.total_cases,
              m.duplicates ? (" (" + std::to_string(m.duplicates) + " identical duplicate(s))").c_str() : "",
              a.out.c_str());
  if (!m.missing.empty()) {
    std::string list;
    for (size_t k = 0; k < m.missing.size() && k < 20; ++k) list += (k ? " " : "") + m.missing[k];
    std::printf("study: %zu case(s) missing (run their shards): %s%s\n", m.missing.size(), list.c_str(),
                m.missing.size() > 20 ? " ..." : "");
  }
  return 0;
}

void printOutcome(const ff::CaseOutcome& o, int done, int total) {
  std::string what;
  switch (o.status) {
    case ff::CaseStatus::Converged: what = "converged"; break;
    case ff::CaseStatus::NotConverged: what = "NOT converged: " + o.error; break;
    case ff::CaseStatus::Failed: what = "FAILED: " + o.error; break;
    case ff::CaseStatus::Skipped:
      what = std::string("skipped (complete, same inputs") + (o.previously_converged ? ")" : ", not converged)");
      break;
  }
  const auto h = o.row.value("max_height", nlohmann::json());
  std::printf("  [%d/%d] %-28s %s", done, total, o.name.c_str(), what.c_str());
  if (h.is_number() && o.status != ff::CaseStatus::Failed) std::printf("  max height %.6g", h.get<double>());
  std::printf("  (%.2f s)\n", o.seconds);
  std::fflush(stdout);
}

int runHere(const StudyArgs& a) {
  ff::StudyOptions options;
  options.jobs = a.jobs;
  options.resume = !a.no_resume;
  options.summary_dir = a.summary_dir;
  options.isolate = a.isolate;
  if (!a.shard.empty()) parseShard(a.shard, options);
  options.validate();
  const ff::Study study = ff::loadStudy(a.study);
  int mine = 0;
  for (const auto& c : study.cases) mine += c.index % options.shard_count == options.shard_index;
  std::printf("study: %s, %zu case(s)%s, base %s -> %s\n", a.study.c_str(), study.cases.size(),
              options.shard_count > 1 ? (", shard " + a.shard + ": " + std::to_string(mine) + " case(s)").c_str() : "",
              study.base_path.c_str(), a.out.c_str());
  std::fflush(stdout);
  const ff::StudyRunResult r = ff::runStudy(study, a.out, options, printOutcome);
  const std::string summary = a.summary_dir.empty() ? a.out : a.summary_dir;
  std::printf("study: %zu case(s) in %.2f s: %d converged, %d not converged, %d failed, %d skipped -> %s/summary.csv\n",
              r.outcomes.size(), r.seconds, r.converged, r.not_converged, r.failed, r.skipped, summary.c_str());
  return 0;
}

int runOnSlurm(const StudyArgs& a) {
  if (!a.shard.empty() || !a.summary_dir.empty())
    throw ff::Error("--slurm chooses the shards itself: leave out --shard and --summary-dir (use --shards N)");
  if (a.isolate) throw ff::Error("--slurm isolates every case already: leave out --isolate");
  ff::SlurmArrayOptions options;
  options.shards = a.shards;
  options.sbatch_options = a.slurm_opts;
  options.jobs = a.jobs;
  options.resume = !a.no_resume;
  options.formfind = std::filesystem::read_symlink("/proc/self/exe").string();
  ff::Study study = ff::loadStudy(a.study);
  study.path = std::filesystem::absolute(a.study).lexically_normal().string();
  const ff::SlurmArrayPlan plan = ff::planSlurmArray(study, a.out, options);
  const std::string slurm = (std::filesystem::path(a.out) / "slurm").string();
  const std::string shards = ff::slurmArrayList(plan.pending_shards);
  const auto printPlan = [&] {
    std::printf("study: %s, %zu case(s) in %d shard(s): %d case(s) to run in %zu task(s)%s -> %s\n", a.study.c_str(),
                study.cases.size(), plan.shard_count, plan.pending_cases, plan.pending_shards.size(),
                shards.empty() ? "" : (" (shards " + shards + ")").c_str(), a.out.c_str());
  };
  if (a.dry_run) {
    ff::writeSlurmScripts(study, a.out, options, plan);
    printPlan();
    std::printf("study: wrote %s/study.sbatch and %s/merge.sbatch (--dry-run: nothing submitted)\n", slurm.c_str(),
                slurm.c_str());
    return 0;
  }
  const ff::SlurmSubmission jobs = ff::submitSlurmArray(study, a.out, options, plan);
  printPlan();
  if (jobs.array_job.empty())
    std::printf("study: every case is complete: submitted merge job %s -> %s/summary.csv\n", jobs.merge_job.c_str(),
                a.out.c_str());
  else
    std::printf("study: submitted array job %s (%zu task(s)) and merge job %s (after it) -> %s/summary.csv\n",
                jobs.array_job.c_str(), plan.pending_shards.size(), jobs.merge_job.c_str(), a.out.c_str());
  std::printf("study: squeue --jobs=%s%s%s; logs in %s/logs\n", jobs.array_job.c_str(), jobs.array_job.empty() ? "" : ",",
              jobs.merge_job.c_str(), slurm.c_str());
  return 0;
}

ff::cli::CommandRegistrar registrar(
    "study", "Run a load-case / parameter study (cases, sweeps) in parallel, resumable, shardable; or merge shards",
    [](CLI::App& sub) {
      auto a = std::make_shared<StudyArgs>();
      sub.add_option("STUDY", a->study, "study file (JSON: base, cases, sweep, jobs)");
      sub.add_option("-o,--output", a->out, "output folder (created if missing)")->required();
      sub.add_option("-j,--jobs", a->jobs, "parallel cases (default: the study's \"jobs\", else the core count)")
          ->check(CLI::Range(1, 4096));
      sub.add_option("--shard", a->shard, "run only the cases with index % N == i (cluster array jobs), as i/N");
      sub.add_option("--summary-dir", a->summary_dir,
                     "write this run's summary.csv/json/svg here instead of into -o (array tasks sharing one -o)");
      sub.add_option("--merge", a->merge, "merge these study/shard folders into -o DIR instead of running")
          ->expected(1, -1);
      sub.add_flag("--no-resume", a->no_resume, "run every case again, even when its complete result is in DIR");
      sub.add_flag("--isolate", a->isolate,
                   "run each case in a child process of its own: a case that crashes is recorded as failed");
      sub.add_flag("--slurm", a->slurm,
                   "submit the study to Slurm as a job array (DIR/slurm/study.sbatch) plus a merge job; "
                   "again: resubmit what is missing");
      sub.add_option("--slurm-opts", a->slurm_opts, "sbatch options for both jobs, e.g. \"--partition=short --time=30\"");
      sub.add_option("--shards", a->shards, "array tasks for --slurm (default: one per case, at most 1000)")
          ->check(CLI::Range(1, 1000000));
      sub.add_flag("--dry-run", a->dry_run, "with --slurm: write the job scripts, submit nothing");
      return [a]() -> int {
        if (!a->merge.empty()) return runMerge(*a);
        if (a->study.empty()) throw ff::Error("give a STUDY file (or --merge DIR1 DIR2 ...)");
        if (a->slurm) return runOnSlurm(*a);
        if (a->shards || a->dry_run || !a->slurm_opts.empty())
          throw ff::Error("--shards, --slurm-opts and --dry-run go with --slurm");
        return runHere(*a);
      };
    });

}  // namespace
