#include "formfinding/study/slurm_array.h"

#include <algorithm>
#include <filesystem>
#include <sstream>

#include <nlohmann/json.hpp>

#include "formfinding/base/atomic_file.h"
#include "formfinding/base/error.h"
#include "formfinding/base/json_file.h"
#include "formfinding/base/run_program.h"

namespace ff {

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

constexpr int kDefaultMaxShards = 1000;

// Shell-like words: whitespace separates, '...' and "..." quote, backslash escapes one character.
std::vector<std::string> shellWords(const std::string& text) {
  std::vector<std::string> words;
  std::string word;
  bool in_word = false;
  char quote = 0;
  for (size_t k = 0; k < text.size(); ++k) {
    const char ch = text[k];
    if (quote) {
      if (ch == quote) quote = 0;
      else if (ch == '\\' && quote == '"' && k + 1 < text.size()) word += text[++k];
      else word += ch;
    } else if (ch == '\'' || ch == '"') {
      quote = ch;
      in_word = true;
    } else if (ch == '\\' && k + 1 < text.size()) {
      word += text[++k];
      in_word = true;
    } else if (std::isspace(static_cast<unsigned char>(ch))) {
      if (in_word) words.push_back(word);
      word.clear();
      in_word = false;
    } else {
      word += ch;
      in_word = true;
    }
  }
  if (quote) throw Error("--slurm-opts has an unbalanced " + std::string(1, quote) + " quote: " + text);
  if (in_word) words.push_back(word);
  return words;
}

// The option of sbatch's that formfind sets itself, when `word` is one ("--array=0-3", "-a0-3");
// else "".
std::string formfindsOwnOption(const std::string& word) {
  const std::string name = word.substr(0, word.find('='));
  for (const char* own : {"--array", "--dependency", "--parsable", "--wrap"})
    if (name == own) return own;
  if (word.size() >= 2 && word[0] == '-' && (word[1] == 'a' || word[1] == 'd')) return word.substr(0, 2);
  return "";
}

// One "#SBATCH" line per option: a word starting with '-' and the words up to the next such word.
std::vector<std::string> sbatchLines(const std::string& options) {
  std::vector<std::string> lines;
  for (const std::string& w : shellWords(options)) {
    const bool option = !w.empty() && w[0] == '-';
    if (!option && lines.empty())
      throw Error("--slurm-opts must start with an sbatch option (\"--partition=short ...\"), not \"" + w + "\"");
    if (option) {
      const std::string own = formfindsOwnOption(w);
      if (!own.empty()) throw Error("--slurm-opts must not set " + own + ": formfind study --slurm sets it");
    }
    const size_t eq = w.find('=');
    const std::string quoted = w.find_first_of(" \t\"") == std::string::npos ? w
                               : option && eq != std::string::npos ? w.substr(0, eq + 1) + "\"" + w.substr(eq + 1) + "\""
                                                                   : "\"" + w + "\"";
    if (option) lines.push_back(quoted);
    else lines.back() += " " + quoted;
  }
  return lines;
}

std::string shellQuoted(const std::string& s) {
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

// An #SBATCH value with a path in it: quoted when it holds blanks.
std::string sbatchValue(const std::string& s) {
  return s.find_first_of(" \t") == std::string::npos ? s : "\"" + s + "\"";
}

fs::path slurmDir(const std::string& out_dir) { return fs::absolute(out_dir).lexically_normal() / "slurm"; }

std::string jobName(const Study& study, const char* what) {
  return std::string("ff-") + what + (study.name.empty() ? "" : "-" + sanitizeName(study.name));
}

std::string header(const Study& study, const std::string& out_dir, const char* what) {
  const fs::path dir = fs::absolute(out_dir).lexically_normal();
  return "#!/bin/bash\n# formfind study on Slurm: " + std::string(what) + "\n#   study  " + study.path + "\n#   into   " +
         dir.string() +
         "\n# Written by formfind study --slurm; run that command again to resubmit what is missing.\n";
}

void appendUserLines(std::ostringstream& s, const SlurmArrayPlan& plan) {
  for (const auto& line : plan.sbatch_lines) s << "#SBATCH " << line << "\n";
}

// The job id of `sbatch --parsable` ("ID" or "ID;CLUSTER").
std::string submit(const std::vector<std::string>& argv, const std::string& script) {
  const ProgramResult r = runProgram(argv);
  std::string id = r.out.substr(0, r.out.find_first_of(";\n"));
  if (r.exit_code != 0 || id.empty() || id.find_first_not_of("0123456789") != std::string::npos) {
    std::string why = r.err.empty() ? r.out : r.err;
    while (!why.empty() && (why.back() == '\n' || why.back() == ' ')) why.pop_back();
    std::replace(why.begin(), why.end(), '\n', ' ');
    throw Error("sbatch refused " + script + ": " + (why.empty() ? "exit status " + std::to_string(r.exit_code) : why));
  }
  return id;
}

// Refuses while a job of the last submission into this folder is still queued or running.
void checkNoJobsInFlight(const fs::path& slurm) {
  const fs::path record = slurm / "jobs.json";
  if (!fs::exists(record) || !findProgram("squeue")) return;
  const json jobs = readJsonFile(record.string());
  std::string ids;
  for (const char* key : {"array_job", "merge_job"})
    if (jobs.value(key, std::string()).size()) ids += (ids.empty() ? "" : ",") + jobs[key].get<std::string>();
  if (ids.empty()) return;
  const ProgramResult r = runProgram({"squeue", "--noheader", "--format=%i", "--jobs=" + ids});
  if (r.exit_code == 0 && r.out.find_first_not_of(" \n") != std::string::npos)
    throw Error("jobs " + ids + " of the last submission into " + slurm.parent_path().string() +
                " are still queued or running (squeue --jobs=" + ids + "): wait for them or scancel them, then submit again");
}

// The complete shards' summaries, as their tasks would write them (every case skipped).
void writeCompleteShardSummaries(const Study& study, const std::string& out_dir, const SlurmArrayPlan& plan) {
  const fs::path shards = slurmDir(out_dir) / "shards";
  std::error_code ec;
  fs::remove_all(shards, ec);
  if (ec) throw Error("cannot clear " + shards.string() + ": " + ec.message());
  for (int k = 0; k < plan.shard_count; ++k) {
    if (std::binary_search(plan.pending_shards.begin(), plan.pending_shards.end(), k)) continue;
    StudyOptions o;
    o.shard_index = k;
    o.shard_count = plan.shard_count;
    o.summary_dir = (shards / std::to_string(k)).string();
    prepareOutputFolder(o.summary_dir);
    std::vector<CaseOutcome> mine;
    for (const auto& c : plan.completed)
      if (c.index % plan.shard_count == k) mine.push_back(c);
    finishStudy(study, out_dir, mine, o);
  }
}

}  // namespace

void SlurmArrayOptions::validate(const Study& study) const {
  const int cases = static_cast<int>(study.cases.size());
  if (shards < 0) throw Error("--shards must be a positive number of array tasks");
  if (shards > cases)
    throw Error("--shards " + std::to_string(shards) + " is more than the study's " + std::to_string(cases) +
                " case(s): give at most " + std::to_string(cases) + " (one case per task)");
  if (jobs < 0) throw Error("--jobs must be a positive number of worker threads");
  if (study.path.empty()) throw Error("a study run on Slurm needs its study file (the tasks read it)");
  if (formfind.empty() || fs::path(formfind).is_relative())
    throw Error("the formfind executable for the tasks must be an absolute path");
  sbatchLines(sbatch_options);
}

SlurmArrayPlan planSlurmArray(const Study& study, const std::string& out_dir, const SlurmArrayOptions& options) {
  options.validate(study);
  SlurmArrayPlan plan;
  plan.sbatch_lines = sbatchLines(options.sbatch_options);
  const int cases = static_cast<int>(study.cases.size());
  plan.shard_count = options.shards > 0 ? options.shards : std::min(cases, kDefaultMaxShards);
  std::vector<bool> pending(static_cast<size_t>(plan.shard_count), false);
  for (const auto& c : study.cases) {
    auto done = options.resume ? completedStudyCase(study, c, out_dir) : std::nullopt;
    if (done) {
      plan.completed.push_back(*done);
    } else {
      pending[static_cast<size_t>(c.index % plan.shard_count)] = true;
      ++plan.pending_cases;
    }
  }
  for (int k = 0; k < plan.shard_count; ++k)
    if (pending[static_cast<size_t>(k)]) plan.pending_shards.push_back(k);
  return plan;
}

std::string slurmArrayList(const std::vector<int>& shards) {
  std::string list;
  for (size_t k = 0; k < shards.size();) {
    size_t end = k;
    while (end + 1 < shards.size() && shards[end + 1] == shards[end] + 1) ++end;
    list += (list.empty() ? "" : ",") + std::to_string(shards[k]);
    if (end > k) list += "-" + std::to_string(shards[end]);
    k = end + 1;
  }
  return list;
}

std::string slurmArrayScript(const Study& study, const std::string& out_dir, const SlurmArrayOptions& options,
                             const SlurmArrayPlan& plan) {
  const fs::path dir = fs::absolute(out_dir).lexically_normal();
  std::vector<int> shards = plan.pending_shards;
  if (shards.empty())
    for (int k = 0; k < plan.shard_count; ++k) shards.push_back(k);
  std::ostringstream s;
  s << header(study, out_dir, "each task of this array runs one shard of the study");
  s << "#SBATCH --job-name=" << jobName(study, "study") << "\n";
  s << "#SBATCH --array=" << slurmArrayList(shards) << "\n";
  s << "#SBATCH --output=" << sbatchValue((dir / "slurm" / "logs" / "%A_%a.out").string()) << "\n";
  appendUserLines(s, plan);
  s << "set -eu\n";
  s << "exec " << shellQuoted(options.formfind) << " study " << shellQuoted(study.path) << " -o " << shellQuoted(dir.string())
    << " --shard \"$SLURM_ARRAY_TASK_ID/" << plan.shard_count << "\" --summary-dir "
    << shellQuoted((dir / "slurm" / "shards").string()) << "/\"$SLURM_ARRAY_TASK_ID\" --jobs "
    << (options.jobs > 0 ? std::to_string(options.jobs) : std::string("\"${SLURM_CPUS_PER_TASK:-1}\""))
    << " --isolate" << (options.resume ? "" : " --no-resume") << "\n";
  return s.str();
}

std::string slurmMergeScript(const Study& study, const std::string& out_dir, const SlurmArrayOptions& options,
                             const SlurmArrayPlan& plan) {
  const fs::path dir = fs::absolute(out_dir).lexically_normal();
  const std::string shards = shellQuoted((dir / "slurm" / "shards").string());
  std::ostringstream s;
  s << header(study, out_dir, "joins the shards' summaries into the study's summary (after the array)");
  s << "#SBATCH --job-name=" << jobName(study, "merge") << "\n";
  s << "#SBATCH --output=" << sbatchValue((dir / "slurm" / "logs" / "merge-%j.out").string()) << "\n";
  appendUserLines(s, plan);
  s << "set -eu\nshards=()\n";
  s << "for k in $(seq 0 " << plan.shard_count - 1 << "); do\n";
  s << "  if [ -f " << shards << "/\"$k\"/summary.json ]; then shards+=(" << shards << "/\"$k\"); fi\n";
  s << "done\n";
  s << "if [ ${#shards[@]} -eq 0 ]; then\n";
  s << "  echo \"formfind study: no shard has finished, nothing to merge into " << dir.string() << "\" >&2\n  exit 1\nfi\n";
  s << "exec " << shellQuoted(options.formfind) << " study --merge \"${shards[@]}\" -o " << shellQuoted(dir.string()) << "\n";
  return s.str();
}

void writeSlurmScripts(const Study& study, const std::string& out_dir, const SlurmArrayOptions& options,
                       const SlurmArrayPlan& plan) {
  const fs::path slurm = slurmDir(out_dir);
  prepareOutputFolder((slurm / "logs").string());
  writeFileAtomically((slurm / "study.sbatch").string(),
                      [&](std::ostream& os) { os << slurmArrayScript(study, out_dir, options, plan); });
  writeFileAtomically((slurm / "merge.sbatch").string(),
                      [&](std::ostream& os) { os << slurmMergeScript(study, out_dir, options, plan); });
}

SlurmSubmission submitSlurmArray(const Study& study, const std::string& out_dir, const SlurmArrayOptions& options,
                                 const SlurmArrayPlan& plan) {
  if (!findProgram("sbatch"))
    throw Error("--slurm needs sbatch, which is not on PATH: run this on a Slurm login node (--dry-run only writes the scripts)");
  const fs::path slurm = slurmDir(out_dir);
  checkNoJobsInFlight(slurm);
  prepareOutputFolder((fs::path(out_dir) / "cases").string());
  writeSlurmScripts(study, out_dir, options, plan);
  writeCompleteShardSummaries(study, out_dir, plan);
  SlurmSubmission jobs;
  const std::string array_script = (slurm / "study.sbatch").string(), merge_script = (slurm / "merge.sbatch").string();
  const auto record = [&] {
    writeJsonFile((slurm / "jobs.json").string(), json{{"array_job", jobs.array_job}, {"merge_job", jobs.merge_job}});
  };
  if (!plan.pending_shards.empty()) jobs.array_job = submit({"sbatch", "--parsable", array_script}, array_script);
  std::vector<std::string> merge = {"sbatch", "--parsable"};
  if (!jobs.array_job.empty()) merge.push_back("--dependency=afterany:" + jobs.array_job);
  merge.push_back(merge_script);
  try {
    jobs.merge_job = submit(merge, merge_script);
  } catch (const Error&) {
    record();  // the array runs without its merge: a later submission must see it in flight
    throw;
  }
  record();
  return jobs;
}

}  // namespace ff
