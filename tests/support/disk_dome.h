#pragma once
// A small dome problem for the re-equilibration tests: a 48-gon of radius 5 (the dome project's
// outline) meshed by CGAL with the given maximum edge, uniform load 1 per plan area, supported on
// its whole boundary at height 0. lattice_seed false: CGAL's own seeding (plan_mesher.h), which
// leaves the rim vertices cocircular with their neighbours (the fit tests' "cocircular disk").
#include "formfinding/shell/shell_problem.h"

namespace fftest {

ff::ShellProblem diskDome(double max_edge, ff::CompressionMethod method = ff::CompressionMethod::Newton,
                         bool lattice_seed = true);

}  // namespace fftest
