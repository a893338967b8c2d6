#pragma once
// Compensated (double-double) accumulation: a sum of products and differences carried with about
// twice the precision of a double (error-free transformations: Knuth's TwoSum for the sums and
// differences, one fused multiply-add for each product's rounding error). The value comes back
// rounded once, so a residual such as rho_i - sum_j q_ij (z_i - z_j), whose terms are far larger
// than the result (members carrying 100x the load), is accurate to a few ulps of the result itself
// instead of to eps times its largest term. Finite inputs only; no overflow handling.
#include <cmath>

namespace ff {

class CompensatedSum {
 public:
  // Adds x.
  void add(double x) { addTwo(x, 0); }
  // Adds a * (b - c) with the rounding errors of the difference and of the product kept.
  void addProductOfDifference(double a, double b, double c) {
    const double d = b - c;
    const double d_lo = twoSumError(b, -c, d);  // b - c == d + d_lo exactly
    const double p = a * d;
    const double p_err = std::fma(a, d, -p);
    addTwo(p, p_err + a * d_lo);
  }
  double value() const { return hi_ + lo_; }

 private:
  // The rounding error of s = a + b (Knuth's TwoSum): a + b == s + error exactly.
  static double twoSumError(double a, double b, double s) {
    const double bv = s - a;
    const double av = s - bv;
    return (a - av) + (b - bv);
  }
  void addTwo(double x, double x_lo) {
    const double s = hi_ + x;
    lo_ += twoSumError(hi_, x, s) + x_lo;
    hi_ = s;
  }
  double hi_ = 0, lo_ = 0;
};

}  // namespace ff
