#include "solver/anderson_acceleration.h"

#include <Eigen/Dense>

#include <stdexcept>
#include <string>

namespace ff {

Eigen::VectorXd AndersonAcceleration::next(const Eigen::VectorXd& x, const Eigen::VectorXd& g) {
  if (x.size() != g.size() || (x_prev_.size() && x.size() != x_prev_.size()))
    throw std::invalid_argument("Anderson acceleration: an iterate of size " + std::to_string(x.size()) + " and its image of size " +
                std::to_string(g.size()) + " after size " + std::to_string(x_prev_.size()));
  const Eigen::VectorXd f = g - x;
  if (x_prev_.size() && depth_ > 0) {
    dx_.push_back(x - x_prev_);
    df_.push_back(f - f_prev_);
    if (static_cast<int>(dx_.size()) > depth_) {
      dx_.pop_front();
      df_.pop_front();
    }
  }
  x_prev_ = x;
  f_prev_ = f;
  const int m = static_cast<int>(df_.size());
  if (m == 0) return g;
  Eigen::MatrixXd N(m, m);
  Eigen::VectorXd r(m);
  for (int i = 0; i < m; ++i) {
    r[i] = df_[static_cast<size_t>(i)].dot(f);
    for (int j = 0; j <= i; ++j) N(i, j) = N(j, i) = df_[static_cast<size_t>(i)].dot(df_[static_cast<size_t>(j)]);
  }
  N.diagonal().array() += 1e-12 * N.diagonal().maxCoeff();
  const Eigen::VectorXd gamma = N.ldlt().solve(r);
  if (!gamma.allFinite()) return g;
  Eigen::VectorXd next = g;
  for (int i = 0; i < m; ++i) next -= gamma[i] * (dx_[static_cast<size_t>(i)] + df_[static_cast<size_t>(i)]);
  return next;
}

}  // namespace ff
