// outlineToMesh: the outline an outline plan is meshed on, shared by project.h and
// `formfind mesh-plan --sag`: the supports resolved on the outline, then its free runs arched.
#include <gtest/gtest.h>

#include "formfinding/base/error.h"
#include "formfinding/io/outline_supports.h"

namespace {

ff::Outline square() {
  ff::Outline o;
  o.outer = {{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  return o;
}

ff::SupportSpec corners() {
  ff::SupportSpec s;
  s.boundary = ff::BoundarySupports::None;
  s.corners = true;
  return s;
}

TEST(OutlineToMesh, WithoutASagItIsTheResolvedOutline) {
  const ff::OutlineToMesh m = ff::outlineToMesh(square(), corners(), std::nullopt, 0.5);
  const ff::OutlineSupports direct = ff::outlineSupports(square(), corners());
  EXPECT_EQ(m.arched.runs, 0);
  EXPECT_EQ(m.arched.outline.outer, direct.outline.outer);
  EXPECT_EQ(m.arched.supported.points, direct.parts.points);
  EXPECT_EQ(m.arched.supported.segments, direct.parts.segments);
  EXPECT_EQ(m.supports.parts.points, direct.parts.points);
}

TEST(OutlineToMesh, ASagArchesTheRunsBetweenTheCornersWithPointsEveryHalfMaxEdge) {
  const ff::OutlineToMesh m = ff::outlineToMesh(square(), corners(), 0.1, 0.5);
  const ff::ArchedOutline direct = ff::archOutline(m.supports.outline, m.supports.parts, 0.1, 0.25);
  EXPECT_EQ(m.arched.runs, 4);
  EXPECT_EQ(m.arched.outline.outer, direct.outline.outer);
  EXPECT_EQ(m.arched.supported.points, direct.supported.points);
  EXPECT_GT(m.arched.outline.outer.size(), 4u * 40u);  // each 10 m side: an arc sampled every <= 0.25
  EXPECT_NEAR(ff::outlineArea(m.arched.outline), 100 - 4 * 6.75, 0.2);  // four circular segments, ~2/3 c s each
}

TEST(OutlineToMesh, RefusesASagOutOfRange) {
  EXPECT_THROW(ff::outlineToMesh(square(), corners(), 0.5, 0.5), ff::Error);
  EXPECT_THROW(ff::outlineToMesh(square(), corners(), 0.0, 0.5), ff::Error);
}

}  // namespace
