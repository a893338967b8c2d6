#include "formfinding/packing/normal_equations_assembly.h"

#include <algorithm>

namespace ff {

NormalEquationsAssembly::NormalEquationsAssembly(int n, int blocks, const BlockUnknowns& unknownsOf) {
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(static_cast<size_t>(blocks) * 45 + n);
  int idx[ResidualBlock::kMaxUnknowns];
  for (int e = 0; e < blocks; ++e) {
    const int nl = unknownsOf(e, idx);
    for (int a = 0; a < nl; ++a)
      for (int b = 0; b < nl; ++b)
        if (idx[a] >= idx[b]) trip.emplace_back(idx[a], idx[b], 1.0);
  }
  for (int i = 0; i < n; ++i) trip.emplace_back(i, i, 1.0);
  pattern_.resize(n, n);
  pattern_.setFromTriplets(trip.begin(), trip.end());
  pattern_.makeCompressed();
  std::vector<Eigen::Triplet<double>>().swap(trip);
  const int* outer_ptr = pattern_.outerIndexPtr();
  const int* inner_ptr = pattern_.innerIndexPtr();
  auto slotOf = [&](int row, int col) {
    const int* p = std::lower_bound(inner_ptr + outer_ptr[col], inner_ptr + outer_ptr[col + 1], row);
    return static_cast<int>(p - inner_ptr);
  };
  slot_begin_.assign(blocks + 1, 0);
  for (int e = 0; e < blocks; ++e) {
    const int nl = unknownsOf(e, idx);
    slot_begin_[e + 1] = slot_begin_[e] + nl * (nl + 1) / 2;
  }
  slots_.resize(slot_begin_[blocks]);
  for (int e = 0; e < blocks; ++e) {
    const int nl = unknownsOf(e, idx);
    int s = slot_begin_[e];
    for (int a = 0; a < nl; ++a)
      for (int b = 0; b < nl; ++b)
        if (idx[a] >= idx[b]) slots_[s++] = slotOf(idx[a], idx[b]);
  }
}

void NormalEquationsAssembly::add(int e, const ResidualBlock& block, Eigen::VectorXd& g, Eigen::VectorXd& hv) const {
  const int* sl = slots_.data() + slot_begin_[e];
  const int rows = block.rows;
  const auto& Jl = block.J;
  const auto& r = block.r;
  const int* idx = block.idx;
  for (int a = 0; a < block.unknowns; ++a) {
    g[idx[a]] += Jl.col(a).head(rows).dot(r.head(rows));
    for (int b = 0; b < block.unknowns; ++b)
      if (idx[a] >= idx[b]) hv[*sl++] += Jl.col(a).head(rows).dot(Jl.col(b).head(rows));
  }
}

}  // namespace ff
