#pragma once
// One case of a study in a process of its own (a child forked by base/isolated_call.h), for
// runners that must survive a case that crashes: runStudy with StudyOptions::isolate (formfind
// study --isolate, which every Slurm array task uses) and the Python module's Dask runner, whose
// worker stays up when a case dies. The case runs as runStudyCase (study_runner.h) does
// in-process and writes the same files into out_dir/cases/NAME; its outcome crosses back as JSON.
// The child writes nothing to stdout and its stderr goes to /dev/null.
//
// The child is forked from a thread started for it (so that no OpenMP pool of the caller's thread
// is missing in the child), is named "ff-case-INDEX" (ps, top, /proc/PID/comm), and is killed
// (SIGKILL) when the calling process dies, so a lost worker leaves no orphan writing into the
// folder.
// A child that dies (a signal, e.g. SIGSEGV or the OOM killer's SIGKILL) or returns no outcome is
// recorded as failed (recordFailedStudyCase) with what happened:
//   "the case's process died: signal 9 (Killed)".
// Failure behaviour: never throws; a child that cannot be started is a failed case too.
#include <string>

#include <nlohmann/json.hpp>

#include "formfinding/study/study_file.h"
#include "formfinding/study/study_runner.h"

namespace ff {

CaseOutcome runStudyCaseInChild(const Study& study, const StudyCase& c, const std::string& out_dir, bool resume);

// The outcome as JSON ({"name", "index", "status" (toString), "previously_converged", "row",
// "error", "seconds"}) and back; caseOutcomeFromJson throws ff::Error on another shape.
nlohmann::json caseOutcomeToJson(const CaseOutcome& o);
CaseOutcome caseOutcomeFromJson(const nlohmann::json& j);

}  // namespace ff
