#pragma once
// The weighted circumcentre (dual vertex, de Goes et al. 2014, Eq. 6) of one triangle, in the form
// the packing energies differentiate: relative to the triangle's first corner x_i.
//
// The triangle is (x_i, x_i + a, x_i + b) with N = a x b (twice the area times the unit normal,
// counter-clockwise) and nn = |N|^2 > 0; w_i, w_j, w_k are the corner weights (length^2). The result
// u is the point of the triangle's plane with (u . a) = (|a|^2 + w_i - w_j) / 2 and
// (u . b) = (|b|^2 + w_i - w_k) / 2, i.e. |c - x_p|^2 - w_p is the same for the three corners
// p, c = x_i + u. Zero weights give the circumcentre. A degenerate triangle (nn = 0) gives
// non-finite coordinates; callers test nn first.
//
// Vec is a 3-vector of doubles or of automatic-differentiation scalars (Eigen::AutoDiffScalar);
// every caller computes the same expression in the same order, so equal inputs of one scalar type
// give bitwise equal results.
#include <Eigen/Geometry>

namespace ff {

template <class Vec>
Vec weightedCircumcenterOffset(const Vec& a, const Vec& b, const Vec& N, const typename Vec::Scalar& nn, double wi,
                               double wj, double wk) {
  using T = typename Vec::Scalar;
  const T alpha = (a.squaredNorm() + wi - wj) / 2.0;
  const T gamma = (b.squaredNorm() + wi - wk) / 2.0;
  return (alpha * b.cross(N) + gamma * N.cross(a)) / nn;
}

}  // namespace ff
