#include "solver/levenberg_marquardt.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>

#include "solver/conjugate_gradient.h"

namespace ff {

namespace {

constexpr double kDiagonalShift = 1e-14;  // absolute, keeps an all-zero row factorisable
constexpr double kMaxDamping = 1e12;
constexpr double kMinDamping = 1e-12;
constexpr double kMinStep = 1e-15;        // |dz|_inf of a rejected step below which nothing is left to try

}  // namespace

void LevenbergMarquardtOptions::validate() const {
  if (max_iterations < 1) throw std::invalid_argument("max_iterations must be at least 1");
  if (!(value_tolerance >= 0)) throw std::invalid_argument("value_tolerance must be >= 0");
  if (!(initial_damping > 0)) throw std::invalid_argument("initial_damping must be positive");
  if (!(cg_tolerance > 0)) throw std::invalid_argument("cg_tolerance must be positive");
  if (cg_iterations < 0) throw std::invalid_argument("cg_iterations must be >= 0");
  if (!(pcg_after_ratio >= 0 && pcg_after_ratio <= 1)) throw std::invalid_argument("pcg_after_ratio must lie in [0, 1]");
}

const char* toString(LevenbergMarquardtStatus s) {
  switch (s) {
    case LevenbergMarquardtStatus::ValueBelowTolerance: return "value below tolerance";
    case LevenbergMarquardtStatus::Solved: return "solved";
    case LevenbergMarquardtStatus::MaxIterations: return "iteration limit reached";
    case LevenbergMarquardtStatus::StepRejected: return "step rejected at every damping";
    case LevenbergMarquardtStatus::NotPositiveDefinite: return "damped matrix not positive definite";
    case LevenbergMarquardtStatus::Stopped: return "stopped";
  }
  return "unknown";
}

LevenbergMarquardt::LevenbergMarquardt(Eigen::SparseMatrix<double> pattern) : matrix_(std::move(pattern)) {
  if (matrix_.rows() != matrix_.cols()) throw std::invalid_argument("the J^T J pattern must be square");
  if (!matrix_.isCompressed()) throw std::invalid_argument("the J^T J pattern must be compressed");
  const int n = static_cast<int>(matrix_.cols());
  const int* outer = matrix_.outerIndexPtr();
  const int* inner = matrix_.innerIndexPtr();
  diagonal_.resize(n);
  for (int i = 0; i < n; ++i) {
    const int* p = std::lower_bound(inner + outer[i], inner + outer[i + 1], i);
    if (p == inner + outer[i + 1] || *p != i)
      throw std::invalid_argument("the J^T J pattern lacks diagonal entry " + std::to_string(i));
    if (outer[i] < outer[i + 1] && inner[outer[i]] < i)
      throw std::invalid_argument("the J^T J pattern must be the lower triangle (column " + std::to_string(i) + ")");
    diagonal_[i] = static_cast<int>(p - inner);
  }
}

bool LevenbergMarquardt::solveStep(const NormalEquations& current, double lambda,
                                   const LevenbergMarquardtOptions& options, Eigen::VectorXd& dz) {
  double* av = matrix_.valuePtr();
  std::copy(current.hessian.data(), current.hessian.data() + current.hessian.size(), av);
  for (size_t i = 0; i < diagonal_.size(); ++i) av[diagonal_[i]] += lambda * current.hessian[diagonal_[i]] + kDiagonalShift;
  if (factor_valid_ && try_cg_) {
    const ConjugateGradientResult cg = preconditionedConjugateGradient(matrix_, cholesky_, -current.gradient,
                                                                       options.cg_tolerance, options.cg_iterations, dz);
    cg_iterations_ += cg.iterations;
    try_cg_ = cg.converged;
    if (cg.converged) return true;
  }
  if (!cholesky_.analyzed()) cholesky_.analyze(matrix_);
  ++factorizations_;
  factor_valid_ = cholesky_.factorize(matrix_);
  if (!factor_valid_) return false;
  dz = cholesky_.solve(Eigen::VectorXd(-current.gradient));
  return true;
}

LevenbergMarquardtResult LevenbergMarquardt::minimize(LeastSquaresProblem& problem, NormalEquations& current,
                                                      const LevenbergMarquardtOptions& options) {
  options.validate();
  if (current.gradient.size() != matrix_.cols() || current.hessian.size() != matrix_.nonZeros())
    throw std::invalid_argument("the model's sizes do not match the J^T J pattern");
  LevenbergMarquardtResult result;
  NormalEquations trial;
  trial.gradient.resize(current.gradient.size());
  trial.hessian.resize(current.hessian.size());
  double lambda = options.initial_damping;
  int it = 0;
  while (it < options.max_iterations) {
    if (current.value <= options.value_tolerance) {
      result.status = LevenbergMarquardtStatus::ValueBelowTolerance;
      break;
    }
    if (!problem.proceed(current.value)) {
      result.status = LevenbergMarquardtStatus::Stopped;
      break;
    }
    Eigen::VectorXd dz;
    if (!solveStep(current, lambda, options, dz)) {
      lambda *= 10;
      if (lambda > kMaxDamping) {
        result.status = LevenbergMarquardtStatus::NotPositiveDefinite;
        break;
      }
      continue;
    }
    ++it;
    const bool ok = problem.evaluateTrial(dz, trial);
    if (ok && trial.value < current.value) {
      const double decrease = (current.value - trial.value) / current.value;
      std::swap(current, trial);
      lambda = std::max(lambda / 5, kMinDamping);
      try_cg_ = decrease >= 1 - options.pcg_after_ratio;
      if (problem.acceptTrial(decrease)) {
        result.status = LevenbergMarquardtStatus::Solved;
        break;
      }
    } else {
      lambda *= 8;
      try_cg_ = true;  // same J^T J, more damping: the last factor preconditions it well
      if (lambda > kMaxDamping || dz.lpNorm<Eigen::Infinity>() < kMinStep) {
        result.status = LevenbergMarquardtStatus::StepRejected;
        break;
      }
    }
  }
  result.iterations = it;
  result.value = current.value;
  return result;
}

}  // namespace ff
