// formfind study STUDY.json -o DIR [--jobs N] [--shard i/N] [--no-resume]
// formfind study --merge DIR1 DIR2 ... -o DIR
// Runs a load-case / parameter study (formfinding/study.h): one result folder per case in
// DIR/cases/NAME, DIR/summary.csv, summary.json, summary.svg. Prints one line per finished case.
// Exit 0 when the study ran (even if some cases failed: the last line says how many); 1 for a bad
// study file, bad options, an unusable DIR or a merge conflict.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "formfinding/cli/command_registry.h"
#include "formfinding/base/error.h"
#include "formfinding/study/study.h"

namespace {

struct StudyArgs {
  std::string study, out, shard;
  std::vector<std::string> merge;
  int jobs = 0;
  bool no_resume = false;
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

ff::cli::CommandRegistrar registrar(
    "study", "Run a load-case / parameter study (cases, sweeps) in parallel, resumable, shardable; or merge shards",
    [](CLI::App& sub) {
      auto a = std::make_shared<StudyArgs>();
      sub.add_option("STUDY", a->study, "study file (JSON: base, cases, sweep, jobs)");
      sub.add_option("-o,--output", a->out, "output folder (created if missing)")->required();
      sub.add_option("-j,--jobs", a->jobs, "parallel cases (default: the study's \"jobs\", else the core count)")
          ->check(CLI::Range(1, 4096));
      sub.add_option("--shard", a->shard, "run only the cases with index % N == i (cluster array jobs), as i/N");
      sub.add_option("--merge", a->merge, "merge these study/shard folders into -o DIR instead of running")
          ->expected(1, -1);
      sub.add_flag("--no-resume", a->no_resume, "run every case again, even when its complete result is in DIR");
      return [a]() -> int {
        if (!a->merge.empty()) {
          if (!a->study.empty())
            throw ff::Error("give either a STUDY file to run or --merge DIR1 DIR2 ..., not both");
          const ff::MergeResult m = ff::mergeStudies(a->merge, a->out);
          std::printf("study: merged %zu folder(s): %d of %d case(s)%s into %s\n", a->merge.size(), m.cases,
                      m.total_cases, m.duplicates ? (" (" + std::to_string(m.duplicates) + " identical duplicate(s))").c_str() : "",
                      a->out.c_str());
          if (!m.missing.empty()) {
            std::string list;
            for (size_t k = 0; k < m.missing.size() && k < 20; ++k) list += (k ? " " : "") + m.missing[k];
            std::printf("study: %zu case(s) missing (run their shards): %s%s\n", m.missing.size(), list.c_str(),
                        m.missing.size() > 20 ? " ..." : "");
          }
          return 0;
        }
        if (a->study.empty()) throw ff::Error("give a STUDY file (or --merge DIR1 DIR2 ...)");
        ff::StudyOptions options;
        options.jobs = a->jobs;
        options.resume = !a->no_resume;
        if (!a->shard.empty()) parseShard(a->shard, options);
        options.validate();
        const ff::Study study = ff::loadStudy(a->study);
        int mine = 0;
        for (const auto& c : study.cases) mine += c.index % options.shard_count == options.shard_index;
        std::printf("study: %s, %zu case(s)%s, base %s -> %s\n", a->study.c_str(), study.cases.size(),
                    options.shard_count > 1 ? (", shard " + a->shard + ": " + std::to_string(mine) + " case(s)").c_str() : "",
                    study.base_path.c_str(), a->out.c_str());
        std::fflush(stdout);
        auto progress = [](const ff::CaseOutcome& o, int done, int total) {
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
        };
        const ff::StudyRunResult r = ff::runStudy(study, a->out, options, progress);
        std::printf("study: %zu case(s) in %.2f s: %d converged, %d not converged, %d failed, %d skipped -> %s/summary.csv\n",
                    r.outcomes.size(), r.seconds, r.converged, r.not_converged, r.failed, r.skipped, a->out.c_str());
        return 0;
      };
    });

}  // namespace
