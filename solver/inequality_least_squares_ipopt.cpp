#include "solver/inequality_least_squares_ipopt.h"

#include <limits>

namespace ff {

namespace {

// 1/2 |M x - c|^2 with its constant Hessian M^T M (lower triangle).
class LeastSquares : public IpoptObjective {
 public:
  LeastSquares(const Eigen::SparseMatrix<double>& M, const Eigen::VectorXd& c) : M_(M), c_(c) {
    H_ = Eigen::SparseMatrix<double>(M_.transpose() * M_).triangularView<Eigen::Lower>();
  }
  double value(const Eigen::VectorXd& x) override { return 0.5 * (M_ * x - c_).squaredNorm(); }
  void gradient(const Eigen::VectorXd& x, Eigen::VectorXd& g) override { g = M_.transpose() * (M_ * x - c_); }
  void hessian(const Eigen::VectorXd&, Eigen::SparseMatrix<double>& H) override { H = H_; }

 private:
  const Eigen::SparseMatrix<double>& M_;
  const Eigen::VectorXd& c_;
  Eigen::SparseMatrix<double> H_;
};

}  // namespace

IpoptResult solveInequalityLeastSquaresByIpopt(const Eigen::SparseMatrix<double>& M, const Eigen::VectorXd& c,
                                               const Eigen::SparseMatrix<double>& K, const Eigen::VectorXd& b,
                                               const Eigen::VectorXd& x0, const IpoptOptions& options) {
  LeastSquares f(M, c);
  LinearConstraints lc;
  lc.A = K;
  lc.lower = b;
  lc.upper = Eigen::VectorXd::Constant(b.size(), std::numeric_limits<double>::infinity());
  const Eigen::Index n = x0.size();
  const Eigen::VectorXd xl = Eigen::VectorXd::Constant(n, -std::numeric_limits<double>::infinity());
  const Eigen::VectorXd xu = Eigen::VectorXd::Constant(n, std::numeric_limits<double>::infinity());
  return solveWithIpopt(f, lc, x0, xl, xu, options);
}

}  // namespace ff
