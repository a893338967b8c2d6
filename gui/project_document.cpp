#include "gui/project_document.h"

#include <QDir>
#include <QFileInfo>

#include <algorithm>
#include <cmath>
#include <set>

#include "formfinding/base/atomic_file.h"
#include "formfinding/base/csv.h"
#include "formfinding/base/error.h"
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
  adopt(std::move(project), std::move(plan), std::move(distributed), problem);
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
  plan_ = std::move(plan);
  V_ = ff::vertexMatrix(plan_);
  F_ = ff::faceMatrix(plan_);
  boundary_ = ff::boundaryVertices(plan_);
  area_shares_ = ff::vertexAreaShares(plan_);
  mean_edge_ = wt.numEdges() > 0 ? wt.edgeLengths().mean() : 1.0;
  support_ = problem.support;
  support_height_ = problem.support_height;
  distributed_ = std::move(distributed);
  loads_painted_ = false;
  modified_ = false;
  ++revision_;
  emit reset();
  emit modifiedChanged(false);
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
  project.path = info.absoluteFilePath().toStdString();
  project.base_dir = info.absolutePath().toStdString();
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
  support_[v] = is_support;
  support_height_[v] = 0.0;
  rewriteSupportSpec();
  setModified(true);
  ++revision_;
  emit supportsChanged();
}

void ProjectDocument::rewriteSupportSpec() {
  ff::SupportSpec spec;
  bool all_boundary = true;
  for (int i = 0; i < numVertices(); ++i)
    if (boundary_[i] && !support_[i]) all_boundary = false;
  spec.boundary = all_boundary ? ff::BoundarySupports::All : ff::BoundarySupports::None;
  for (int i = 0; i < numVertices(); ++i) {
    if (!support_[i]) continue;
    if (!(all_boundary && boundary_[i])) spec.vertices.push_back(i);
    if (support_height_[i] != 0.0) spec.heights[i] = support_height_[i];
  }
  project_.supports = spec;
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
