#include "gui/project_document.h"

#include <QDir>
#include <QFileInfo>

#include <algorithm>
#include <cmath>
#include <set>

#include "formfinding/base/atomic_file.h"
#include "formfinding/base/csv.h"
#include "formfinding/base/error.h"
#include "formfinding/io/fit_project.h"
#include "formfinding/shell/free_edge_arching.h"
#include "formfinding/shell/load_map.h"
#include "formfinding/shell/self_supporting.h"
#include "formfinding/shell/supports.h"
#include "formfinding/mesh/weighted_triangulation.h"

namespace ffgui {

namespace {

std::string absolutePath(const QString& file) { return QFileInfo(file).absoluteFilePath().toStdString(); }
std::string absoluteDir(const QString& file) { return QFileInfo(file).absolutePath().toStdString(); }

// The intensity part of the loads (the spec without its point loads).
Eigen::VectorXd distributedPart(const ff::TriMesh& plan, const ff::LoadSpec& spec) {
  ff::LoadSpec base = spec;
  base.point_loads.clear();
  return ff::computeVertexLoads(plan, base);
}

// {"boundary": b, "vertices": [...], "heights": {...}} for the flags: boundary kept when every
// boundary vertex is a support, the fewest explicit ids otherwise.
ff::SupportSpec explicitSupportSpec(const std::vector<bool>& boundary, const std::vector<bool>& support,
                                    const Eigen::VectorXd& heights) {
  ff::SupportSpec spec;
  bool all_boundary = true;
  for (size_t i = 0; i < support.size(); ++i)
    if (boundary[i] && !support[i]) all_boundary = false;
  spec.boundary = all_boundary ? ff::BoundarySupports::All : ff::BoundarySupports::None;
  for (size_t i = 0; i < support.size(); ++i) {
    if (!support[i]) continue;
    if (!(all_boundary && boundary[i])) spec.vertices.push_back(static_cast<int>(i));
    if (heights[i] != 0.0) spec.heights[static_cast<int>(i)] = heights[i];
  }
  return spec;
}

}  // namespace

ProjectDocument::ProjectDocument(QObject* parent) : QObject(parent) {}

QString ProjectDocument::displayName() const {
  if (!project_.path.empty()) return QFileInfo(QString::fromStdString(project_.path)).fileName();
  if (!project_.name.empty()) return QString::fromStdString(project_.name) + " (unsaved)";
  return "untitled";
}

void ProjectDocument::setModified(bool modified) {
  if (modified_ == modified) return;
  modified_ = modified;
  emit modifiedChanged(modified);
}

void ProjectDocument::open(const QString& project_file) {
  ff::Project project = ff::loadProject(project_file.toStdString());
  ff::ShellProblem problem = ff::buildShellProblem(project);
  Eigen::VectorXd distributed = distributedPart(problem.plan, project.loads);
  ff::TriMesh plan = problem.plan;
  // A mesh plan with a sag was arched by buildShellProblem: keep it as loaded for re-arching.
  ff::TriMesh base = project.plan.isOutline() ? ff::TriMesh() : project.free_edge_sag ? ff::loadPlan(project.plan) : plan;
  adopt(std::move(project), std::move(plan), std::move(distributed), problem);
  base_plan_ = std::move(base);
}

void ProjectDocument::newFromPlanMesh(const QString& mesh_file) {
  ff::Project project;
  project.base_dir = absoluteDir(mesh_file);
  project.name = QFileInfo(mesh_file).completeBaseName().toStdString();
  project.plan.mesh_path = absolutePath(mesh_file);
  ff::ShellProblem problem = ff::buildShellProblem(project);
  Eigen::VectorXd distributed = distributedPart(problem.plan, project.loads);
  ff::TriMesh plan = problem.plan;
  adopt(std::move(project), std::move(plan), std::move(distributed), problem);
  base_plan_ = plan_;
  setModified(true);
}

void ProjectDocument::newFromOutline(const QString& outline_file, double max_edge) {
  if (!(max_edge > 0) || !std::isfinite(max_edge))
    throw ff::Error("the maximum edge length must be a positive number of plan units");
  ff::Project project;
  project.base_dir = absoluteDir(outline_file);
  project.name = QFileInfo(outline_file).completeBaseName().toStdString();
  project.plan.outline_path = absolutePath(outline_file);
  project.plan.max_edge = max_edge;
  ff::ShellProblem problem = ff::buildShellProblem(project);
  Eigen::VectorXd distributed = distributedPart(problem.plan, project.loads);
  ff::TriMesh plan = problem.plan;
  adopt(std::move(project), std::move(plan), std::move(distributed), problem);
  setModified(true);
}

void ProjectDocument::adopt(ff::Project project, ff::TriMesh plan, Eigen::VectorXd distributed,
                            const ff::ShellProblem& problem) {
  ff::WeightedTriangulation wt(plan);  // throws for degenerate faces before anything changes
  project_ = std::move(project);
  base_plan_ = ff::TriMesh();
  setGeometry(std::move(plan));
  support_ = problem.support;
  support_height_ = problem.support_height;
  distributed_ = std::move(distributed);
  loads_painted_ = false;
  modified_ = false;
  ++revision_;
  emit reset();
  emit modifiedChanged(false);
}

void ProjectDocument::setGeometry(ff::TriMesh plan) {
  const ff::WeightedTriangulation wt(plan);
  plan_ = std::move(plan);
  V_ = ff::vertexMatrix(plan_);
  F_ = ff::faceMatrix(plan_);
  boundary_ = ff::boundaryVertices(plan_);
  area_shares_ = ff::vertexAreaShares(plan_);
  mean_edge_ = wt.numEdges() > 0 ? wt.edgeLengths().mean() : 1.0;
}

void ProjectDocument::saveAs(const QString& path) {
  if (!hasPlan()) throw ff::Error("nothing to save: open a project or start a new one first");
  ff::Project project = project_;
  const QFileInfo info(path);
  if (loads_painted_) {
    const std::string csv = QDir(info.absolutePath()).filePath(info.completeBaseName() + "-loads.csv").toStdString();
    const Eigen::VectorXd loads = distributed_;
    ff::writeFileAtomically(csv, [&](std::ostream& out) {
      ff::CsvWriter table(out);
      table.row("id", "load");
      for (Eigen::Index i = 0; i < loads.size(); ++i) table.row(i, loads[i]);
    });
    project.loads.kind = ff::LoadSpec::Kind::Csv;
    project.loads.csv_path = csv;
  }
  ff::saveProject(project, info.absoluteFilePath().toStdString());
  const ff::TargetSpec target = ff::projectTarget(project);
  project.path = info.absoluteFilePath().toStdString();
  project.base_dir = info.absolutePath().toStdString();
  // The target's paths were relative to the old folder: relative to the new one, as written.
  if (target.kind != ff::TargetSpec::Kind::None) project.raw["target"] = ff::targetToJson(target, project.base_dir);
  project_ = std::move(project);
  loads_painted_ = false;
  setModified(false);
}

int ProjectDocument::supportCount() const {
  return static_cast<int>(std::count(support_.begin(), support_.end(), true));
}

void ProjectDocument::setSupport(int v, bool is_support) {
  if (v < 0 || v >= numVertices()) return;
  if (support_[v] == is_support) return;
  if (supportsShapePlan())
    throw ff::Error("this support change re-arches the free edges: it is a plan edit (supportEdit)");
  std::vector<bool> support = support_;
  support[v] = is_support;
  Eigen::VectorXd heights = support_height_;
  heights[v] = 0.0;
  project_.supports = toggledSpec(v, is_support, support, heights);
  support_ = std::move(support);
  support_height_ = std::move(heights);
  setModified(true);
  ++revision_;
  emit supportsChanged();
}

ProjectDocument::PlanEdit ProjectDocument::supportEdit(int v, bool is_support) const {
  if (v < 0 || v >= numVertices()) throw ff::Error("no vertex " + std::to_string(v) + " in the plan");
  std::vector<bool> support = support_;
  support[v] = is_support;
  Eigen::VectorXd heights = support_height_;
  heights[v] = 0.0;
  ff::Project project = project_;
  project.supports = toggledSpec(v, is_support, support, heights);
  PlanEdit edit = planEdit(std::move(project), true);
  edit.support = std::move(support);  // the arches follow the supports
  edit.heights = std::move(heights);
  return edit;
}

ff::SupportSpec ProjectDocument::toggledSpec(int v, bool is_support, const std::vector<bool>& support,
                                             const Eigen::VectorXd& heights) const {
  if (!project_.plan.isOutline()) return explicitSupportSpec(boundary_, support, heights);
  // An outline plan: its outline-level supports decide how it is meshed; keep them.
  ff::SupportSpec spec = project_.supports;
  if (is_support) {
    spec.vertices.push_back(v);
    return spec;
  }
  const auto listed = std::find(spec.vertices.begin(), spec.vertices.end(), v);
  if (listed != spec.vertices.end()) {
    spec.vertices.erase(listed);
    spec.heights.erase(v);
    return spec;
  }
  const std::string which = "vertex " + std::to_string(v) + " is supported by the outline's own supports";
  if (project_.free_edge_sag)
    throw ff::Error(which + ", between which its free edges are arched: change them with Corners only or in the "
                    "project file (\"supports\": corners, segments, holes, points)");
  if (!spec.points.empty())
    throw ff::Error(which + ", and this plan is meshed with its support points: edit \"supports\" in the project file");
  return explicitSupportSpec(boundary_, support, heights);
}

ProjectDocument::PlanEdit ProjectDocument::planEdit(ff::Project project, bool keep_supports) const {
  PlanEdit edit;
  edit.project = std::move(project);
  edit.keep_supports = keep_supports;
  if (keep_supports) {
    edit.support = support_;
    edit.heights = support_height_;
  }
  edit.base_plan = base_plan_;
  edit.loads_painted = loads_painted_;
  edit.distributed = distributed_;
  return edit;
}

ProjectDocument::PlanEdit ProjectDocument::cornersOnlyEdit() const {
  if (!hasPlan()) throw ff::Error("no plan: open a project or start a new one first");
  ff::Project project = project_;
  project.supports = ff::SupportSpec();
  project.supports.boundary = ff::BoundarySupports::None;
  project.supports.corners = true;
  return planEdit(std::move(project), false);
}

ProjectDocument::PlanEdit ProjectDocument::sagEdit(std::optional<double> sag) const {
  if (!hasPlan()) throw ff::Error("no plan: open a project or start a new one first");
  ff::Project project = project_;
  project.free_edge_sag = sag;
  // The library checks the sag and says what is wrong (ff::archFreeEdges, ff::archOutline).
  return planEdit(std::move(project), true);
}

ProjectDocument::PlanSnapshot ProjectDocument::buildPlan(const PlanEdit& edit) {
  PlanSnapshot out;
  out.project = edit.project;
  const ff::Project& project = edit.project;
  if (project.plan.isOutline()) {
    if (edit.loads_painted)
      throw ff::Error("this change meshes the outline plan again, and the painted loads belong to the current mesh: "
                      "undo the painting first, or paint after the change");
    ff::ShellProblem problem = ff::buildShellProblem(project);
    out.plan = std::move(problem.plan);
    out.support = std::move(problem.support);
    out.support_height = std::move(problem.support_height);
  } else {
    if (edit.keep_supports) {
      out.support = edit.support;
      out.support_height = edit.heights;
    } else {
      ff::ResolvedSupports r = ff::resolveSupports(edit.base_plan, project.supports);
      out.support = std::move(r.support);
      out.support_height = std::move(r.heights);
    }
    // As ff::buildShellProblem: supports resolved on the loaded plan, then the free edges arched.
    out.plan = project.free_edge_sag ? ff::archFreeEdges(edit.base_plan, out.support, *project.free_edge_sag).plan
                                     : edit.base_plan;
  }
  const ff::WeightedTriangulation wt(out.plan);  // throws for degenerate faces, as setGeometry would
  out.distributed = edit.loads_painted ? edit.distributed : distributedPart(out.plan, project.loads);
  return out;
}

void ProjectDocument::commitPlan(ff::Project project, ff::TriMesh plan, std::vector<bool> support,
                                 Eigen::VectorXd heights, Eigen::VectorXd distributed) {
  setGeometry(std::move(plan));  // throws for degenerate faces before anything else changes
  project_ = std::move(project);
  support_ = std::move(support);
  support_height_ = std::move(heights);
  distributed_ = std::move(distributed);
  setModified(true);
  ++revision_;
  emit planChanged();
  emit supportsChanged();
  emit loadsChanged();
  emit parametersChanged();
}

ProjectDocument::PlanSnapshot ProjectDocument::snapshot() const {
  return {project_, plan_, support_, support_height_, distributed_};
}

void ProjectDocument::restore(const PlanSnapshot& s) {
  commitPlan(s.project, s.plan, s.support, s.support_height, s.distributed);
}

ff::TargetSpec ProjectDocument::target() const { return ff::projectTarget(project_); }

void ProjectDocument::setTarget(const ff::TargetSpec& target) {
  if (!project_.raw.is_object()) project_.raw = nlohmann::json::object();
  if (target.kind == ff::TargetSpec::Kind::None) project_.raw.erase("target");
  else project_.raw["target"] = ff::targetToJson(target, project_.base_dir);
  setModified(true);
  ++revision_;
  emit targetChanged();
}

ff::FitSettings ProjectDocument::fitSettings() const { return ff::projectFitSettings(project_); }

void ProjectDocument::setFitSettings(const ff::FitSettings& fit) {
  if (!project_.raw.is_object()) project_.raw = nlohmann::json::object();
  if (fit.supports == ff::FitSupports::Fixed && fit.plan == ff::FitPlan::Fixed) project_.raw.erase("fit");
  else project_.raw["fit"] = ff::fitToJson(fit);
  setModified(true);
  ++revision_;
  emit targetChanged();
}

Eigen::VectorXd ProjectDocument::loadIntensity() const {
  Eigen::VectorXd q(distributed_.size());
  for (Eigen::Index i = 0; i < q.size(); ++i) q[i] = area_shares_[i] > 0 ? distributed_[i] / area_shares_[i] : 0.0;
  return q;
}

void ProjectDocument::setDistributedLoads(const std::vector<int>& vertices, const std::vector<double>& values) {
  for (size_t k = 0; k < vertices.size() && k < values.size(); ++k)
    if (vertices[k] >= 0 && vertices[k] < numVertices()) distributed_[vertices[k]] = std::max(0.0, values[k]);
  setModified(true);
  ++revision_;
  emit loadsChanged();
}

void ProjectDocument::setPointLoads(const std::vector<ff::PointLoad>& loads) {
  project_.loads.point_loads = loads;
  setModified(true);
  ++revision_;
  emit loadsChanged();
}

Eigen::VectorXd ProjectDocument::totalLoads() const {
  // The same order of operations as ff::computeVertexLoads: intensity part, then point loads.
  Eigen::VectorXd loads = distributed_;
  for (const ff::PointLoad& p : project_.loads.point_loads)
    if (p.vertex >= 0 && p.vertex < loads.size()) loads[p.vertex] += p.load;
  return loads;
}

void ProjectDocument::setH(std::optional<double> H) {
  if (project_.H == H) return;
  project_.H = H;
  setModified(true);
  ++revision_;
  emit parametersChanged();
}

void ProjectDocument::setRise(std::optional<double> rise) {
  if (project_.rise == rise) return;
  project_.rise = rise;
  setModified(true);
  ++revision_;
  emit parametersChanged();
}

void ProjectDocument::setMethod(ff::CompressionMethod method) {
  if (project_.method == method) return;
  project_.method = method;
  setModified(true);
  ++revision_;
  emit parametersChanged();
}

double ProjectDocument::autoH() const {
  if (!hasPlan()) return 0;
  if (auto_h_revision_ != revision_) {
    auto_h_revision_ = revision_;
    try {
      auto_h_ = ff::automaticH(plan_, totalLoads(), support_);
    } catch (const std::exception&) {
      auto_h_ = 0;  // no load on a free vertex: there is no automatic H
    }
  }
  return auto_h_;
}

ff::ShellProblem ProjectDocument::problem() const {
  if (!hasPlan()) throw ff::Error("no plan: open a project or start a new one first");
  ff::ShellProblem problem;
  problem.plan = plan_;
  problem.loads = totalLoads();
  ff::checkLoads(problem.loads, "the loads");
  problem.support = support_;
  problem.support_height = support_height_;
  problem.H = project_.H;
  problem.rise = project_.rise;
  problem.method = project_.method;
  problem.self_weight = project_.self_weight;
  problem.ipopt_dual_metric = project_.ipopt_dual_metric;
  problem.max_iterations = project_.max_iterations.value_or(0);  // the project's "max_iterations"
  return problem;
}

}  // namespace ffgui
