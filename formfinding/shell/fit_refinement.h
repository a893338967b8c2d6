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
// for mu decreasing by 10 to mu m <= tolerance (m barrier rows). Each step solves the primal-dual
// Gauss-Newton system (J^T A J / f0 + K^T Sigma K + delta I) dp = -grad Phi, J = dz_F / dp =
// -L_FF^-1 G (G = d(sum_j q_ij (z_i - z_j)) / dp at fixed z), Sigma = diag(y_e / r_e) with r = K p
// the rows and y their duals (y = mu / r at the start and at each new mu; after each step the
// Newton step of the linearised r y = mu, its own fraction to the boundary, kept within 1e-10 ..
// 1e10 x mu / r; bench/README.md compares it with the primal Sigma = mu / r^2), as the sparse
// quasi-definite system
//   [ K^T Sigma K + delta I        G^T             ] [dp]   [ -grad barrier ]
//   [ G                       -L_FF (A/f0)^-1 L_FF ] [y ] = [ L_FF (z - zbar)_F ]
// by one sparse LDL^T (its symbolic analysis once), then a backtracking line search on Phi_mu that
// keeps every q_e above 0.5% of its value (fraction to the boundary). delta = 1e-10 x the largest
// diagonal entry removes the direction that does not change q when the supports lie on a circle
// ((u, s) + k (-s w_c, 1) with J w_c = l*(0)).
// (Why not the full space (u, z, s) with Ipopt and its exact Hessian: bench/README.md, "Fit to a
// target", tried and dropped.)
//
// Free support heights (dev.freeSupportHeights()): p = (u_F, s, z_B) with the supports' heights
// too (scaled x_z = z_B / ell; no barrier row), G gains the columns d/dz_B = -q_ib ell, and the
// supports' own term 1/2 sum_b a_b (z_b - zbar_b)^2 adds a_B ell^2 / f0 to the (1,1) block's
// diagonal and -a_B (z_B - zbar_B) ell / f0 to its right-hand side.
// Free edges (dev with a chain closure, fit_deviation.h): u_F are the closure space's coordinates
// (dev.numWeights() of them), the heights and the rows of G and L_FF every free vertex's.
// Sizes: u_F #weights, p #weights + 1 (+ #supports with free support heights), G #free x p. Units: as fit_deviation.h (u force x length, s force/length).
// Interior start: the barrier needs every q_e > 0, and plans with cocircular neighbours (the bench
// disks' rims: l*_e(0) = 2e-16) or a non-Delaunay plan have rows at or below 0 for w = 0. The
// opening weights w_o (openingWeights) are 0 when every l*_e(0) >= 1e-6 ell; else the least-norm
// change of the free weights that sets l*_e = 1% of l_e on those rows, J_C d = 0.01 l_C - l*_C(0)
// (J_C their rows of J_F), scaled down until every other row keeps half its w = 0 value. A start
// with some q_e below 1% of its value at w_o (same s) is moved towards w_o until none is.
// Failure behaviour: a plan whose rows w_o cannot all open (>= 1e-6 ell) is refused (ff::Error:
// refineFitApplies tells beforehand);
// a step whose lift fails (singular L_FF) is halved; the result reports its iterations and whether
// the barrier reached its tolerance, never throws after the start. progress (optional) is called
// after every accepted step; false stops there (FitRefinement::cancelled).
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <functional>
#include <optional>
#include <vector>

#include "formfinding/shell/fit_deviation.h"

namespace ff {

// The pieces of one Gauss-Newton step at a point p (scaled: x = (u_F / (s0 ell^2), s / s0)).
class FitReducedProblem {
 public:
  FitReducedProblem(FitDeviation& dev, double s0, double f0);
  int numVariables() const { return dev_.numWeights() + 1 + numHeightVariables(); }
  int numHeightVariables() const { return dev_.freeSupportHeights() ? dev_.numSupports() : 0; }
  int numBarrierRows() const { return static_cast<int>(K_.rows()); }

  // x from free weights and s (x_z from the deviation's current support heights).
  Eigen::VectorXd pack(const Eigen::VectorXd& w_free, double s) const;
  Eigen::VectorXd packAtScale(const Eigen::VectorXd& w_free, double xs) const;  // x with x_s = xs
  Eigen::VectorXd weights(const Eigen::VectorXd& x) const;  // w_F = u / s
  Eigen::VectorXd supportHeights(const Eigen::VectorXd& x) const;  // z_B (empty when fixed)
  double inverseStressScale(const Eigen::VectorXd& x) const { return 1.0 / (x[dev_.numWeights()] * s0_); }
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
  // The supports' own term (free support heights; zero elsewhere): its Gauss-Newton diagonal
  // a_B ell^2 / f0 and its gradient a_B (z_B - zbar_B) ell / f0, both of size numVariables().
  Eigen::VectorXd directHessianDiagonal() const;
  Eigen::VectorXd directGradient() const;

 private:
  FitDeviation& dev_;
  double s0_, f0_, ell_, ell2_;
  std::vector<int> free_index_, support_index_;
  Eigen::SparseMatrix<double, Eigen::RowMajor> Jl_;
  Eigen::SparseMatrix<double> K_;
  Eigen::VectorXd x_, q_;
  double f_ = 0;
};

struct FitRefinement {
  Eigen::VectorXd w_free;  // #free weights of the last iterate
  double t = 0;            // its inverse stress scale 1 / s
  Eigen::VectorXd z_support;  // #supports: its support heights (free support heights; else empty)
  int iterations = 0;      // Gauss-Newton steps (= factorisations of the step's system)
  int lifts = 0;           // height lifts (factorisations of L_FF), line search included
  bool converged = false;  // mu m <= tolerance and the last step's decrement small
  bool cancelled = false;  // progress returned false
};

// After each accepted step: its number (1-based, = iterations so far) and the lifted f (length^4,
// fit_deviation.h). Returns false to stop.
using FitStepCallback = std::function<bool(int step, double f)>;

// #free opening weights w_o (above): every edge with a free endpoint has l*_e(w_o) >= 1e-6 x the mean
// edge length, so every start can be moved inside; zero when l*(0) already is; nullopt when the
// least-norm opening cannot reach that (a dual length no free weight moves, or openings that close
// other rows).
std::optional<Eigen::VectorXd> openingWeights(const FitDeviation& dev);
// openingWeights(dev) has a value.
bool refineFitApplies(const FitDeviation& dev);

// From (w_start, t_start) and, with free support heights, dev's current support heights; tolerance on mu x (barrier rows), at most max_iterations steps.
FitRefinement refineFit(FitDeviation& dev, const Eigen::VectorXd& w_start, double t_start, int max_iterations,
                        double tolerance, const FitStepCallback& progress = {});

}  // namespace ff
