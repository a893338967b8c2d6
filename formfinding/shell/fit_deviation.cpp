#include "formfinding/shell/fit_deviation.h"

#include <string>

#include "formfinding/base/error.h"
#include "formfinding/mesh/weighted_triangulation.h"
#include "formfinding/shell/load_map.h"
#include "formfinding/weights/free_chains.h"

namespace ff {

FitDeviation::FitDeviation(const TriMesh& plan, const std::vector<bool>& support, const Eigen::VectorXd& loads,
                           const Eigen::VectorXd& support_height, const Eigen::VectorXd& target,
                           bool free_support_heights, const ChainClosure* closure,
                           const Eigen::VectorXd& reference_weights)
    : support_(support),
      free_support_heights_(free_support_heights),
      loads_(loads),
      support_height_(support_height),
      target_(target) {
  const int nv = static_cast<int>(plan.n_vertices());
  if (support.size() != plan.n_vertices() || loads.size() != nv || support_height.size() != nv || target.size() != nv)
    throw Error("fit: support flags, loads, support heights and target heights need one entry per plan vertex (" +
                std::to_string(nv) + ")");
  const WeightedTriangulation wt(plan);
  edges_ = wt.edges();
  lengths_ = wt.edgeLengths();
  areas_ = vertexAreaShares(plan);
  for (int v = 0; v < nv; ++v) (support[v] ? supports_ : free_).push_back(v);
  if (closure && closure->hasChains()) {
    if (reference_weights.size() != nv)
      throw Error("fit: a plan with free edges needs reference weights, one per plan vertex (" + std::to_string(nv) + ")");
    space_ = closure->space;
    u_ref_ = space_.coordinates(reference_weights);
    J_free_ = wt.dualLengthJacobian() * space_.basis + closure->ghost_jacobian;
    l0_ = wt.dualLengths(space_.weights(u_ref_)) + closure->ghost(u_ref_);
  } else {
    space_ = WeightSpace::allBut(support);  // one column per free vertex, in vertex order: u = w_F
    J_free_ = wt.dualLengthJacobian() * space_.basis;
    l0_ = wt.dualLengths(Eigen::VectorXd::Zero(nv));
  }
  lifter_ = std::make_unique<HeightLifter>(edges_, support_);
}

Eigen::VectorXd FitDeviation::spaceCoordinates(const Eigen::VectorXd& w_free) const {
  return u_ref_.size() ? Eigen::VectorXd(u_ref_ + w_free) : w_free;
}

Eigen::VectorXd FitDeviation::scatter(const Eigen::VectorXd& w_free) const {
  return space_.weights(spaceCoordinates(w_free));
}

Eigen::VectorXd FitDeviation::gather(const Eigen::VectorXd& w) const {
  const Eigen::VectorXd u = space_.coordinates(w);
  return u_ref_.size() ? Eigen::VectorXd(u - u_ref_) : u;
}

Eigen::VectorXd FitDeviation::supportHeightsAtSupports() const {
  Eigen::VectorXd z(numSupports());
  for (int k = 0; k < numSupports(); ++k) z[k] = support_height_[supports_[k]];
  return z;
}

void FitDeviation::setSupportHeights(const Eigen::VectorXd& z_supports) {
  if (!free_support_heights_) throw Error("fit: the support heights are fixed");
  if (z_supports.size() != numSupports())
    throw Error("fit: " + std::to_string(z_supports.size()) + " support heights for " + std::to_string(numSupports()) +
                " supports");
  for (int k = 0; k < numSupports(); ++k) support_height_[supports_[k]] = z_supports[k];
  evaluated_ = false;
}

Eigen::VectorXd FitDeviation::dualLengths(const Eigen::VectorXd& w_free) const { return l0_ + J_free_ * w_free; }

double FitDeviation::evaluate(const Eigen::VectorXd& w_free, double t) {
  if (w_free.size() != numWeights())
    throw Error("fit: " + std::to_string(w_free.size()) + " weights for " + std::to_string(numWeights()) + " unknowns");
  stars_ = dualLengths(w_free).cwiseQuotient(lengths_);
  lifter_->factorize(stars_);
  z_ = lifter_->solve(t * loads_, support_height_);
  evaluated_ = true;
  double f = 0;
  for (int v : free_) f += areas_[v] * (z_[v] - target_[v]) * (z_[v] - target_[v]);
  if (free_support_heights_)
    for (int v : supports_) f += areas_[v] * (z_[v] - target_[v]) * (z_[v] - target_[v]);
  return 0.5 * f;
}

void FitDeviation::gradient(Eigen::VectorXd& g_w, double& g_t, Eigen::VectorXd* g_support) const {
  if (!evaluated_) throw Error("fit: the deviation's gradient needs an evaluation first");
  const int nv = static_cast<int>(support_.size());
  Eigen::VectorXd r = Eigen::VectorXd::Zero(nv);
  for (int v : free_) r[v] = areas_[v] * (z_[v] - target_[v]);
  // lambda = L_FF^{-1} r_F (supports at 0: they add nothing to the right-hand side).
  const Eigen::VectorXd lambda = lifter_->solve(r, Eigen::VectorXd::Zero(nv));
  g_t = 0;
  for (int v : free_) g_t += loads_[v] * lambda[v];
  Eigen::VectorXd edge_term(edges_.rows());
  for (Eigen::Index e = 0; e < edges_.rows(); ++e) {
    const int i = edges_(e, 0), j = edges_(e, 1);
    edge_term[e] = (lambda[i] - lambda[j]) * (z_[i] - z_[j]) / lengths_[e];
  }
  g_w = -(J_free_.transpose() * edge_term);
  if (!g_support) return;
  if (!free_support_heights_) throw Error("fit: the support heights are fixed");
  // df/dz_b = a_b d_b - (L_FB^T lambda)_b, L_ib = -star_ib (lambda is 0 at supports).
  Eigen::VectorXd g = Eigen::VectorXd::Zero(nv);
  for (Eigen::Index e = 0; e < edges_.rows(); ++e) {
    const int i = edges_(e, 0), j = edges_(e, 1);
    if (support_[i]) g[i] += stars_[e] * lambda[j];
    if (support_[j]) g[j] += stars_[e] * lambda[i];
  }
  g_support->resize(numSupports());
  for (int k = 0; k < numSupports(); ++k) {
    const int b = supports_[k];
    (*g_support)[k] = areas_[b] * (z_[b] - target_[b]) + g[b];
  }
}

}  // namespace ff
