#pragma once
// What every fit test expects of a fitted shell (shell_fit.h): exact equilibrium (residual <= 1e-12
// of the largest load), no tension edge, and converged.
#include "formfinding/shell/shell_fit.h"

namespace fftest {

void expectExactCompression(const ff::FitResult& r);

}  // namespace fftest
