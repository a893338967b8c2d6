#pragma once
// The closed-curve entities of an ASCII DXF file, read with dxflib: LWPOLYLINE / POLYLINE with
// their vertices and bulges (DXF group 42: tan(included angle / 4), > 0 counter-clockwise),
// CIRCLE, and a count of the LINE / ARC / SPLINE entities a plan outline cannot use. Coordinates
// are the file's (drawing units); z is dropped.
//
// Debian's dxflib 3.26 has memory bugs on malformed files: element counts it allocates from
// (LWPOLYLINE group 90, SPLINE 72-74, LEADER 76) overflow or make it free an array twice. Two
// guards keep a designer's broken file from killing the program (or the GUI with its unsaved
// work):
//   1. before dxflib sees the file, those counts are read exactly the way dxflib reads them
//      (1023-byte line pieces, its stripping, int truncation) and must lie within +-10^7;
//   2. dxflib itself runs in a child process (formfinding/isolated_call.h) with a 2 GiB
//      address-space margin, which sends the entities back through a pipe; the child crashing,
//      running out of memory or stopping half-way is reported as a malformed file.
//
// Failure behaviour: throws ff::Error naming the file for an unopenable file, a count out of
// range (naming the line), a reader crash, or a reader out of memory. A file that is not a DXF
// at all usually reads as no entities (the caller says what is missing).
#include <string>
#include <vector>

#include "formfinding/plan/outline.h"

namespace ff {

struct DxfPolyline {
  Polygon2 points;
  std::vector<double> bulges;  // one per point: the arc to the next point
  bool closed = false;         // flag 70 bit 1 (a repeated end point is the caller's business)
};

struct DxfCircle {
  Eigen::Vector2d centre;
  double radius = 0;
};

struct DxfShapes {
  std::vector<DxfPolyline> polylines;
  std::vector<DxfCircle> circles;
  int other_entities = 0;  // LINE, ARC, SPLINE
};

DxfShapes readDxfShapes(const std::string& path);

}  // namespace ff
