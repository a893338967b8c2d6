#pragma once
// The refinement step of a fit to a target (issue 15, shell_fit.h): the deviation of the lifted
// shell minimised over the force densities, by Gauss-Newton steps on a log barrier for q >= 0,
// every iterate lifted exactly.
//
// Unknowns p = (u_F, s), u = s w the free vertices' scaled weights (supports keep w = 0) and s the
// stress scale: the force densities q_e = s l*_e(w) / l_e = (J_e u + s l*_e(0)) / l_e are linear
// in p (l* = l*(0) + J_F w_F, as in the first step, fit_first_step.h), and the heights are the
// exact lift sum_j q_ij (z_i - z_j) = rho_i at free vertices, z_b = support height (fit_deviation.h
// with w = u / s, t = 1 / s). Minimised:
//   Phi_mu(p) = f(p) / f0 - mu sum_e log(q_e l_e / (s0 ell)),   f = 1/2 sum_i a_i (z_i - zbar_i)^2,
// over the edges e with a free endpoint (f0, s0: the start's f and s; ell the mean plan edge length),
// for mu decreasing by 10 to mu m <= tolerance (m barrier rows). Each step solves the Gauss-Newton
// system (J^T A J / f0 + mu K^T Q^-2 K + delta I) dp = -grad Phi, J = dz_F / dp = -L_FF^-1 G
// (G = d(sum_j q_ij (z_i - z_j)) / dp at fixed z), as the sparse quasi-definite system
//   [ mu K^T Q^-2 K + delta I      G^T             ] [dp]   [ -grad barrier ]
//   [ G                       -L_FF (A/f0)^-1 L_FF ] [y ] = [ L_FF (z - zbar)_F ]
// by one sparse LDL^T (its symbolic analysis once), then a backtracking line search on Phi_mu that
// keeps every q_e above 0.5% of its value (fraction to the boundary). delta = 1e-10 x the largest
// diagonal entry removes the direction that does not change q when the supports lie on a circle
// ((u, s) + k (-s w_c, 1) with J w_c = l*(0)).
// (Why not the full space (u, z, s) with Ipopt and its exact Hessian: bench/README.md, "Fit to a
// target", tried and dropped.)
//
// Sizes: free #free, p #free + 1. Units: as fit_deviation.h (u force x length, s force/length).
// Failure behaviour: a start with some q_e below 1% of its w = 0 value is moved towards the w = 0
// weights at the same s until none is; a plan with some l*_e(0) <= 0 is refused (ff::Error:
// refineFitApplies tells beforehand);
// a step whose lift fails (singular L_FF) is halved; the result reports its iterations and whether
// the barrier reached its tolerance, never throws after the start.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <vector>

#include "formfinding/shell/fit_deviation.h"

namespace ff {

// The pieces of one Gauss-Newton step at a point p (scaled: x = (u_F / (s0 ell^2), s / s0)).
class FitReducedProblem {
 public:
  FitReducedProblem(FitDeviation& dev, double s0, double f0);
  int numVariables() const { return dev_.numFree() + 1; }
  int numBarrierRows() const { return static_cast<int>(K_.rows()); }

  Eigen::VectorXd pack(const Eigen::VectorXd& w_free, double s) const;
  Eigen::VectorXd weights(const Eigen::VectorXd& x) const;  // w_F = u / s
  double inverseStressScale(const Eigen::VectorXd& x) const { return 1.0 / (x[x.size() - 1] * s0_); }
  // q_e l_e / (s0 ell) per barrier row (linear in x: K x).
  Eigen::VectorXd barrierRows(const Eigen::VectorXd& x) const { return K_ * x; }
  const Eigen::SparseMatrix<double>& barrierJacobian() const { return K_; }

  // Lifts the heights at x (one factorisation); false when the lift fails. Then:
  bool evaluate(const Eigen::VectorXd& x);
  double deviation() const { return f_; }        // f / f0
  const Eigen::VectorXd& heights() const { return dev_.heights(); }
  Eigen::VectorXd deviationGradient() const;     // d(f / f0) / dx, by the adjoint
  // #free x (#free + 1): d(sum_j q_ij (z_i - z_j))_F / dx at the lifted z; and L_FF(q).
  Eigen::SparseMatrix<double> equilibriumJacobian() const;
  Eigen::SparseMatrix<double> laplacian() const;
  Eigen::VectorXd residualWeights() const;       // a_F / f0

 private:
  FitDeviation& dev_;
  double s0_, f0_, ell_, ell2_;
  std::vector<int> free_index_;
  Eigen::SparseMatrix<double, Eigen::RowMajor> Jl_;
  Eigen::SparseMatrix<double> K_;
  Eigen::VectorXd x_, q_;
  double f_ = 0;
};

struct FitRefinement {
  Eigen::VectorXd w_free;  // #free weights of the last iterate
  double t = 0;            // its inverse stress scale 1 / s
  int iterations = 0;      // Gauss-Newton steps (= factorisations of the step's system)
  int lifts = 0;           // height lifts (factorisations of L_FF), line search included
  bool converged = false;  // mu m <= tolerance and the last step's decrement small
};

// True when every edge with a free endpoint has l*_e(0) >= 1e-6 x the mean edge length (the w = 0
// weights are strictly inside q > 0, so every start can be moved inside: interiorStart).
bool refineFitApplies(const FitDeviation& dev);

// From (w_start, t_start); tolerance on mu x (barrier rows), at most max_iterations steps.
FitRefinement refineFit(FitDeviation& dev, const Eigen::VectorXd& w_start, double t_start, int max_iterations,
                        double tolerance);

}  // namespace ff
