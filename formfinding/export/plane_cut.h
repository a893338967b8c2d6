#pragma once
// Cutting a closed polyhedron by a horizontal plane z = height, keeping the part above it and
// closing the cut with faces in the plane (the bearing face of a springer block at its support).
//
// The polyhedron is a list of planar faces, each a loop of point ids (>= 3, outward by the
// right-hand rule) into a shared point pool; every edge is used by two faces in opposite
// directions. Points within `on_plane` of the plane count as on it and are moved onto it (z =
// height), so that the cut is exactly planar and no edge of the cut is shorter than on_plane; where
// an edge crosses the plane a new point is appended to the pool with z = height exactly. The new
// point of an edge is made once per (edge, height) for the lifetime of the PlaneCutter, so two
// polyhedra that share an edge (neighbouring blocks) get the same point there.
#include <cstdint>
#include <map>
#include <tuple>
#include <vector>

#include <Eigen/Core>

namespace ff {

struct CutFace {
  std::vector<int> loop;  // point ids, outward
  int source = -1;        // index of the face it is a part of, or -1 for a face in the plane
};

class PlaneCutter {
 public:
  PlaneCutter(std::vector<Eigen::Vector3d>& points, double on_plane) : points_(points), on_plane_(on_plane) {}

  // The part of `faces` with z >= height: the parts of the faces above the plane, then the faces
  // that close it in the plane (outward normal -z; one per closed loop of the cut). A polyhedron
  // entirely above gives its faces back; one entirely below gives nothing.
  // Throws ff::Error when the faces are not closed (an edge without its opposite) or the cut has a
  // hole (a loop inside another), which one planar face cannot carry.
  std::vector<CutFace> keepAbove(const std::vector<std::vector<int>>& faces, double height);

 private:
  int crossing(int a, int b, double height);
  int side(int p, double height) const;
  std::vector<Eigen::Vector3d>& points_;
  double on_plane_;
  std::map<std::tuple<int, int, double>, int> crossings_;
};

}  // namespace ff
