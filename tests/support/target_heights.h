#pragma once
// Target heights over a plan for the fit tests, one per plan vertex (length units of the plan).
#include <Eigen/Core>

#include "formfinding/mesh/mesh.h"

namespace fftest {

// rise * max(0, 1 - r^2 / radius^2), r = distance from the origin in plan.
Eigen::VectorXd paraboloid(const ff::TriMesh& plan, double radius, double rise);
// sqrt(max(0, radius^2 - r^2)).
Eigen::VectorXd hemisphere(const ff::TriMesh& plan, double radius);

}  // namespace fftest
