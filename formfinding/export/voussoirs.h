#pragma once
// Masonry blocks (voussoirs) of a thick shell, one closed polyhedron per cell (block_cells.h),
// issue 17.
//
// The middle surface is the mesh X, F; its vertex normals n_i (mesh_geometry.h's vertexNormals,
// as `formfind export --thickness` uses) and thicknesses t_i give the two offset surfaces
// x_i ± (t_i / 2) n_i, each a triangle mesh with the faces of F. A point of the mesh with
// barycentric coordinates b in face ijk lifts to m ± r / 2 with m = sum b x and r = sum b t n
// (the ruling through it), so every cell piece lifts to one planar polygon on each surface.
// Each block (of vertex i) has
//   Top / Bottom  one face per piece of its cell, on the upper (+n) / lower surface;
//   Joint         the ruled surface between its cell and a neighbour's through their common side,
//                 along the rulings, in triangles (two per straight piece of side; shared exactly
//                 with the neighbour, which has the same triangles reversed);
//   Side          on a boundary edge, the part of the shell solid's side that `export
//                 --thickness` writes there (the two triangles x_a+ x_b+ / x_a- x_b- split by the
//                 diagonal x_a- x_b+), so the blocks fill exactly that solid; a ruling that ends on
//                 a boundary edge bends at that diagonal. Where a joint's next point lies within 4
//                 bends of such an end, that point is moved onto the end first (the bent wall
//                 would fold over itself: slivers narrower than the bend at the boundary);
//   Cut           springers only: the block of a support vertex s is cut at its support plane
//                 z = z_s and keeps the part above; the cut faces lie in that plane (outward -z).
//                 Block points within max(2e-7, 1e-10 x diagonal) of the plane are moved onto it
//                 first (plane_cut.h), so no edge of a cut is shorter than that.
// All faces are planar loops of point ids into Voussoirs::points, outward by the right-hand rule,
// every edge of a block is used by exactly two of its faces. Lengths are the mesh's; angles in
// degrees.
//
// Joint quality: for the joint between the cells of i and j, the angle between the member ij on
// the middle surface (the axial force's line, x_j - x_i) and the joint's normal, the normalised
// sum of its triangles' area vectors (after any springer cut), in [0, 90]: 0 when the joint faces
// the thrust squarely; a joint slides when the angle exceeds the friction angle.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "formfinding/export/block_cells.h"

namespace ff {

enum class BlockFaceKind { Top, Bottom, Joint, Side, Cut };
const char* toString(BlockFaceKind kind);  // "top", "bottom", "joint", "side", "cut"

struct BlockFace {
  BlockFaceKind kind = BlockFaceKind::Top;
  int joint = -1;          // Joint faces: index into Voussoirs::joints
  std::vector<int> loop;   // point ids, >= 3, outward
};

struct Block {
  int vertex = -1;         // the mesh vertex whose cell this is
  bool springer = false;   // a support vertex's block, cut at z = support_height
  double support_height = 0;
  std::vector<BlockFace> faces;
  double volume = 0;               // > 0 (length^3)
  double cut_volume = 0;           // springers: the part below the support plane, removed
  double top_area = 0;             // area of the Top faces (length^2)
  double max_joint_angle_deg = 0;  // over its joints; 0 for a block without joints
};

struct BlockJoint {
  int block_a = -1, block_b = -1;  // indices into Voussoirs::blocks, block_a < block_b
  int vertex_a = -1, vertex_b = -1;  // their vertices: the member vertex_a - vertex_b
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // unit, from block_a towards block_b
  double area = 0;
  // Whether vertex_a - vertex_b is an edge of the mesh. Cells of two vertices that share no edge
  // meet only where the triangulation is not regular (between supports, whose edges carry no
  // force): such a joint has no member and no angle.
  bool member = true;
  double angle_deg = 0;  // between the member and the normal, [0, 90]
};

struct Voussoirs {
  BlockCells cells = BlockCells::Dual;
  std::vector<Eigen::Vector3d> points;
  std::vector<Block> blocks;       // in vertex order; cells of zero area have none
  std::vector<BlockJoint> joints;
  double shell_solid_volume = 0;   // the closed offset solid of the whole shell (export --thickness)
  double cut_volume = 0;           // sum of the springers' cut_volume
  // Free blocks that share a joint with a springer and reach below its support plane by more
  // than 1e-9 of the thickness: they would meet the support's bearing surface.
  int free_blocks_below_support = 0;
};

struct VoussoirInput {
  Eigen::MatrixX3d X;         // #V x 3 middle surface
  Eigen::MatrixX3i F;         // #F x 3, ccw, an oriented manifold with boundary
  Eigen::VectorXd thickness;  // #V, > 0
  std::vector<bool> support;  // #V, or empty (no springers)
};

// Throws ff::Error (one line) when the thickness folds an offset surface over (the block's two
// surfaces would cross; names the vertex whose block that is), when a block is not a valid closed
// solid, or when the cells do not match the mesh.
Voussoirs buildVoussoirs(const BlockCellSubdivision& cells, const VoussoirInput& input);

// The signed volume of a closed polyhedron given as outward loops (divergence theorem, exact for
// planar faces), about `origin` for accuracy.
double polyhedronVolume(const std::vector<Eigen::Vector3d>& points, const std::vector<std::vector<int>>& loops,
                        const Eigen::Vector3d& origin);

// Over the joints with a member and an area (after the springer cuts).
struct JointAngleSummary {
  double max_deg = 0;
  double p95_deg = 0;      // 95th percentile (nearest rank) over the joints
  int count = 0;           // joints
  int over_friction = 0;   // joints whose angle exceeds friction_deg
  int without_member = 0;  // joints with an area but no member (not counted above)
};
JointAngleSummary summarizeJointAngles(const Voussoirs& blocks, double friction_deg);

}  // namespace ff
