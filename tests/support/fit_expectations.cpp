#include "support/fit_expectations.h"

#include <gtest/gtest.h>

namespace fftest {

void expectExactCompression(const ff::FitResult& r) {
  EXPECT_LE(r.shell.equilibrium_residual, 1e-12);
  EXPECT_EQ(r.shell.tension_edges, 0);
  EXPECT_TRUE(r.converged) << r.message;
}

}  // namespace fftest
