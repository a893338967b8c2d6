#pragma once
// Levenberg-Marquardt minimisation of a sum of squares F = |r|^2 over n unknowns, for problems
// whose Gauss-Newton matrix J^T J keeps one sparsity pattern for the whole run.
//
// Each step solves (J^T J + lambda D + 1e-14 I) dz = -J^T r, D = diag(J^T J), either by conjugate
// gradients preconditioned with the last Cholesky factor (conjugate_gradient.h) or by a new
// numeric CHOLMOD factorisation; the symbolic analysis is done once per LevenbergMarquardt object
// and reused by every later step and every later minimize(), and so is the last factor.
// CG is tried when a factor exists and either the last step was rejected (same J^T J, more
// damping) or the last accepted step cut F by the factor 1 / pcg_after_ratio or more (the fast
// local phase, where J^T J changes little); it must reach the relative residual cg_tolerance
// within cg_iterations, else the step is factorised.
// Damping: starts at initial_damping; an accepted step divides it by 5 (down to 1e-12), a
// rejected one multiplies it by 8, a damped matrix that is not positive definite by 10.
//
// The problem owns its point: a step's trial point may be a retraction of z + dz onto a manifold
// (the problem's business); the solver sees only F, J^T r and the values of J^T J there. A trial
// that can be evaluated and has a smaller F is accepted.
// Stops (status, never thrown): F <= value_tolerance before a step (ValueBelowTolerance); the
// problem says it is solved after an accepted step (Solved); max_iterations steps solved
// (MaxIterations); a rejected step with lambda > 1e12 or |dz|_inf < 1e-15 (StepRejected); no
// positive definite damped matrix up to lambda 1e12 (NotPositiveDefinite); the problem's
// proceed() returned false (Stopped).
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <vector>

#include "solver/sparse_cholesky.h"

namespace ff {

// The Gauss-Newton model of a sum of squares at a point.
struct NormalEquations {
  double value = 0;          // F = |r|^2
  Eigen::VectorXd gradient;  // J^T r (n; half the gradient of F)
  Eigen::VectorXd hessian;   // values of J^T J in the solver's pattern (pattern().valuePtr() order)
};

class LeastSquaresProblem {
 public:
  virtual ~LeastSquaresProblem() = default;
  // The model at the trial point reached from the current point by the step dz (n). False when
  // the trial point cannot be evaluated (outside the problem's domain): the step is rejected.
  virtual bool evaluateTrial(const Eigen::VectorXd& dz, NormalEquations& trial) = 0;
  // The last evaluated trial point becomes the current point; relative_decrease = (F - F_trial) / F
  // in (0, 1]. Returns true when the problem is solved there (the minimisation stops).
  virtual bool acceptTrial(double relative_decrease) = 0;
  // Called before every step with the current F; false stops the minimisation.
  virtual bool proceed(double /*value*/) { return true; }
};

struct LevenbergMarquardtOptions {
  int max_iterations = 100;       // steps solved (accepted or rejected), > 0
  double value_tolerance = 0;     // stop when F <= this, >= 0
  double initial_damping = 1e-6;  // lambda of the first step, > 0
  double cg_tolerance = 1e-6;     // relative residual a preconditioned CG step must reach, > 0
  int cg_iterations = 8;          // CG iterations before falling back to a factorisation, >= 0
  double pcg_after_ratio = 1e-4;  // CG is tried after an accepted step with F_trial <= this * F
  void validate() const;          // throws std::invalid_argument naming the bad option
};

enum class LevenbergMarquardtStatus { ValueBelowTolerance, Solved, MaxIterations, StepRejected, NotPositiveDefinite, Stopped };
const char* toString(LevenbergMarquardtStatus s);

struct LevenbergMarquardtResult {
  LevenbergMarquardtStatus status = LevenbergMarquardtStatus::MaxIterations;
  int iterations = 0;  // steps solved
  double value = 0;    // F at the final current point
};

class LevenbergMarquardt {
 public:
  // pattern: n x n, compressed, lower triangle including every diagonal entry (values ignored).
  // Throws std::invalid_argument otherwise.
  explicit LevenbergMarquardt(Eigen::SparseMatrix<double> pattern);
  LevenbergMarquardt(const LevenbergMarquardt&) = delete;
  LevenbergMarquardt& operator=(const LevenbergMarquardt&) = delete;

  const Eigen::SparseMatrix<double>& pattern() const { return matrix_; }
  // Minimises from the current point, whose model is `current` (updated to the final point's).
  LevenbergMarquardtResult minimize(LeastSquaresProblem& problem, NormalEquations& current,
                                    const LevenbergMarquardtOptions& options);
  int factorizations() const { return factorizations_; }  // numeric factorisations so far
  int cgIterations() const { return cg_iterations_; }      // preconditioned CG iterations so far

 private:
  // The step of one damped system into dz; false when no step could be solved at this damping.
  bool solveStep(const NormalEquations& current, double lambda, const LevenbergMarquardtOptions& options,
                 Eigen::VectorXd& dz);

  Eigen::SparseMatrix<double> matrix_;  // the pattern; values overwritten by every step's matrix
  std::vector<int> diagonal_;           // value slot of each diagonal entry
  SparseCholesky cholesky_;
  bool factor_valid_ = false;
  bool try_cg_ = true;
  int factorizations_ = 0;
  int cg_iterations_ = 0;
};

}  // namespace ff
