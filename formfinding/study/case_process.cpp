#include "formfinding/study/case_process.h"

#include <sys/prctl.h>
#include <unistd.h>

#include <csignal>
#include <cstring>
#include <exception>
#include <functional>
#include <thread>

#include "formfinding/base/error.h"
#include "formfinding/base/isolated_call.h"
#include "formfinding/base/stopwatch.h"

namespace ff {

using json = nlohmann::json;

namespace {

CaseStatus caseStatusFromString(const std::string& s) {
  for (CaseStatus status : {CaseStatus::Converged, CaseStatus::NotConverged, CaseStatus::Failed, CaseStatus::Skipped})
    if (s == toString(status)) return status;
  throw Error("unknown case status \"" + s + "\"");
}

// In the child, before the case: a name for ps, and death with the thread that forked it.
void markCaseProcess(const StudyCase& c, pid_t parent) {
  const std::string name = "ff-case-" + std::to_string(c.index);
  ::prctl(PR_SET_NAME, name.substr(0, 15).c_str(), 0, 0, 0);
  ::prctl(PR_SET_PDEATHSIG, SIGKILL, 0, 0, 0);
  if (::getppid() != parent) ::_exit(1);  // the parent died before the line above
}

// Forks from a new thread and waits there. A fork holds only the forking thread: when that thread
// had run OpenMP regions (CHOLMOD's supernodal factorisation does), libgomp's pool of that thread
// is gone in the child and its next parallel region waits for it forever. A new thread has no pool.
IsolatedResult runInFreshThread(const std::function<std::string()>& work, std::size_t extra_address_space) {
  IsolatedResult r;
  std::exception_ptr failure;
  std::thread forker([&] {
    try {
      r = runIsolated(work, extra_address_space);
    } catch (...) {
      failure = std::current_exception();
    }
  });
  forker.join();
  if (failure) std::rethrow_exception(failure);
  return r;
}

std::string deathMessage(const IsolatedResult& r) {
  switch (r.outcome) {
    case IsolatedResult::Outcome::kCrashed:
      return "the case's process died: signal " + std::to_string(r.signal) + " (" + ::strsignal(r.signal) + ")";
    case IsolatedResult::Outcome::kOutOfMemory: return "the case's process ran out of memory";
    case IsolatedResult::Outcome::kThrew:
    case IsolatedResult::Outcome::kFinished: break;
  }
  return "the case's process ended without an outcome";
}

}  // namespace

json caseOutcomeToJson(const CaseOutcome& o) {
  return {{"name", o.name},   {"index", o.index}, {"status", toString(o.status)}, {"previously_converged", o.previously_converged},
          {"row", o.row},     {"error", o.error}, {"seconds", o.seconds}};
}

CaseOutcome caseOutcomeFromJson(const json& j) {
  try {
    CaseOutcome o;
    o.name = j.at("name").get<std::string>();
    o.index = j.at("index").get<int>();
    o.status = caseStatusFromString(j.at("status").get<std::string>());
    o.previously_converged = j.at("previously_converged").get<bool>();
    o.row = j.at("row");
    o.error = j.at("error").get<std::string>();
    o.seconds = j.at("seconds").get<double>();
    if (!o.row.is_object()) throw Error("row is not an object");
    return o;
  } catch (const json::exception& e) {
    throw Error(std::string("not a case outcome: ") + e.what());
  }
}

CaseOutcome runStudyCaseInChild(const Study& study, const StudyCase& c, const std::string& out_dir, bool resume) {
  const Stopwatch stopwatch;
  const pid_t parent = ::getpid();
  const std::size_t memory = static_cast<std::size_t>(::sysconf(_SC_PHYS_PAGES)) * static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
  IsolatedResult r;
  try {
    r = runInFreshThread(
        [&] {
          markCaseProcess(c, parent);
          return caseOutcomeToJson(runStudyCase(study, c, out_dir, resume)).dump();
        },
        memory);
  } catch (const std::exception& e) {
    return recordFailedStudyCase(study, c, out_dir, e.what(), 0.0);
  }
  if (r.outcome == IsolatedResult::Outcome::kFinished) {
    try {
      return caseOutcomeFromJson(json::parse(r.bytes));
    } catch (const std::exception&) {
      r.outcome = IsolatedResult::Outcome::kThrew;
    }
  }
  const double seconds = stopwatch.seconds();
  return recordFailedStudyCase(study, c, out_dir, deathMessage(r), seconds);
}

}  // namespace ff
