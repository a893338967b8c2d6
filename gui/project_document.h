#pragma once
// The project being edited in formfind-gui: an ff::Project (the file's contents) plus the plan
// mesh and the per-vertex data the editors change (supports, distributed loads, point loads).
//
// The document only stores and mutates; undo/redo lives in edit_commands.h (every mutation a
// designer makes goes through a QUndoCommand that calls the setters below). problem() assembles
// the ff::ShellProblem the solve consumes: for an unedited project it is bit-identical to
// ff::buildShellProblem(project) (same plan, same loads summed in the same order), so the GUI's
// residuals equal those of `formfind solve` on the same file.
//
// Loads: `distributedLoads()` (#V, force) is the integrated intensity part (uniform, image or
// CSV source, or painted); point loads (ff::PointLoad, force) are kept as a list and added on
// top. Painting turns the intensity source into per-vertex loads, written on save as a CSV
// ("id,load") next to the project file and referenced by "loads": {"csv": ...}.
// Free edges (issue 14): the Supports tool frees boundary vertices, cornersOnlyEdit() supports the
// plan's corners by the library's rule ("supports": {"corners": true}), sagEdit() arches the free
// edges ("free_edges": {"sag": s}). The plan then is what ff::buildShellProblem makes of the
// project: a mesh plan is the loaded plan (basePlan()) arched for the current supports
// (ff::archFreeEdges), so a support change re-arches it (vertex ids kept); an outline plan is
// meshed again (ff::buildShellProblem) when its outline-level supports or the sag change, and
// vertex-level support changes are written as "vertices" ids of that mesh.
// Such plan edits are made in three steps, so that the long part runs off the GUI thread
// (plan_editor.h): an *Edit() call copies what the rebuild needs (PlanEdit), the static
// buildPlan() builds the new plan from it alone, restore() commits the result.
// Fit target (issue 15): setTarget() sets the project's "target" section (fit_target.h), which
// `formfind fit` reads and saveAs() writes.
// Failure behaviour: open/new/save and every edit that can be refused (a sag the library refuses,
// an arch that folds a triangle, freeing an outline-level support of an arched outline plan,
// re-meshing an outline plan with painted loads) throw ff::Error (one line) and leave the document
// unchanged: the *Edit() calls for what they can tell at once, buildPlan() for the rest.
#include <QObject>
#include <QString>

#include <Eigen/Core>
#include <vector>

#include "formfinding/io/fit_target.h"
#include "formfinding/io/project.h"
#include "formfinding/shell/shell_problem.h"

namespace ffgui {

class ProjectDocument : public QObject {
  Q_OBJECT
 public:
  explicit ProjectDocument(QObject* parent = nullptr);

  // Replace the document's content. Throw ff::Error without changing anything on failure.
  void open(const QString& project_file);
  // A new, unsaved project on a plan mesh file or an outline (.json/.dxf) meshed with max_edge.
  void newFromPlanMesh(const QString& mesh_file);
  void newFromOutline(const QString& outline_file, double max_edge);
  // Writes the project (and the painted loads' CSV when the loads were painted) to `path`.
  void saveAs(const QString& path);

  bool hasPlan() const { return plan_.n_vertices() > 0; }
  const ff::Project& project() const { return project_; }
  const ff::TriMesh& plan() const { return plan_; }
  QString filePath() const { return QString::fromStdString(project_.path); }
  QString displayName() const;
  bool isModified() const { return modified_; }
  // Increases with every change of the solve's input (a result remembers the revision it is for).
  int revision() const { return revision_; }
  void setModified(bool modified);

  int numVertices() const { return static_cast<int>(plan_.n_vertices()); }
  const Eigen::MatrixX3d& planVertices() const { return V_; }
  const Eigen::MatrixX3i& planFaces() const { return F_; }
  const std::vector<bool>& boundary() const { return boundary_; }
  const Eigen::VectorXd& areaShares() const { return area_shares_; }  // #V, plan area per vertex
  double meanEdgeLength() const { return mean_edge_; }

  // --- supports ---------------------------------------------------------------------------
  const std::vector<bool>& supports() const { return support_; }
  const Eigen::VectorXd& supportHeights() const { return support_height_; }
  int supportCount() const;
  // Makes vertex v a support (height 0) or a free vertex. A mesh plan's support spec is rewritten
  // as {"boundary": b, "vertices": [...]} with the fewest explicit ids (boundary kept when every
  // boundary vertex is still a support). An outline plan adds or removes v in "vertices"; freeing
  // a vertex its outline-level supports (boundary, corners, segments, holes) pin rewrites them as
  // explicit ids, which is refused (ff::Error) when the sag or on-outline "points" make the mesh
  // depend on them. Refused (ff::Error) when supportsShapePlan(): that change is a supportEdit().
  void setSupport(int v, bool is_support);
  // A mesh plan with arched free edges: a support change re-arches the plan (supportEdit()).
  bool supportsShapePlan() const { return !project_.plan.isOutline() && project_.free_edge_sag.has_value(); }

  // --- free edges ---------------------------------------------------------------------------
  std::optional<double> sag() const { return project_.free_edge_sag; }
  // A mesh plan as loaded, before arching (== plan() without a sag); empty for outline plans.
  const ff::TriMesh& basePlan() const { return base_plan_; }

  // Everything a plan edit (supports, sag) can change, for undo (edit_commands.h).
  struct PlanSnapshot {
    ff::Project project;
    ff::TriMesh plan;
    std::vector<bool> support;
    Eigen::VectorXd support_height, distributed;
  };
  PlanSnapshot snapshot() const;
  // Commits a snapshot (an undo step, or a buildPlan() result) as the document's plan.
  void restore(const PlanSnapshot& snapshot);

  // A plan edit's input, copied from the document: buildPlan() reads nothing else.
  struct PlanEdit {
    ff::Project project;            // the project after the edit
    bool keep_supports = false;     // mesh plan: support / heights as given (else project.supports resolved)
    std::vector<bool> support;      // #V of the loaded plan
    Eigen::VectorXd heights;        // #V
    ff::TriMesh base_plan;          // basePlan()
    bool loads_painted = false;     // painted loads are kept as they are (distributed)
    Eigen::VectorXd distributed;    // #V
  };
  // "free_edges": {"sag": s} (0 < s < 0.5; the library checks it), or nullopt for straight free edges.
  PlanEdit sagEdit(std::optional<double> sag) const;
  // Supports exactly at the plan's corners ({"boundary": false, "corners": true}: the library's
  // corner rule, ff::planCorners); pillars, points and heights are dropped.
  PlanEdit cornersOnlyEdit() const;
  // Vertex v a support or free on a plan whose supports shape it (supportsShapePlan()).
  PlanEdit supportEdit(int v, bool is_support) const;
  // The plan after an edit, as ff::buildShellProblem makes it of edit.project (see the top). Reads
  // no document: safe on any thread. Throws ff::Error (the library's line) when refused.
  static PlanSnapshot buildPlan(const PlanEdit& edit);

  // --- fit target ---------------------------------------------------------------------------
  // The project's "target" (Kind::None without one); setTarget writes it as the section
  // (ff::targetToJson, paths relative to the project's folder), None removes it.
  ff::TargetSpec target() const;
  void setTarget(const ff::TargetSpec& target);
  // The project's "fit" options (fit_target.h; defaults without the section); setFitSettings writes
  // them (removes the section when they are the defaults) and emits targetChanged.
  ff::FitSettings fitSettings() const;
  void setFitSettings(const ff::FitSettings& fit);

  // --- loads --------------------------------------------------------------------------------
  const Eigen::VectorXd& distributedLoads() const { return distributed_; }
  // Distributed load per plan area (force / length^2) at each vertex: distributed / area share.
  Eigen::VectorXd loadIntensity() const;
  // Sets the distributed loads of the given vertices (painting). Values must be >= 0.
  void setDistributedLoads(const std::vector<int>& vertices, const std::vector<double>& values);
  bool loadsPainted() const { return loads_painted_; }
  void setLoadsPainted(bool painted) { loads_painted_ = painted; }
  const std::vector<ff::PointLoad>& pointLoads() const { return project_.loads.point_loads; }
  void setPointLoads(const std::vector<ff::PointLoad>& loads);
  Eigen::VectorXd totalLoads() const;  // distributed + point loads, #V

  // --- solve parameters ---------------------------------------------------------------------
  std::optional<double> H() const { return project_.H; }
  void setH(std::optional<double> H);
  std::optional<double> rise() const { return project_.rise; }
  void setRise(std::optional<double> rise);
  ff::CompressionMethod method() const { return project_.method; }
  void setMethod(ff::CompressionMethod method);
  // H = "auto" for the current loads and supports (ff::automaticH); 0 when there is none.
  double autoH() const;
  QString lengthUnit() const { return QString::fromStdString(project_.units); }

  // The solve's input for the current state.
  ff::ShellProblem problem() const;

 signals:
  void reset();            // new plan (everything changed)
  void planChanged();      // the plan's geometry or mesh changed (sag, outline re-meshed, undo)
  void supportsChanged();
  void loadsChanged();
  void parametersChanged();
  void modifiedChanged(bool modified);
  void targetChanged();

 private:
  void adopt(ff::Project project, ff::TriMesh plan, Eigen::VectorXd distributed, const ff::ShellProblem& problem);
  void setGeometry(ff::TriMesh plan);
  // The support spec after toggling v (see setSupport); throws when it cannot be written.
  ff::SupportSpec toggledSpec(int v, bool is_support, const std::vector<bool>& support,
                              const Eigen::VectorXd& heights) const;
  // A PlanEdit of `project` with the document's plan data (and its supports when keep_supports).
  PlanEdit planEdit(ff::Project project, bool keep_supports) const;
  void commitPlan(ff::Project project, ff::TriMesh plan, std::vector<bool> support, Eigen::VectorXd heights,
                  Eigen::VectorXd distributed);

  ff::Project project_;
  ff::TriMesh plan_;
  ff::TriMesh base_plan_;
  Eigen::MatrixX3d V_;
  Eigen::MatrixX3i F_;
  std::vector<bool> boundary_;
  Eigen::VectorXd area_shares_;
  double mean_edge_ = 1;
  std::vector<bool> support_;
  Eigen::VectorXd support_height_;
  Eigen::VectorXd distributed_;
  bool loads_painted_ = false;
  bool modified_ = false;
  int revision_ = 0;
  mutable int auto_h_revision_ = -1;
  mutable double auto_h_ = 0;
};

}  // namespace ffgui
