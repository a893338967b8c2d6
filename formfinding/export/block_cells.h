#pragma once
// The cells a shell is cut into for masonry blocks (issue 17): every face of the shell mesh is
// split into planar polygons ("pieces"), each belonging to the cell of one vertex, so that the
// pieces of all cells tile every face exactly and neighbouring pieces share their sides.
//
//   dual     the force diagram: the power cell of each vertex in plan (the weighted triangulation's
//            orthogonal dual, weighted_triangulation.h: cell i is bounded by the power lines of
//            its edges, through their power points x_i + d_ij e_ij / l_ij, orthogonal to the
//            edges), cut by the plan triangles it covers. Its corners inside a face are the dual
//            vertices c_ijk (dualVertices), so a cell side between cells i and j is the dual edge
//            *ij, orthogonal in plan to the member ij. Dual vertices may lie outside their own
//            triangle (off-centred duals): a cell then reaches beyond its one-ring of faces.
//   packing  the incircle-tangent cells of a packed shell (§6.3): face ijk is split into three
//            kites (x_i, t_ij, I_ijk, t_ki) with I the incentre (tangency.h, faceIncircles) and
//            t_ij = x_i + r_i / (r_i + r_j) (x_j - x_i) the point where the spheres of i and j
//            touch (for an exact packing: where both incircles touch edge ij). Cells are
//            intrinsic to the 3D mesh; a joint passes through the tangency points.
//
// Every point is located on the mesh by a face and barycentric coordinates, so callers evaluate
// any per-vertex linear field (positions, normals) at it. Loops run counter-clockwise as their
// face does (seen from the side its normal points to). A cell whose area is zero has no piece.
#include <vector>

#include <Eigen/Core>

namespace ff {

enum class BlockCells { Dual, Packing };
const char* toString(BlockCells cells);  // "dual", "packing"

struct CellPoint {
  int face = -1;               // a face of the mesh that holds the point
  Eigen::Vector3d bary;        // barycentric coordinates in that face (corners F(face, 0..2)), sum 1
  int corner = -1;             // the mesh vertex when the point is one, else -1
  // When the point lies inside a boundary edge (not at its ends): that edge as it runs in its
  // face (from -> to, the face's orientation), and the point's parameter t in (0, 1) from `from`.
  int boundary_from = -1, boundary_to = -1;
  double boundary_t = 0;
};

struct CellPiece {
  int cell = -1;           // the vertex whose cell this is
  int face = -1;           // the mesh face the piece lies in
  std::vector<int> loop;   // indices into BlockCellSubdivision::points, >= 3, ccw like the face
};

struct BlockCellSubdivision {
  BlockCells cells = BlockCells::Dual;
  std::vector<CellPoint> points;
  std::vector<CellPiece> pieces;  // grouped by face, in face order
};

// The dual cells of a solved shell. shell: #V x 3 (the plan is its x, y), F: #F x 3 ccw in plan,
// weights: #V (the solve's w, length^2). Points closer than dualCellTolerance(shell) (length
// units) are merged, so no side is shorter than that. The cells are the power diagram of the
// vertices restricted to the plan (a free boundary vertex's cell, which closes outside the plan
// through its chain's dual point, is cut by the boundary); each cell is bounded by the power lines
// of its vertex's edges and of the other vertices of the faces it covers, which is the dual cell
// where the triangulation is regular for the weights. An edge between two supports carries no
// force and the solve does not keep its dual length >= 0: there a free vertex's cell may reach the
// boundary between the two supports.
// Throws ff::Error (one line, naming the face) when the cells do not tile a face: overlapping
// cells, as around a tension member (negative dual length), or a triangulation that is not
// regular for its weights.
BlockCellSubdivision dualBlockCells(const Eigen::MatrixX3d& shell, const Eigen::MatrixX3i& F,
                                    const Eigen::VectorXd& weights);
// max(1e-6, 1e-9 * the plan's bounding-box diagonal).
double dualCellTolerance(const Eigen::MatrixX3d& shell);

// The incircle-tangent cells of a packed mesh X (#V x 3, F #F x 3) with sphere radii r (#V, > 0).
// Throws ff::Error for a degenerate face (its incentre is undefined) or a non-positive radius.
BlockCellSubdivision packingBlockCells(const Eigen::MatrixX3d& X, const Eigen::MatrixX3i& F, const Eigen::VectorXd& radii);

// The areas of the cells, summed over their pieces: #V, measured in the plan (dual, z ignored)
// or on the mesh (packing). For dual cells of a regular triangulation they equal the dual areas a*.
Eigen::VectorXd cellAreas(const BlockCellSubdivision& cells, const Eigen::MatrixX3d& X, const Eigen::MatrixX3i& F);

}  // namespace ff
