// The verdict of a packing (packing_verdict.h): each status from how the iterations ended and the
// final figures, the hints in the messages, and packMesh reporting what the verdict says.
#include "formfinding/packing/packing_verdict.h"

#include <gtest/gtest.h>

#include <string>

#include "tests/formfinding/packing/packing_meshes.h"

namespace {

using ff::PackingStatus;

ff::PackingResult figures(double tangency_max, double min_angle_deg, int folded_faces) {
  ff::PackingResult r;
  r.iterations = 7;
  r.tangency_max = tangency_max;
  r.min_angle_deg = min_angle_deg;
  r.folded_faces = folded_faces;
  return r;
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(PackingVerdict, EachWayOfEndingHasItsStatus) {
  const ff::PackingOptions o;
  ff::PackingStop reached;
  reached.reached = true;
  ff::PackingVerdict v = ff::packingVerdict(reached, figures(1e-9, 30, 0), o, 0, 0);
  EXPECT_EQ(v.status, PackingStatus::Packed);
  EXPECT_TRUE(v.converged);
  EXPECT_TRUE(has(v.message, "incircle packing reached: tangency_max 1e-09 after 7 outer iterations")) << v.message;

  ff::PackingStop timed_out = reached;
  timed_out.timed_out = true;
  ff::PackingOptions limited;
  limited.max_seconds = 2.5;
  v = ff::packingVerdict(timed_out, figures(1e-9, 30, 0), limited, 0, 0);
  EXPECT_EQ(v.status, PackingStatus::TimeLimit);
  EXPECT_FALSE(v.converged);
  EXPECT_TRUE(has(v.message, "time limit of 2.5 s")) << v.message;

  ff::PackingStop cancelled;
  cancelled.cancelled = true;
  v = ff::packingVerdict(cancelled, figures(1e-9, 30, 0), o, 0, 0);
  EXPECT_EQ(v.status, PackingStatus::Cancelled);
  EXPECT_FALSE(v.converged);

  v = ff::packingVerdict(reached, figures(1e-9, 30, 2), o, 0, 0);  // folded faces
  EXPECT_EQ(v.status, PackingStatus::Folded);
  EXPECT_FALSE(v.converged);
  EXPECT_TRUE(has(v.message, "failed: 2 folded faces")) << v.message;
  v = ff::packingVerdict(reached, figures(1e-9, 0.5, 0), o, 0, 0);  // a sliver below the 1 degree default
  EXPECT_EQ(v.status, PackingStatus::Folded);
  EXPECT_TRUE(has(v.message, "minimum angle 0.5 deg")) << v.message;

  ff::PackingStop stalled;
  stalled.inner_note = "Gauss-Newton iteration limit";
  v = ff::packingVerdict(stalled, figures(0.02, 30, 0), o, 0, 0);
  EXPECT_EQ(v.status, PackingStatus::NotConverged);
  EXPECT_FALSE(v.converged);
  EXPECT_TRUE(has(v.message, "tangency_max 0.02 > tolerance 1e-08 after 7 outer iterations (Gauss-Newton iteration limit)"))
      << v.message;
}

TEST(PackingVerdict, MessagesSayWhyAPackingMayNotExist) {
  const ff::PackingOptions o;
  ff::PackingStop stalled;
  EXPECT_TRUE(has(ff::packingVerdict(stalled, figures(0.1, 30, 0), o, 12, 0).message, "with 12 fixed vertices"));
  EXPECT_TRUE(has(ff::packingVerdict(stalled, figures(0.1, 30, 0), o, 0, 1).message, "genus-1 surface"));
  ff::PackingStop reached;
  reached.reached = true;
  EXPECT_TRUE(has(ff::packingVerdict(reached, figures(0.1, 30, 3), o, 0, 2).message, "a genus-2 surface: one may not exist"));
  ff::PackingOptions current;
  current.weighting = ff::TriangleWeighting::CurrentArea;
  EXPECT_TRUE(has(ff::packingVerdict(reached, figures(0.1, 30, 3), current, 0, 0).message, "try --weighting fixed"));
  ff::PackingOptions well;
  well.center = ff::TriangleCenter::Barycenter;
  EXPECT_TRUE(has(ff::packingVerdict(stalled, figures(0.1, 30, 0), well, 5, 1).message, "energy still changing"));
  EXPECT_TRUE(has(ff::packingVerdict(reached, figures(0.1, 30, 0), well, 0, 0).message, "well-centring reached"));
}

TEST(PackingVerdict, LargestClosedGenus) {
  EXPECT_EQ(ff::largestClosedGenus(ff::MeshTopology::fromMesh(fftest::torus(8, 5))), 1);
  EXPECT_EQ(ff::largestClosedGenus(ff::MeshTopology::fromMesh(fftest::icosphere(1))), 0);
  EXPECT_EQ(ff::largestClosedGenus(ff::MeshTopology::fromMesh(fftest::sphericalCap(3))), 0);
}

TEST(PackingVerdict, PackMeshReportsTheVerdict) {
  const ff::PackingResult packed = ff::packMesh(fftest::sphericalCap(4, 0.9), fftest::sphericalCap(12, 0.9));
  EXPECT_EQ(packed.status, PackingStatus::Packed) << packed.message;
  EXPECT_TRUE(packed.converged);
  ff::PackingOptions one;
  one.max_outer_iterations = 1;
  one.max_inner_iterations = 1;
  const ff::PackingResult short_run =
      ff::packMesh(fftest::slideOnUnitSphere(fftest::sphericalCap(4, 0.9), 0.3, 2), fftest::sphericalCap(12, 0.9), one);
  EXPECT_EQ(short_run.status, PackingStatus::NotConverged) << short_run.message;
  EXPECT_FALSE(short_run.converged);
  int calls = 0;
  const ff::PackingResult cancelled = ff::packMesh(fftest::slideOnUnitSphere(fftest::sphericalCap(4, 0.9), 0.3, 2),
                                                   fftest::sphericalCap(12, 0.9), {}, [&](const ff::PackingIterate&) {
                                                     return ++calls < 2;
                                                   });
  EXPECT_EQ(cancelled.status, PackingStatus::Cancelled) << cancelled.message;
  EXPECT_TRUE(cancelled.cancelled);
  EXPECT_STREQ(ff::toString(PackingStatus::Folded), "folded");
}

}  // namespace
