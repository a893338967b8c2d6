// Levenberg-Marquardt on closed-form least-squares problems: a linear least squares (consistent and
// inconsistent), the Rosenbrock function as residuals, a point retracted onto a circle, and the
// statuses of the ways it can stop.
#include "solver/levenberg_marquardt.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include <Eigen/Dense>

namespace {

// The lower triangle of a dense n x n pattern, and the values of a dense symmetric matrix in it.
Eigen::SparseMatrix<double> denseLowerPattern(int n) {
  std::vector<Eigen::Triplet<double>> t;
  for (int j = 0; j < n; ++j)
    for (int i = j; i < n; ++i) t.emplace_back(i, j, 1.0);
  Eigen::SparseMatrix<double> P(n, n);
  P.setFromTriplets(t.begin(), t.end());
  P.makeCompressed();
  return P;
}

Eigen::VectorXd valuesInPattern(const Eigen::SparseMatrix<double>& P, const Eigen::MatrixXd& M) {
  Eigen::VectorXd v(P.nonZeros());
  for (int j = 0, k = 0; j < P.outerSize(); ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(P, j); it; ++it) v[k++] = M(it.row(), it.col());
  return v;
}

// Residuals r(z) with a dense Jacobian, z in R^n, trial = z + dz.
class DenseProblem : public ff::LeastSquaresProblem {
 public:
  explicit DenseProblem(Eigen::VectorXd z) : z_(std::move(z)), pattern_(denseLowerPattern(static_cast<int>(z_.size()))) {}
  virtual void residual(const Eigen::VectorXd& z, Eigen::VectorXd& r, Eigen::MatrixXd& J) const = 0;

  const Eigen::SparseMatrix<double>& pattern() const { return pattern_; }
  const Eigen::VectorXd& point() const { return z_; }
  void model(const Eigen::VectorXd& z, ff::NormalEquations& out) const {
    Eigen::VectorXd r;
    Eigen::MatrixXd J;
    residual(z, r, J);
    out.value = r.squaredNorm();
    out.gradient = J.transpose() * r;
    out.hessian = valuesInPattern(pattern_, J.transpose() * J);
  }
  bool evaluateTrial(const Eigen::VectorXd& dz, ff::NormalEquations& trial) override {
    trial_ = z_ + dz;
    model(trial_, trial);
    trial_gradient_ = trial.gradient.norm();
    return true;
  }
  bool acceptTrial(double) override {
    z_ = trial_;
    return trial_gradient_ <= stationary_gradient;
  }
  double stationary_gradient = 0;  // solved when |J^T r| <= this after a step

 private:
  Eigen::VectorXd z_, trial_;
  double trial_gradient_ = 0;
  Eigen::SparseMatrix<double> pattern_;
};

class LinearLeastSquares : public DenseProblem {
 public:
  LinearLeastSquares(Eigen::MatrixXd M, Eigen::VectorXd y)
      : DenseProblem(Eigen::VectorXd::Zero(M.cols())), M_(std::move(M)), y_(std::move(y)) {}
  void residual(const Eigen::VectorXd& z, Eigen::VectorXd& r, Eigen::MatrixXd& J) const override {
    r = M_ * z - y_;
    J = M_;
  }

 private:
  Eigen::MatrixXd M_;
  Eigen::VectorXd y_;
};

// r = (10 (z1 - z0^2), 1 - z0): F = Rosenbrock's function, minimum 0 at (1, 1).
class Rosenbrock : public DenseProblem {
 public:
  Rosenbrock() : DenseProblem(Eigen::Vector2d(-1.2, 1.0)) {}
  void residual(const Eigen::VectorXd& z, Eigen::VectorXd& r, Eigen::MatrixXd& J) const override {
    r = Eigen::Vector2d(10 * (z[1] - z[0] * z[0]), 1 - z[0]);
    J.resize(2, 2);
    J << -20 * z[0], 10, -1, 0;
  }
};

Eigen::MatrixXd design() {
  Eigen::MatrixXd M(7, 3);
  for (int i = 0; i < 7; ++i) M.row(i) << 1, i, std::sin(i + 0.3);
  return M;
}

// A dense problem with its solver and the model at its start point; run(options) minimises.
template <class Problem>
struct Solve {
  explicit Solve(Problem& p) : problem(p), lm(p.pattern()) { p.model(p.point(), current); }
  ff::LevenbergMarquardtResult run(const ff::LevenbergMarquardtOptions& o) { return lm.minimize(problem, current, o); }
  Problem& problem;
  ff::LevenbergMarquardt lm;
  ff::NormalEquations current;
};

TEST(LevenbergMarquardt, ConsistentLinearLeastSquaresReachesZero) {
  const Eigen::Vector3d z_star(0.5, -2.0, 3.0);
  LinearLeastSquares p(design(), design() * z_star);
  Solve<LinearLeastSquares> s(p);
  ff::LevenbergMarquardtOptions o;
  o.value_tolerance = 1e-24;
  const ff::LevenbergMarquardtResult r = s.run(o);
  EXPECT_EQ(r.status, ff::LevenbergMarquardtStatus::ValueBelowTolerance) << ff::toString(r.status);
  EXPECT_LE(r.iterations, 4);
  EXPECT_LE(r.value, 1e-24);
  EXPECT_LT((p.point() - z_star).lpNorm<Eigen::Infinity>(), 1e-10);
  EXPECT_EQ(s.current.value, r.value);
  EXPECT_GE(s.lm.factorizations(), 1);
}

TEST(LevenbergMarquardt, InconsistentLinearLeastSquaresFindsTheNormalEquationsSolution) {
  const Eigen::MatrixXd M = design();
  Eigen::VectorXd y(7);
  y << 1, -1, 2, 0.5, 3, -2, 1;
  LinearLeastSquares p(M, y);
  p.stationary_gradient = 1e-10;
  const ff::LevenbergMarquardtResult r = Solve<LinearLeastSquares>(p).run({});
  EXPECT_EQ(r.status, ff::LevenbergMarquardtStatus::Solved) << ff::toString(r.status);
  const Eigen::VectorXd z_ls = M.colPivHouseholderQr().solve(y);
  EXPECT_LT((p.point() - z_ls).lpNorm<Eigen::Infinity>(), 1e-8);
  EXPECT_NEAR(r.value, (M * z_ls - y).squaredNorm(), 1e-10);
}

TEST(LevenbergMarquardt, RosenbrockResidualsConvergeToTheMinimum) {
  Rosenbrock p;
  Solve<Rosenbrock> s(p);
  ff::LevenbergMarquardtOptions o;
  o.value_tolerance = 1e-20;
  const ff::LevenbergMarquardtResult r = s.run(o);
  EXPECT_EQ(r.status, ff::LevenbergMarquardtStatus::ValueBelowTolerance) << ff::toString(r.status);
  EXPECT_LT(r.iterations, 100);
  EXPECT_LT((p.point() - Eigen::Vector2d(1, 1)).lpNorm<Eigen::Infinity>(), 1e-8);
  // A second run on the same object (symbolic analysis and factor kept) from where it stopped.
  const int factorizations = s.lm.factorizations();
  const ff::LevenbergMarquardtResult again = s.run(o);
  EXPECT_EQ(again.status, ff::LevenbergMarquardtStatus::ValueBelowTolerance);
  EXPECT_EQ(again.iterations, 0);
  EXPECT_EQ(s.lm.factorizations(), factorizations);
}

// A point on the unit circle moved by a tangential step and normalised (the retraction), pulled
// towards the target point q on the circle: r = p - q, J = the unit tangent (2 x 1).
class CircleProblem : public ff::LeastSquaresProblem {
 public:
  CircleProblem(double start_angle, double target_angle)
      : p_(std::cos(start_angle), std::sin(start_angle)), q_(std::cos(target_angle), std::sin(target_angle)) {}
  static Eigen::Vector2d tangent(const Eigen::Vector2d& p) { return {-p.y(), p.x()}; }
  void model(const Eigen::Vector2d& p, ff::NormalEquations& out) const {
    const Eigen::Vector2d r = p - q_;
    out.value = r.squaredNorm();
    out.gradient = Eigen::VectorXd::Constant(1, tangent(p).dot(r));
    out.hessian = Eigen::VectorXd::Constant(1, 1.0);
  }
  bool evaluateTrial(const Eigen::VectorXd& dz, ff::NormalEquations& trial) override {
    trial_ = (p_ + dz[0] * tangent(p_)).normalized();
    model(trial_, trial);
    return true;
  }
  bool acceptTrial(double) override {
    p_ = trial_;
    return false;
  }
  Eigen::Vector2d p_, q_, trial_;
};

TEST(LevenbergMarquardt, RetractedStepsStayOnTheCircleAndReachTheTarget) {
  CircleProblem p(0.0, 2.0);
  Eigen::SparseMatrix<double> pattern = denseLowerPattern(1);
  ff::LevenbergMarquardt lm(pattern);
  ff::NormalEquations current;
  p.model(p.p_, current);
  ff::LevenbergMarquardtOptions o;
  o.value_tolerance = 1e-24;
  const ff::LevenbergMarquardtResult r = lm.minimize(p, current, o);
  EXPECT_EQ(r.status, ff::LevenbergMarquardtStatus::ValueBelowTolerance) << ff::toString(r.status);
  EXPECT_NEAR(p.p_.norm(), 1.0, 1e-15);
  EXPECT_LT((p.p_ - p.q_).norm(), 1e-12);
}

// Stops: every trial rejected, the caller stops, the iteration limit, no positive definite matrix.
class Rejecting : public Rosenbrock {
 public:
  bool evaluateTrial(const Eigen::VectorXd&, ff::NormalEquations&) override { return false; }
};
class Stopping : public Rosenbrock {
 public:
  bool proceed(double) override { return false; }
};

TEST(LevenbergMarquardt, EveryWayOfStoppingIsAStatus) {
  ff::LevenbergMarquardtOptions o;
  Rejecting rejecting;
  ff::LevenbergMarquardtResult r = Solve<Rejecting>(rejecting).run(o);
  EXPECT_EQ(r.status, ff::LevenbergMarquardtStatus::StepRejected);
  EXPECT_GT(r.iterations, 5);
  EXPECT_NEAR(r.value, 24.2, 1e-12);  // F at the start, (-1.2, 1), unchanged
  EXPECT_EQ(rejecting.point(), Eigen::Vector2d(-1.2, 1.0));

  Stopping stopping;
  r = Solve<Stopping>(stopping).run(o);
  EXPECT_EQ(r.status, ff::LevenbergMarquardtStatus::Stopped);
  EXPECT_EQ(r.iterations, 0);

  Rosenbrock limited;
  ff::LevenbergMarquardtOptions two = o;
  two.max_iterations = 2;
  r = Solve<Rosenbrock>(limited).run(two);
  EXPECT_EQ(r.status, ff::LevenbergMarquardtStatus::MaxIterations);
  EXPECT_EQ(r.iterations, 2);

  Rosenbrock indefinite;
  Solve<Rosenbrock> s(indefinite);
  s.current.hessian.setConstant(-1.0);  // a J^T J that no damping makes positive definite
  r = s.run(o);
  EXPECT_EQ(r.status, ff::LevenbergMarquardtStatus::NotPositiveDefinite);
  EXPECT_EQ(r.iterations, 0);
}

TEST(LevenbergMarquardt, RejectsBadPatternsAndOptions) {
  Eigen::SparseMatrix<double> no_diagonal(2, 2);
  no_diagonal.insert(1, 0) = 1;
  no_diagonal.insert(0, 0) = 1;
  no_diagonal.makeCompressed();
  EXPECT_THROW(ff::LevenbergMarquardt{no_diagonal}, std::invalid_argument);
  Eigen::SparseMatrix<double> upper = denseLowerPattern(2);
  upper = Eigen::SparseMatrix<double>(upper.transpose());
  upper.makeCompressed();
  EXPECT_THROW(ff::LevenbergMarquardt{upper}, std::invalid_argument);
  ff::LevenbergMarquardtOptions o;
  o.max_iterations = 0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = {};
  o.initial_damping = 0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  Rosenbrock p;
  ff::LevenbergMarquardt lm(p.pattern());
  ff::NormalEquations wrong;
  wrong.gradient = Eigen::VectorXd::Zero(3);
  wrong.hessian = Eigen::VectorXd::Zero(3);
  EXPECT_THROW(lm.minimize(p, wrong, {}), std::invalid_argument);
}

}  // namespace
