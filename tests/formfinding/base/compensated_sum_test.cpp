// Compensated sums: results that plain double arithmetic gets wrong come out exact.
#include "formfinding/base/compensated_sum.h"

#include <gtest/gtest.h>

namespace {

TEST(CompensatedSum, KeepsWhatPlainSumsLoseToCancellation) {
  ff::CompensatedSum s;
  s.add(1e16);
  s.add(1.0);
  s.add(-1e16);
  EXPECT_EQ(s.value(), 1.0);  // plain: (1e16 + 1) - 1e16 = 0
  ff::CompensatedSum t;
  for (int k = 0; k < 10; ++k) t.add(0.1);
  t.add(-1.0);
  // The double 0.1 is 0.1 + 5.551115123125783e-18: ten of them less 1 is 5.551115123125783e-17
  // (plain summation gives -1.11e-16).
  EXPECT_NEAR(t.value(), 5.551115123125783e-17, 1e-31);
}

TEST(CompensatedSum, ProductsOfDifferencesKeepTheirRoundingErrors) {
  // a (b - c) - a b + a c: exactly 0, while plain arithmetic leaves eps * |a b|.
  const double a = 170.54545371780375, b = 0.9564287660955366, c = 0.8874348464188121;
  ff::CompensatedSum s;
  s.addProductOfDifference(a, b, c);
  s.addProductOfDifference(-a, b, 0.0);
  s.addProductOfDifference(a, c, 0.0);
  EXPECT_EQ(s.value(), 0.0);
  // 3 (1e-30 - 1) + 3: the difference rounds to -1 and its error 1e-30 is kept.
  ff::CompensatedSum d;
  d.addProductOfDifference(3.0, 1e-30, 1.0);
  d.add(3.0);
  EXPECT_EQ(d.value(), 3 * 1e-30);
}

}  // namespace
