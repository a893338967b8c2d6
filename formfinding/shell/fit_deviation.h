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
// Free edges (a plan whose boundary has free chains, free_chains.h): the unknowns are then the
// coordinates u of the chains' weight space (ChainClosure::space: one per free interior vertex,
// 1-3 per chain), counted from reference weights w_ref of that space (a solve of the plan): w =
// space.weights(u_ref + u), and the dual lengths are the closed ones, l*_plan(w) + ghost(u_ref + u)
// = l*(0) + J_F u, still affine (l*(0) here: at the reference). Everything below reads w_F as u
// (numWeights() of them; without chains u = w_F, numWeights() = numFree()); the heights are
// lifted at every free vertex, the chains' included.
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
// Sizes: plan #V vertices, #E edges; support, loads, support_height, target #V; w_F #weights
// (numWeights()); z_B and its gradient #supports (in the order of supportVertices()).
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
#include "formfinding/weights/weight_space.h"

namespace ff {

struct ChainClosure;

class FitDeviation {
 public:
  // support_height: the supports' heights (the start of z_B with free support heights). closure:
  // the plan's free chains (nullptr or no chains: every boundary vertex a support), with
  // reference_weights (#V, in closure->space; required with chains) the weights of u = 0.
  FitDeviation(const TriMesh& plan, const std::vector<bool>& support, const Eigen::VectorXd& loads,
               const Eigen::VectorXd& support_height, const Eigen::VectorXd& target,
               bool free_support_heights = false, const ChainClosure* closure = nullptr,
               const Eigen::VectorXd& reference_weights = {});

  int numVertices() const { return static_cast<int>(support_.size()); }
  int numFree() const { return static_cast<int>(free_.size()); }  // free vertices (heights lifted)
  int numWeights() const { return static_cast<int>(J_free_.cols()); }  // weight unknowns w_F (u)
  // The weight coordinates of u = 0 in the space (empty without chains: w_F = u).
  const Eigen::VectorXd& referenceCoordinates() const { return u_ref_; }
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
  // #E plan dual lengths (closed ones with chains) for weights w_F.
  Eigen::VectorXd dualLengths(const Eigen::VectorXd& w_free) const;
  // #E x #weights: d l* / d w_F.
  const Eigen::SparseMatrix<double>& dualLengthJacobianFree() const { return J_free_; }
  const Eigen::VectorXd& dualLengthsAtZero() const { return l0_; }
  // #V weights (0 at supports) from w_F, and back (gather: the nearest point of the space).
  Eigen::VectorXd scatter(const Eigen::VectorXd& w_free) const;
  Eigen::VectorXd gather(const Eigen::VectorXd& w) const;
  // The space's coordinates of w_F (u_ref + u with chains; w_F itself without).
  Eigen::VectorXd spaceCoordinates(const Eigen::VectorXd& w_free) const;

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
  WeightSpace space_;
  Eigen::VectorXd u_ref_;
  std::unique_ptr<HeightLifter> lifter_;
  Eigen::VectorXd z_;
  bool evaluated_ = false;
};

}  // namespace ff
