#pragma once
// The verdict of a packing run (sphere_packing.h): its status and its one-line message, from how
// the outer iterations ended and the figures of the final mesh.
//   TimeLimit    options.max_seconds was reached (checked first);
//   Cancelled    the progress callback returned false;
//   Folded       faces folded against the reference, or a sliver (min angle < sliver_angle_deg);
//   Packed       the stopping test was met (converged = true only here);
//   NotConverged iteration limit or stall; the message says why it may be so (pinned vertices,
//                a genus > 0 surface) or quotes the last inner solve's reason.
#include <string>

#include "formfinding/packing/incircle_energy.h"
#include "formfinding/packing/sphere_packing.h"

namespace ff {

// How the outer iterations ended.
struct PackingStop {
  bool reached = false;    // the stopping test (tangency / energy settled) was met
  bool cancelled = false;
  bool timed_out = false;
  std::string inner_note;  // the last inner solve's reason for stopping
};

struct PackingVerdict {
  PackingStatus status = PackingStatus::NotConverged;
  bool converged = false;
  std::string message;
};

// result: the final figures (iterations, tangency_max, min_angle_deg, folded_faces are read).
// pinned: vertices that could not move; genus: largestClosedGenus of the mesh.
PackingVerdict packingVerdict(const PackingStop& stop, const PackingResult& result, const PackingOptions& options,
                              int pinned, int genus);

// Largest genus over the closed connected components (0 when every component is open or a sphere).
int largestClosedGenus(const MeshTopology& topology);

}  // namespace ff
