#include "solver/conjugate_gradient.h"

#include <cmath>

namespace ff {

ConjugateGradientResult preconditionedConjugateGradient(const Eigen::SparseMatrix<double>& A,
                                                        const SparseCholesky& preconditioner, const Eigen::VectorXd& b,
                                                        double tolerance, int max_iterations, Eigen::VectorXd& x,
                                                        bool give_up_when_slow) {
  const Preconditioner solve = [&preconditioner](const Eigen::VectorXd& r) { return preconditioner.solve(r); };
  return preconditionedConjugateGradient(A, solve, b, tolerance, max_iterations, x, give_up_when_slow);
}

ConjugateGradientResult preconditionedConjugateGradient(const Eigen::SparseMatrix<double>& A,
                                                        const Preconditioner& preconditioner, const Eigen::VectorXd& b,
                                                        double tolerance, int max_iterations, Eigen::VectorXd& x,
                                                        bool give_up_when_slow) {
  ConjugateGradientResult result;
  const double bn = b.norm();
  x.setZero(b.size());
  if (!(bn > 0)) {
    result.converged = true;
    return result;
  }
  Eigen::VectorXd r = b, z = preconditioner(r), p = z, Ap(b.size());
  double rz = r.dot(z);
  for (int it = 0; it < max_iterations; ++it) {
    Ap.noalias() = A.selfadjointView<Eigen::Lower>() * p;
    const double pAp = p.dot(Ap);
    if (!(pAp > 0)) {
      result.indefinite = true;
      return result;
    }
    const double alpha = rz / pAp;
    x += alpha * p;
    r -= alpha * Ap;
    ++result.iterations;
    const double relative = r.norm() / bn;
    if (relative <= tolerance) {
      result.converged = true;
      return result;
    }
    if (give_up_when_slow && result.iterations >= kSlowCheck) {
      const double rate = std::pow(relative, 1.0 / result.iterations);  // mean reduction per iteration
      if (relative * std::pow(rate, max_iterations - result.iterations) > tolerance) return result;
    }
    z = preconditioner(r);
    const double rz_new = r.dot(z);
    p = z + (rz_new / rz) * p;
    rz = rz_new;
  }
  return result;
}

}  // namespace ff
