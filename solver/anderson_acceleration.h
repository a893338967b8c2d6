#pragma once
// Anderson acceleration of a fixed-point iteration x = G(x) (Walker & Ni 2011, "Anderson acceleration
// for fixed-point iterations", type II): from the last m + 1 iterates x_k and residuals
// f_k = G(x_k) - x_k, the next iterate is
//     x_{k+1} = x_k + f_k - (dX + dF) gamma,   gamma = argmin |f_k - dF gamma|_2,
// dX, dF the n x m differences of consecutive iterates and residuals. For a linear contraction with
// a dominant eigenvalue near 1 (e.g. a self-weight loop at a fixed stress scale) it converges in a
// handful of steps where the plain iteration needs dozens; with m = 0 it is the plain iteration.
// The least squares (m x m normal equations, m small) is regularised by 1e-12 x its largest diagonal
// entry, and columns are dropped oldest first once m are kept.
// Sizes: x and G(x) of one size n for the life of the object (another size throws
// std::invalid_argument).
#include <Eigen/Core>
#include <deque>

namespace ff {

class AndersonAcceleration {
 public:
  explicit AndersonAcceleration(int depth = 3) : depth_(depth) {}
  // The next iterate from x_k and g = G(x_k).
  Eigen::VectorXd next(const Eigen::VectorXd& x, const Eigen::VectorXd& g);

 private:
  int depth_;
  Eigen::VectorXd x_prev_, f_prev_;
  std::deque<Eigen::VectorXd> dx_, df_;
};

}  // namespace ff
