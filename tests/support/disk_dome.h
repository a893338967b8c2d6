#pragma once
// A small dome problem for the re-equilibration tests: a 48-gon of radius 5 (the dome project's
// outline) meshed by CGAL with the given maximum edge, uniform load 1 per plan area, supported on
// its whole boundary at height 0.
#include "formfinding/shell/shell_problem.h"

namespace fftest {

ff::ShellProblem diskDome(double max_edge, ff::CompressionMethod method = ff::CompressionMethod::Newton);

}  // namespace fftest
