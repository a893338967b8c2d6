#pragma once
// The centre-matching energies of de Goes et al. 2014, §6.2-6.3:
//   S(x, w) = sum_f beta_f |p_f(x) - c_f(x, w)|^2
// with c_f the weighted circumcentre (dual vertex, Eq. 6) and p_f the triangle's incentre
// (S_i, Eq. 29: zero iff adjacent incircles touch, i.e. an incircle/sphere packing) or barycentre
// (S_b, Eq. 27a: well-centred duals). Units: length^2 * [beta].
//
// Triangle weighting beta_f:
//   CurrentArea: beta_f = a_f(x), Eq. 29 as printed (its x-gradient includes d a_f / d x);
//   Fixed:       beta_f given per face, constant in x (e.g. the initial areas);
//   Uniform:     beta_f = one given constant.
// (How the three pack from bad starts: bench/README.md, "Robustness".)
//
// Weights: for fixed x, S is a convex quadratic in w minimised by one Poisson solve (Eq. 28 with
// the chosen centre): M w = 2 b, M = sum_f beta_f grad(psi)^T grad(psi) (the cotan Laplacian
// for beta = area), b_v = sum_f beta_f grad(psi_v) . (c°_f - p_f). w is unique up to a constant
// per connected component; OptimalWeights fixes w = 0 at the first vertex of each component.
// At w*(x), dS(x, w*(x))/dx = dS/dx (envelope theorem), which gradient() returns.
//
// Positions are #V x 3, faces #F x 3 (ccw), weights #V (length^2). Degenerate faces (zero area)
// make value() return +inf; gradient entries of such faces are zero.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <array>
#include <memory>
#include <vector>

#include "formfinding/mesh/mesh.h"

namespace ff {

enum class TriangleCenter { Incenter, Barycenter };
enum class TriangleWeighting { Fixed, Uniform, CurrentArea };
const char* toString(TriangleWeighting w);
const char* toString(TriangleCenter c);

// Connectivity the packing code shares: faces, unique edges (i < j), edge opposite each corner,
// connected components (per vertex), boundary flags.
struct MeshTopology {
  Eigen::MatrixX3i faces;
  Eigen::MatrixX2i edges;
  Eigen::MatrixX3i face_edges;           // face_edges(f, c): edge opposite corner c
  std::vector<int> component;            // per vertex, 0..num_components-1
  int num_components = 0;
  std::vector<bool> boundary_vertex;
  std::vector<std::array<int, 4>> interior_quads;  // per interior edge (i, j, k, m): faces ijk, jim
  int numVertices() const { return static_cast<int>(component.size()); }
  static MeshTopology fromMesh(const TriMesh& mesh);
};

class IncircleEnergy {
 public:
  // face_weights: #F values of beta for Fixed; one value (size 1) for Uniform; ignored (may be
  // empty) for CurrentArea. Throws ff::Error on a size mismatch or a non-positive beta.
  IncircleEnergy(const MeshTopology& topology, TriangleCenter center, TriangleWeighting weighting,
                 const Eigen::VectorXd& face_weights);

  TriangleCenter center() const { return center_; }
  TriangleWeighting weighting() const { return weighting_; }

  double value(const Eigen::MatrixX3d& X, const Eigen::VectorXd& w) const;
  // S and dS/dx (#V x 3, overwritten) at fixed w.
  double valueAndGradient(const Eigen::MatrixX3d& X, const Eigen::VectorXd& w, Eigen::MatrixX3d& grad) const;
  // dS/dw (#V) at fixed x (zero at the optimal weights).
  Eigen::VectorXd weightGradient(const Eigen::MatrixX3d& X, const Eigen::VectorXd& w) const;
  // Residual form S = sum_f |r_f|^2 with r_f = sqrt(beta_f) (p_f - c_f) (3-vector in the face
  // plane), and its Jacobians with respect to the face's corner positions (3 x 9, corner c in
  // columns 3c..3c+2) and corner weights (3 x 3). Returns false (outputs unset) for a degenerate
  // face. For Gauss-Newton solvers.
  bool faceResidual(const Eigen::MatrixX3d& X, const Eigen::VectorXd& w, int f, Eigen::Vector3d& r,
                    Eigen::Matrix<double, 3, 9>& dr_dx, Eigen::Matrix3d& dr_dw) const;
  // Per-face beta at X.
  Eigen::VectorXd faceWeights(const Eigen::MatrixX3d& X) const;
  // Per-face centres p_f (incentre or barycentre) and dual vertices c_f(w): #F x 3.
  Eigen::MatrixX3d centers(const Eigen::MatrixX3d& X) const;
  Eigen::MatrixX3d dualVertices(const Eigen::MatrixX3d& X, const Eigen::VectorXd& w) const;

  const MeshTopology& topology() const { return topo_; }

 private:
  const MeshTopology& topo_;
  TriangleCenter center_;
  TriangleWeighting weighting_;
  Eigen::VectorXd beta_;
};

// The weight step: w*(x) = argmin_w S(x, w) by a sparse solve per call. The symbolic analysis is
// done once (the pattern depends only on the connectivity). The first solve after construction or
// refresh() factorises M(x) numerically; later solves run conjugate gradients preconditioned by
// that factor, warm-started from the previous weights, to a relative residual of 1e-13 (falling
// back to a new factorisation when that takes more than max_cg_iterations). Positions that move
// little between solves (a line search, an L-BFGS round) thus cost a few triangular solves each.
// Throws ff::Error when the system is not positive definite (degenerate faces).
class OptimalWeights {
 public:
  explicit OptimalWeights(const IncircleEnergy& energy, int max_cg_iterations = 25);
  ~OptimalWeights();
  // #V weights, zero at the first vertex of each component.
  Eigen::VectorXd solve(const Eigen::MatrixX3d& X);
  // The next solve refactorises (call when positions changed a lot, e.g. after a projection).
  void refresh() { refresh_ = true; }
  int factorizations() const { return factorizations_; }
  int cgIterations() const { return cg_iterations_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int max_cg_ = 25;
  bool refresh_ = true;
  int factorizations_ = 0;
  int cg_iterations_ = 0;
};

}  // namespace ff
