#pragma once
// The shared fixture of test meshes, generated in code (no files). All faces are counter-clockwise:
// planar meshes have normals +z, closed meshes outward normals. Built with ff::buildMesh, so the
// meshes are valid oriented 2-manifolds (ff::validateTriangles passes on each).
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "formfinding/mesh/mesh.h"

namespace fftest {

// Planar unit disk (z = 0): a centre vertex and `rings` concentric rings of 6r vertices at radius
// r / rings, the last on the unit circle. Made exactly Delaunay by edge flips, so every interior
// cotan weight is >= 0 (up to round-off). 1 + 3 rings (rings + 1) vertices. rings >= 1.
ff::TriMesh delaunayDisk(int rings = 8);

// Planar square [-1,1]^2 with a square hole (-0.25,0.25)^2 in the middle (two boundary loops),
// triangulated on a 0.25 grid with interior vertices displaced deterministically and diagonals in
// both directions, so that it has obtuse, non-Delaunay triangles: at least one interior edge has
// a negative cotan weight (negative w = 0 dual length). Boundary vertices lie on the two squares.
ff::TriMesh obtuseWithHole();

// Icosphere of radius 1 centred at the origin: the icosahedron subdivided `subdivisions` times
// (midpoints projected to the sphere). 10 * 4^s + 2 vertices, 20 * 4^s faces.
ff::TriMesh closedSphere(int subdivisions = 2);

// Open 3D surface: the cap of the unit sphere with polar angle <= 60 degrees (z from 0.5 to 1),
// the delaunayDisk(6) connectivity mapped onto it (boundary circle of radius sin 60 at z = 0.5).
ff::TriMesh openCap();

// Torus with major radius 1 and minor radius 0.4: n segments around the axis, m around the
// tube, each quad split into two triangles. n * m vertices. n, m >= 3.
ff::TriMesh torus(int n = 12, int m = 8);

// A named fixture mesh.
using FixtureMesh = std::pair<std::string, ff::TriMesh>;

// {"delaunay_disk", delaunayDisk()}, {"obtuse_with_hole", obtuseWithHole()},
// {"closed_sphere", closedSphere()}, {"open_cap", openCap()}.
std::vector<FixtureMesh> fixtureMeshes();

// For suites over the fixtures: a TestWithParam<FixtureMesh> instantiated as
//   INSTANTIATE_TEST_SUITE_P(Fixtures, Suite, ::testing::ValuesIn(fftest::fixtureMeshes()), fftest::fixtureName);
// names each test after its mesh (Fixtures/Suite.Test/closed_sphere).
std::string fixtureName(const ::testing::TestParamInfo<FixtureMesh>& info);

}  // namespace fftest

namespace ff {

// How GoogleTest prints a mesh parameter: its size, not its bytes.
void PrintTo(const TriMesh& mesh, std::ostream* os);

}  // namespace ff
