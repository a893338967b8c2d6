// Python bindings of the form-finding library: `import formfinding`.
//
//   p = formfinding.load_project("projects/dome/project.json")     -> Project (p.to_dict(), p.path, ...)
//   r = formfinding.solve(p, overrides={"loads": {"uniform": 2}})  -> dict of numpy arrays + "report"
//       (project may also be a path or a project dict; base_dir resolves a dict's relative paths;
//        output_dir writes the result folder there, for export / pack on disk)
//   f = formfinding.fit(p, overrides=None, output_dir=None, refine=True)  the self-supporting shell
//       nearest to the project's "target" (shell_fit.h): solve's arrays plus "target" and
//       "deviation" (#V, z - zbar); report has the "fit" section of formfind fit's report.json
//   s = formfinding.Session(); s.solve(p, overrides={"H": 1.2})   warm re-solves of one plan (shell_session.h):
//       solve's dict plus "warm"; s.last_was_warm, s.reset()
//   k = formfinding.pack(r, {"method": "degoes", "iterations": 30})   sphere packing (packing_spec.h keys)
//   formfinding.export("out/dome", "step", "out/dome/shell.step", thickness=0.1)   (force_diagram=True: dxf)
//   t = formfinding.study("projects/study/study.json", "out/study", client=None)   study_bindings.cpp
//
// Arrays (copies, float64 unless stated): positions #V x 3, weights/heights/loads #V,
// support #V bool, reactions #V x 3, edges #E x 2 int32 (i < j, edges.csv order), faces #F x 3
// int32, dual_lengths/stars/force_densities/axial_forces #E (force density q = stress_scale *
// star, axial force = q * 3D length > 0 in compression). Equilibrium: at free vertices
// sum_j q_ij (z_i - z_j) = loads_i. Errors raise RuntimeError with the library's one-line message
// (ff::Error). The GIL is released while solving and packing.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <filesystem>

#include "formfinding/base/atomic_file.h"
#include "formfinding/base/error.h"
#include "formfinding/base/atomic_file_set.h"
#include "formfinding/export/export.h"
#include "formfinding/io/fit_project.h"
#include "formfinding/mesh/mesh.h"
#include "formfinding/io/packing_files.h"
#include "formfinding/io/packing_spec.h"
#include "formfinding/io/project.h"
#include "formfinding/io/result_folder.h"
#include "formfinding/shell/self_supporting.h"
#include "formfinding/shell/shell_fit.h"
#include "formfinding/shell/shell_session.h"
#include "formfinding/packing/sphere_packing.h"
#include "py_json.h"
#include "study_bindings.h"

namespace py = pybind11;
using json = nlohmann::json;

namespace {

using ffpy::toJson;
using ffpy::toPython;

py::array_t<bool> boolArray(const std::vector<bool>& v) {
  py::array_t<bool> a(static_cast<py::ssize_t>(v.size()));
  auto m = a.mutable_unchecked<1>();
  for (size_t i = 0; i < v.size(); ++i) m(static_cast<py::ssize_t>(i)) = v[i];
  return a;
}

// A project from a Project, a path or a dict, with overrides applied.
ff::Project resolveProject(const py::object& project, const py::object& overrides, const py::object& base_dir) {
  json j;
  std::string dir;
  std::string path;
  if (py::isinstance<ff::Project>(project)) {
    const auto& p = project.cast<const ff::Project&>();
    if (overrides.is_none()) return p;
    j = ff::toJson(p);
    dir = p.base_dir;
    path = p.path;
  } else if (py::isinstance<py::str>(project) || py::hasattr(project, "__fspath__")) {
    path = py::str(project).cast<std::string>();
    const ff::Project p = ff::loadProject(path);
    if (overrides.is_none()) return p;
    j = ff::toJson(p);
    dir = p.base_dir;
  } else if (py::isinstance<py::dict>(project)) {
    j = toJson(project);
    dir = base_dir.is_none() ? std::filesystem::current_path().string() : py::str(base_dir).cast<std::string>();
  } else {
    throw ff::Error("project must be a formfinding.Project, a project file path or a project dict");
  }
  if (!overrides.is_none()) {
    if (!py::isinstance<py::dict>(overrides)) throw ff::Error("overrides must be a dict of project keys");
    ff::applyOverrides(j, toJson(overrides));
  }
  ff::Project p = ff::parseProject(j, dir);
  p.path = path;
  return p;
}

py::dict resultDict(const ff::SelfSupportingResult& r) {
  py::dict d;
  d["positions"] = ff::vertexMatrix(r.shell);
  d["faces"] = Eigen::MatrixX3i(r.faces);
  d["edges"] = Eigen::MatrixX2i(r.edges);
  d["weights"] = r.weights;
  d["heights"] = r.heights;
  d["loads"] = r.loads;
  d["targets"] = r.targets;
  d["dual_areas"] = r.dual_areas;
  d["dual_lengths"] = r.dual_lengths;
  d["stars"] = r.stars;
  d["force_densities"] = r.force_densities;
  d["axial_forces"] = r.axial_forces;
  d["reactions"] = Eigen::MatrixX3d(r.reactions);
  d["support"] = boolArray(r.support);
  d["report"] = toPython(ff::solveReport(r));
  return d;
}

// A mesh from a solve/pack result dict ("positions", "faces") or a (V, F) tuple.
ff::TriMesh meshFrom(const py::object& obj) {
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
  if (py::isinstance<py::dict>(obj)) {
    const py::dict d = obj.cast<py::dict>();
    if (!d.contains("positions") || !d.contains("faces"))
      throw ff::Error("a mesh dict needs \"positions\" (#V x 3) and \"faces\" (#F x 3)");
    V = d["positions"].cast<Eigen::MatrixX3d>();
    F = d["faces"].cast<Eigen::MatrixX3i>();
  } else if (py::isinstance<py::tuple>(obj) || py::isinstance<py::list>(obj)) {
    const py::sequence s = obj.cast<py::sequence>();
    if (s.size() != 2) throw ff::Error("a mesh is (positions #V x 3, faces #F x 3)");
    V = s[0].cast<Eigen::MatrixX3d>();
    F = s[1].cast<Eigen::MatrixX3i>();
  } else {
    throw ff::Error("mesh must be a solve/pack result dict or a (positions, faces) tuple");
  }
  if (V.rows() == 0 || F.rows() == 0) throw ff::Error("the mesh is empty");
  if (F.minCoeff() < 0 || F.maxCoeff() >= V.rows()) throw ff::Error("faces refer to vertices that do not exist");
  return ff::buildMesh(V, F);
}

// Python's pack options: a dict with the keys of packing_spec.h (None: the defaults).
ff::PackingOptions packingOptions(const py::object& options) {
  return options.is_none() ? ff::PackingOptions() : ff::parsePackingOptions(toJson(options));
}

// formfinding.fit: the self-supporting shell nearest to the project's "target" (formfind fit).
void defineFit(py::module_& m) {
  m.def(
      "fit",
      [](const py::object& project, const py::object& overrides, const py::object& output_dir,
         const py::object& base_dir, bool refine) {
        const ff::Project p = resolveProject(project, overrides, base_dir);
        std::string out;
        if (!output_dir.is_none()) {
          out = py::str(output_dir).cast<std::string>();
          ff::prepareOutputFolder(out);
        }
        ff::FitResult r;
        {
          py::gil_scoped_release release;
          const ff::FitProblem problem = ff::buildFitProblem(p);
          ff::FitOptions options;
          options.refine = refine;
          r = ff::fitShell(problem, options);
          if (!out.empty()) {
            ff::AtomicFileSet files;
            ff::writeFitFolder(files, out, r, p);
            files.commit();
          }
        }
        py::dict d = resultDict(r.shell);
        d["target"] = r.target;
        d["deviation"] = r.deviation;
        json report = ff::solveReport(r.shell);
        report["fit"] = ff::fitReport(r, p);  // as formfind fit's report.json
        d["report"] = toPython(report);
        if (!out.empty()) d["output_dir"] = out;
        return d;
      },
      py::arg("project"), py::arg("overrides") = py::none(), py::arg("output_dir") = py::none(),
      py::arg("base_dir") = py::none(), py::arg("refine") = true,
      "The self-supporting shell nearest to the project's \"target\" (formfind fit): solve's arrays plus "
      "target and deviation (#V); report = formfind fit's report.json (with its \"fit\" section). The heights "
      "are the exact lift of the fitted weights, never the target's. refine=False: only the convex first "
      "step. Raises RuntimeError on bad input or target (nothing written).");
}

// formfinding.Session: warm re-solves of one plan (shell_session.h).
void defineSession(py::module_& m) {
  py::class_<ff::ShellSession>(m, "Session",
                               "Repeated solves of one plan, each warm from the last weights when the plan and its "
                               "supports are unchanged (formfinding/shell/shell_session.h)")
      .def(py::init<>())
      .def(
          "solve",
          [](ff::ShellSession& session, const py::object& project, const py::object& overrides,
             const py::object& base_dir) {
            const ff::Project p = resolveProject(project, overrides, base_dir);
            const ff::SelfSupportingResult* r = nullptr;
            {
              py::gil_scoped_release release;
              r = &session.solve(ff::buildShellProblem(p));
            }
            py::dict d = resultDict(*r);
            d["warm"] = session.lastWasWarm();
            return d;
          },
          py::arg("project"), py::arg("overrides") = py::none(), py::arg("base_dir") = py::none(),
          "As formfinding.solve (without output_dir), warm from the last solve when the plan and supports are the "
          "same; the dict's \"warm\" says whether it was. Raises RuntimeError on bad input (the session keeps its "
          "last result).")
      .def_property_readonly("last_was_warm", &ff::ShellSession::lastWasWarm)
      .def("reset", &ff::ShellSession::reset, "Forget the last result: the next solve is cold");
}

}  // namespace

PYBIND11_MODULE(formfinding, m) {
  m.doc() = "Self-supporting shells and sphere packings from weighted triangulations (de Goes et al. 2014)";
  py::register_exception<ff::Error>(m, "Error", PyExc_RuntimeError);

  py::class_<ff::Project>(m, "Project", "A parsed project file (formfinding/project.h)")
      .def_readonly("path", &ff::Project::path)
      .def_readonly("base_dir", &ff::Project::base_dir)
      .def_readonly("name", &ff::Project::name)
      .def_readonly("description", &ff::Project::description)
      .def_readonly("units", &ff::Project::units)
      .def_property_readonly("method", [](const ff::Project& p) { return std::string(ff::toString(p.method)); })
      .def_property_readonly("H", [](const ff::Project& p) -> py::object {
        return p.H ? py::object(py::float_(*p.H)) : py::object(py::str("auto"));
      })
      .def_property_readonly("rise", [](const ff::Project& p) -> py::object {
        return p.rise ? py::object(py::float_(*p.rise)) : py::none();
      })
      .def("to_dict", [](const ff::Project& p) { return toPython(ff::toJson(p)); },
           "The project as a dict (every key, paths relative to base_dir)")
      .def("__repr__", [](const ff::Project& p) {
        return "<formfinding.Project " + (p.name.empty() ? p.path : p.name) + ", method " + ff::toString(p.method) + ">";
      });

  m.def("load_project", [](const std::string& path) { return ff::loadProject(path); }, py::arg("path"),
        "Reads and validates a project file (relative paths resolved against its folder)");

  m.def(
      "solve",
      [](const py::object& project, const py::object& overrides, const py::object& output_dir,
         const py::object& base_dir) {
        const ff::Project p = resolveProject(project, overrides, base_dir);
        std::string out;
        if (!output_dir.is_none()) {
          out = py::str(output_dir).cast<std::string>();
          ff::prepareOutputFolder(out);
        }
        ff::SelfSupportingResult r;
        {
          py::gil_scoped_release release;
          const ff::ShellProblem problem = ff::buildShellProblem(p);
          r = ff::solveSelfSupporting(problem);
          if (!out.empty()) ff::writeResultFolder(out, r);
        }
        py::dict d = resultDict(r);
        if (!out.empty()) d["output_dir"] = out;
        return d;
      },
      py::arg("project"), py::arg("overrides") = py::none(), py::arg("output_dir") = py::none(),
      py::arg("base_dir") = py::none(),
      "Self-supporting shell of a project (Project, path or dict) with optional overrides (merge patch). "
      "Returns numpy arrays and the report dict; a weight solver that fails (iteration limit, Ipopt status) "
      "returns its best iterate with report['converged'] False and report['failure'/'message']; raises "
      "RuntimeError on bad input (nothing written).");

  defineFit(m);      // formfinding.fit
  defineSession(m);  // formfinding.Session

  m.def(
      "pack",
      [](const py::object& mesh, const py::object& options, const py::object& reference) {
        const ff::TriMesh M = meshFrom(mesh);
        const ff::PackingOptions o = packingOptions(options);
        // A solve result packed on itself is packed as formfind pack --project packs it: its supports
        // pinned or sliding, its free edges moving as a whole (reequilibrate.h, packSolvedShell).
        const bool solved_shell = reference.is_none() && py::isinstance<py::dict>(mesh) && mesh.cast<py::dict>().contains("support");
        ff::SelfSupportingResult shell;
        if (solved_shell) {
          shell.shell = M;
          const auto flags = mesh.cast<py::dict>()["support"].cast<py::array_t<bool>>();
          shell.support.assign(flags.data(), flags.data() + flags.size());
        }
        const ff::TriMesh R = reference.is_none() ? M : meshFrom(reference);
        ff::PackingResult r;
        {
          py::gil_scoped_release release;
          r = solved_shell ? ff::packSolvedShell(shell, o) : ff::packMesh(M, R, o);
        }
        py::dict d;
        d["positions"] = ff::vertexMatrix(r.mesh);
        d["faces"] = ff::faceMatrix(r.mesh);
        d["weights"] = r.weights;
        d["radii"] = r.radii;
        json rep = ff::packingReport(r, o);
        rep["cancelled"] = r.cancelled;
        d["report"] = toPython(rep);
        return d;
      },
      py::arg("mesh"), py::arg("options") = py::none(), py::arg("reference") = py::none(),
      "Sphere packing (§6.3) of a mesh (solve result dict or (V, F)) on a reference surface (default: the mesh "
      "itself; a solve result on itself is packed as formfind pack --project packs it: supports kept, free edges "
      "moving as a whole). options (the names of a project file's \"packing\" section): method, weighting, solver, weight_update, "
      "iterations, inner_iterations, tolerance, max_seconds, sliver_angle_deg, boundary, pins. report: the packing "
      "report of formfind pack, plus cancelled.");

  m.def(
      "export",
      [](const std::string& result_dir, const std::string& format, const std::string& file, double thickness,
         bool spheres, bool members, const std::string& unit, bool force_diagram) {
        ff::ExportOptions o;
        o.format = ff::parseExportFormat(format);
        o.thickness = thickness;
        o.spheres = spheres;
        o.members = members;
        o.force_diagram = force_diagram;
        o.unit = unit;
        o.validate();
        py::gil_scoped_release release;
        ff::exportResult(result_dir, o, file);
      },
      py::arg("result_dir"), py::arg("format"), py::arg("file"), py::arg("thickness") = 0.0,
      py::arg("spheres") = false, py::arg("members") = false, py::arg("unit") = "m", py::arg("force_diagram") = false,
      "Exports a result folder (written by solve(..., output_dir=...) or formfind solve) to step, iges, dxf, obj, "
      "ply, stl or csv.");

  ffpy::defineStudy(m);  // formfinding.study (study_bindings.cpp)
}
