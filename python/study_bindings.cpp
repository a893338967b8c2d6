// formfinding.study: a study (formfinding/study/study.h) run here or on a Dask cluster.
//
//   table = formfinding.study("projects/study/study.json", "out/study")                  # here
//   table = formfinding.study("projects/study/study.json", "out/study", client=client)   # Dask
//
// study: a study file path or a study dict (its relative "base" resolved against base_dir, default
// the current folder). Writes output_dir/cases/NAME and output_dir/summary.csv/json/svg exactly as
// `formfind study STUDY -o output_dir` does, resumes the same way (resume=False runs every case
// again), and returns the summary table: a pandas DataFrame (summary.csv's columns, one row per case
// in index order; empty cells are None/NaN) when pandas imports, else a list of dicts.
//
// Without a client the cases run in this process on `jobs` threads (0: the study's "jobs", else the
// core count), as formfind study runs them. With a dask.distributed client each case is one task;
// the task runs the case in a child process of its worker (study/case_process.h), so a case that
// crashes is recorded as failed ("the case's process died: signal 11 (Segmentation fault)") and
// the worker and the other cases go on; a task lost with its worker (KilledWorker) or failing for
// another reason is recorded as failed the same way. The workers must import formfinding and see
// output_dir and the study's files at the same paths as this process.
//
// Raises formfinding.Error with one line, before anything is written, for a bad study or options,
// a client that is not running, or an unusable output_dir; and when the client closes during the
// study (the cases done so far are kept: run again to resume). The GIL is released while cases
// run here and while a worker waits for its case.
#include "study_bindings.h"

#include <pybind11/stl.h>

#include <filesystem>
#include <string>
#include <vector>

#include "formfinding/base/atomic_file.h"
#include "formfinding/base/error.h"
#include "formfinding/base/json_file.h"
#include "formfinding/study/case_process.h"
#include "formfinding/study/study.h"
#include "py_json.h"

namespace py = pybind11;
namespace fs = std::filesystem;

namespace ffpy {

namespace {

// A study and what a worker needs to parse it again: its JSON text and the folder "base" is
// relative to.
struct StudyInput {
  ff::Study study;
  std::string text;
  std::string dir;
};

StudyInput studyInput(const py::object& study, const py::object& base_dir) {
  StudyInput in;
  std::string path;
  nlohmann::ordered_json j;
  if (py::isinstance<py::str>(study) || py::hasattr(study, "__fspath__")) {
    path = py::str(study).cast<std::string>();
    j = ff::readOrderedJsonFile(path, "study");
    in.dir = fs::absolute(path).parent_path().string();
  } else if (py::isinstance<py::dict>(study)) {
    j = toOrderedJson(study);
    in.dir = fs::absolute(base_dir.is_none() ? fs::current_path() : fs::path(py::str(base_dir).cast<std::string>())).string();
  } else {
    throw ff::Error("study must be a study file path or a study dict");
  }
  try {
    in.study = ff::parseStudy(j, in.dir);
  } catch (const ff::Error& e) {
    throw ff::Error(path.empty() ? e.what() : path + ": " + e.what());
  }
  in.study.path = path;
  in.text = j.dump();
  return in;
}

// The summary table: summary.csv's columns, rows in index order.
py::object summaryTable(const ff::Study& study, const std::vector<ff::CaseOutcome>& outcomes) {
  const std::vector<std::string> columns = ff::summaryColumns(study.sweep_keys);
  py::list rows;
  for (const auto& o : outcomes) {
    py::dict row;
    for (const auto& c : columns) row[py::str(c)] = o.row.contains(c) ? toPython(o.row[c]) : py::none();
    rows.append(row);
  }
  try {
    return py::module_::import("pandas").attr("DataFrame")(rows, py::arg("columns") = py::cast(columns));
  } catch (const py::error_already_set& e) {
    if (!e.matches(PyExc_ImportError)) throw;
    return std::move(rows);
  }
}

void checkClient(const py::object& client) {
  if (!py::hasattr(client, "submit") || !py::hasattr(client, "status"))
    throw ff::Error("client must be a dask.distributed Client");
  const std::string status = py::str(client.attr("status")).cast<std::string>();
  if (status != "running")
    throw ff::Error("the Dask client is not running (status \"" + status + "\"): pass a connected distributed.Client");
  if (py::hasattr(client, "asynchronous") && client.attr("asynchronous").cast<bool>())
    throw ff::Error("an asynchronous Dask client is not supported: pass a synchronous distributed.Client");
}

// A failed task: the worker died (KilledWorker) or the task raised.
std::string taskFailure(const py::error_already_set& e) {
  const std::string type = py::str(e.type().attr("__name__")).cast<std::string>();
  const std::string what = py::str(e.value()).cast<std::string>();
  if (type == "KilledWorker") return "the Dask worker running the case died (KilledWorker: " + what + ")";
  return "the case's Dask task failed: " + type + ": " + what;
}

// The task a worker runs: one case of the study, in a child process.
struct CaseTask {
  std::string text, dir, out_dir;
  bool resume = true;

  std::string operator()(int index) const {
    const ff::Study study = ff::parseStudy(nlohmann::ordered_json::parse(text), dir);
    if (index < 0 || index >= static_cast<int>(study.cases.size())) throw ff::Error("no case #" + std::to_string(index));
    py::gil_scoped_release release;
    return ff::caseOutcomeToJson(ff::runStudyCaseInChild(study, study.cases[static_cast<size_t>(index)], out_dir, resume))
        .dump();
  }
};

std::vector<ff::CaseOutcome> runOnClient(const StudyInput& in, const std::string& out, const py::object& client,
                                         bool resume) {
  const py::object task = py::cast(CaseTask{in.text, in.dir, fs::absolute(out).string(), resume});
  const std::string token = py::module_::import("uuid").attr("uuid4")().attr("hex").cast<std::string>().substr(0, 8);
  std::vector<py::object> futures;
  for (const auto& c : in.study.cases)
    futures.push_back(client.attr("submit")(task, c.index, py::arg("key") = "formfinding-" + c.name + "-" + token,
                                            py::arg("pure") = false));
  std::vector<ff::CaseOutcome> outcomes;
  for (size_t k = 0; k < futures.size(); ++k) {
    const ff::StudyCase& c = in.study.cases[k];
    try {
      outcomes.push_back(ff::caseOutcomeFromJson(nlohmann::json::parse(futures[k].attr("result")().cast<std::string>())));
    } catch (const py::error_already_set& e) {
      if (py::str(client.attr("status")).cast<std::string>() != "running")
        throw ff::Error("the Dask client closed during the study (" + std::to_string(k) + " of " +
                        std::to_string(futures.size()) + " case(s) collected): run formfinding.study again to resume");
      outcomes.push_back(ff::recordFailedStudyCase(in.study, c, out, taskFailure(e), 0.0));
    }
  }
  return outcomes;
}

py::object study(const py::object& study_arg, const std::string& output_dir, const py::object& client, int jobs,
                 bool resume, const py::object& base_dir) {
  const StudyInput in = studyInput(study_arg, base_dir);
  if (jobs < 0) throw ff::Error("jobs must be 0 (automatic) or a positive number of threads");
  if (!client.is_none()) checkClient(client);
  ff::prepareOutputFolder(output_dir);
  ff::prepareOutputFolder((fs::path(output_dir) / "cases").string());
  std::vector<ff::CaseOutcome> outcomes;
  if (client.is_none()) {
    ff::StudyOptions options;
    options.jobs = jobs;
    options.resume = resume;
    py::gil_scoped_release release;
    outcomes = ff::runStudy(in.study, output_dir, options).outcomes;
  } else {
    outcomes = runOnClient(in, output_dir, client, resume);
    outcomes = ff::finishStudy(in.study, output_dir, std::move(outcomes)).outcomes;
  }
  return summaryTable(in.study, outcomes);
}

}  // namespace

void defineStudy(py::module_& m) {
  py::class_<CaseTask>(m, "_StudyCaseTask", "One case of a study, as formfinding.study sends it to a Dask worker")
      .def("__call__", &CaseTask::operator(), py::arg("index"))
      .def(py::pickle([](const CaseTask& t) { return py::make_tuple(t.text, t.dir, t.out_dir, t.resume); },
                      [](const py::tuple& s) {
                        if (s.size() != 4) throw ff::Error("not a formfinding study task");
                        return CaseTask{s[0].cast<std::string>(), s[1].cast<std::string>(), s[2].cast<std::string>(),
                                        s[3].cast<bool>()};
                      }));
  m.def("study", &study, py::arg("study"), py::arg("output_dir"), py::arg("client") = py::none(), py::arg("jobs") = 0,
        py::arg("resume") = true, py::arg("base_dir") = py::none(),
        "Runs a study (file path or dict) into output_dir as `formfind study` does, here (jobs threads) or with "
        "client= on a dask.distributed cluster (one task per case, each case in a child process of its worker); "
        "returns the summary table (pandas DataFrame, else a list of dicts). Raises formfinding.Error on bad input.");
}

}  // namespace ffpy
