#pragma once
// Keeping the vertices of a mesh on a reference surface while an optimiser moves them (the
// packing's shape retention, sphere_packing.h). Each vertex is
//   Surface: free on the reference, 2 tangential coordinates;
//   Curve:   sliding on the reference's boundary curves, 1 coordinate;
//   Fixed:   pinned, 0 coordinates.
// A step u of tangential coordinates (dimensionless) moves vertex v by h (u_a t1_v + u_b t2_v) in
// its tangent frame, h a length (the packing passes its mean edge length). The frame of a Surface
// vertex is an orthonormal basis (t1, t2) of the plane of its closest reference face (normal n =
// that face's unit normal, t2 = n x t1); a Curve vertex has t1 = the unit direction of its closest
// reference boundary segment and t2 = 0; a Fixed vertex has t1 = t2 = 0.
// The retraction moves in the frames, then projects back (closest point on the reference for a
// Surface vertex, on its boundary polylines for a Curve vertex: surface_projector.h) and takes the
// frames at the projected points. All matrices are #V x 3, steps are vectors indexed by
// firstCoordinate(v) (+1 for t2).
#include <Eigen/Core>
#include <vector>

#include "formfinding/packing/surface_projector.h"

namespace ff {

enum class BoundaryMode { Slide, Fixed, Free };
const char* toString(BoundaryMode m);  // "slide", "fixed", "free"
enum class VertexFreedom { Surface, Curve, Fixed };

// Per vertex: Curve for boundary vertices under BoundaryMode::Slide, Fixed for boundary vertices
// under BoundaryMode::Fixed and for every pin, Surface otherwise (BoundaryMode::Free: boundary
// vertices move on the surface like interior ones). `surface` lists boundary vertices that are
// Surface whatever the mode (a shell's free edges); a pin wins over it. Throws ff::Error naming a
// pin or surface vertex outside 0..#V-1.
std::vector<VertexFreedom> vertexFreedoms(const std::vector<bool>& boundary_vertex, BoundaryMode boundary,
                                          const std::vector<int>& pins, const std::vector<int>& surface = {});

// An orthonormal basis (t1, t2) of the plane with unit normal n, t2 = n x t1.
void tangentBasis(const Eigen::Vector3d& n, Eigen::Vector3d& t1, Eigen::Vector3d& t2);

// Where the reference is linearised: its unit normal at each Surface vertex's closest point and
// its boundary direction at each Curve vertex's closest boundary point (other rows are not read).
struct ReferenceLinearization {
  Eigen::MatrixX3d normal;
  Eigen::MatrixX3d tangent;
};

struct TangentFrames {
  Eigen::MatrixX3d t1, t2;  // as above
  Eigen::MatrixX3d normal;  // the reference normal at Surface vertices, 0 elsewhere
};

class SurfaceRetraction {
 public:
  // Keeps a reference to `projector`, which must outlive this object. Throws ff::Error when a
  // vertex is Curve and the reference has no boundary.
  SurfaceRetraction(const SurfaceProjector& projector, std::vector<VertexFreedom> freedom);

  int numVertices() const { return static_cast<int>(freedom_.size()); }
  VertexFreedom freedom(int v) const { return freedom_[v]; }
  const std::vector<VertexFreedom>& freedoms() const { return freedom_; }
  int firstCoordinate(int v) const { return first_[v]; }
  int numCoordinates() const { return coordinates_; }  // 2 per Surface vertex + 1 per Curve vertex
  int numFixed() const;

  // The first projection: X's free vertices moved to their closest points (`projected`) and the
  // linearisation there, with normal rows for every vertex (also Fixed and Curve ones: the
  // reference's orientation relative to the mesh is measured with them). Throws ff::Error when a
  // vertex is farther than max_distance (a fraction of the reference's bounding box diagonal)
  // from the reference, or a Curve vertex from its boundary: the reference does not cover the mesh.
  void start(const Eigen::MatrixX3d& X, double max_distance, Eigen::MatrixX3d& projected,
             ReferenceLinearization& at_projected) const;
  // Moves every Surface / Curve vertex of P to its closest point on the reference / its boundary.
  void project(Eigen::MatrixX3d& P) const;
  // The linearisation at X (rows of Surface and Curve vertices overwritten).
  void linearize(const Eigen::MatrixX3d& X, ReferenceLinearization& at_X) const;
  // The frames of a linearisation (every row written).
  void frames(const ReferenceLinearization& lin, TangentFrames& out) const;
  // X moved in `frames` by the step u, not projected: P = X + h (u_a t1 + u_b t2).
  void displace(const Eigen::MatrixX3d& X, const TangentFrames& frames, const Eigen::VectorXd& u, double h,
                Eigen::MatrixX3d& P) const;
  // The retraction of the step u from P (on the reference, with `frames` there): displaced, projected,
  // and the frames at the projected points. Fixed vertices stay where they are.
  void retract(const Eigen::MatrixX3d& P, const TangentFrames& frames, const Eigen::VectorXd& u, double h,
               Eigen::MatrixX3d& moved, TangentFrames& moved_frames) const;

 private:
  const SurfaceProjector& projector_;
  std::vector<VertexFreedom> freedom_;
  std::vector<int> first_;
  int coordinates_ = 0;
};

}  // namespace ff
