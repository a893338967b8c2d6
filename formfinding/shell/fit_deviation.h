#pragma once
// The deviation of a lifted shell from a target surface, as a function of the weights and the
// stress scale, with its adjoint gradient (issue 15, the refinement step of shell_fit.h):
//
//   f(w, t) = 1/2 sum_i a_i (z_i(w, t) - zbar_i)^2,
//   z(w, t): (Delta^w z)_i = t rho_i at free vertices i, z_b = support height at supports b,
//
// t = 1/s the inverse stress scale (q = s star), a_i the plan's vertex area shares (1/3 of the
// incident triangles' areas: load_map.h's vertexAreaShares), zbar the target heights. Only the
// free vertices' weights w_F are unknowns (supports keep w = 0).
//
// Gradient by one adjoint solve with the same factor of L_FF(w): with r_F = a_F (z_F - zbar_F)
// and L_FF lambda = r_F,
//   df/dt   =  rho_F . lambda,
//   df/dw_F = -J_F^T v,   v_e = (lambda_i - lambda_j)(z_i - z_j) / l_e   for e = (i, j), lambda_b = 0,
// J_F the plan's dual-length Jacobian on the free weights (l* = l*(0) + J_F w_F is affine in w),
// and, with free support heights (z_F depends on z_B through L_FF z_F = t rho_F - L_FB z_B),
//   df/dz_b = a_b (z_b - zbar_b) + sum_{free i ~ b} star_ib lambda_i.
// One evaluation = one numeric factorisation (HeightLifter, CHOLMOD) and two solves.
//
// Sizes: plan #V vertices, #E edges; support, loads, support_height, target #V; w_F #free; z_B and
// its gradient #supports (in the order of supportVertices()).
// Units: weights length^2, loads force, t = 1/s in length/force (t rho is a length: Delta^w has
// dimensionless stars), f in length^4 (area x length^2).
// Failure behaviour: sizes that disagree throw ff::Error; a weight vector whose L_FF is singular
// (stars that leave a free vertex unconnected) throws ff::Error from the lift.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <memory>
#include <vector>

#include "formfinding/mesh/mesh.h"
#include "formfinding/shell/height_lift.h"

namespace ff {

class FitDeviation {
 public:
  // support_height: the supports' heights (the start of z_B with free support heights).
  FitDeviation(const TriMesh& plan, const std::vector<bool>& support, const Eigen::VectorXd& loads,
               const Eigen::VectorXd& support_height, const Eigen::VectorXd& target,
               bool free_support_heights = false);

  int numVertices() const { return static_cast<int>(support_.size()); }
  int numFree() const { return static_cast<int>(free_.size()); }
  const std::vector<int>& freeVertices() const { return free_; }
  int numSupports() const { return static_cast<int>(supports_.size()); }
  const std::vector<int>& supportVertices() const { return supports_; }
  bool freeSupportHeights() const { return free_support_heights_; }
  const Eigen::MatrixX2i& edges() const { return edges_; }
  const Eigen::VectorXd& planEdgeLengths() const { return lengths_; }
  const Eigen::VectorXd& vertexAreas() const { return areas_; }
  const std::vector<bool>& support() const { return support_; }
  const Eigen::VectorXd& loads() const { return loads_; }
  const Eigen::VectorXd& supportHeights() const { return support_height_; }  // #V (read at supports)
  // The supports' heights z_B (#supports) and, with free support heights only (else ff::Error),
  // their new values for the next evaluate().
  Eigen::VectorXd supportHeightsAtSupports() const;
  void setSupportHeights(const Eigen::VectorXd& z_supports);
  const Eigen::VectorXd& target() const { return target_; }
  // #E plan dual lengths for free weights w_F.
  Eigen::VectorXd dualLengths(const Eigen::VectorXd& w_free) const;
  // #E x #free: d l* / d w_F.
  const Eigen::SparseMatrix<double>& dualLengthJacobianFree() const { return J_free_; }
  const Eigen::VectorXd& dualLengthsAtZero() const { return l0_; }
  // #V weights (0 at supports) from free weights.
  Eigen::VectorXd scatter(const Eigen::VectorXd& w_free) const;
  Eigen::VectorXd gather(const Eigen::VectorXd& w) const;

  // Lifts z(w_F, t) (one factorisation) and returns f; heights() then holds z.
  double evaluate(const Eigen::VectorXd& w_free, double t);
  // The gradient at the point of the last evaluate() (one more solve with its factor); g_support
  // (optional, free support heights only) gets df/dz_B.
  void gradient(Eigen::VectorXd& g_w, double& g_t, Eigen::VectorXd* g_support = nullptr) const;
  const Eigen::VectorXd& heights() const { return z_; }

 private:
  std::vector<bool> support_;
  std::vector<int> free_, supports_;
  bool free_support_heights_ = false;
  Eigen::MatrixX2i edges_;
  Eigen::VectorXd lengths_, areas_, loads_, support_height_, target_, l0_, stars_;
  Eigen::SparseMatrix<double> J_free_;
  std::unique_ptr<HeightLifter> lifter_;
  Eigen::VectorXd z_;
  bool evaluated_ = false;
};

}  // namespace ff
