#pragma once
// Load intensities over the plan -> vertex loads rho_i (force, downwards, >= 0).
//
// Which share of the plan a vertex carries: the hat function's. For an intensity q(x, y) (force
// per plan area) the load of vertex i is the consistent load
//     rho_i = integral over the plan of q * psi_i dA,
// psi_i the piecewise-linear hat function of vertex i (1 at i, 0 at the other vertices). The
// rho_i sum to the integral of q over the plan. For uniform q it is exactly
//     rho_i = q * (sum of the areas of the triangles incident to i) / 3,
// the barycentric dual area share; for q linear over a triangle the per-triangle quadrature used
// here is exact as well (degree 2 integrand).
//
// Load-map images (PNG, read with libpng): grey, grey+alpha, RGB, RGBA, palette, 1-16 bit. Each
// pixel's value is its luminance g = 0.2126 R + 0.7152 G + 0.0722 B in [0, 1] of the stored
// samples (alpha and gamma ignored; at most 1e8 pixels).
// The image is stretched over the plan's axis-aligned bounding box; pixel centres sit at
// ((c + 0.5) / W, (r + 0.5) / H) of the box, the top row (r = 0) at the largest y; between pixel
// centres the grey is bilinear, clamped to the edge pixels outside. Intensity q = a + (b - a) g.
// Integration: each triangle is split into n^2 similar sub-triangles (n from the triangle's size
// over the pixel size, capped at 16) with a degree-2 rule on each, so the work is O(#F) with a
// constant number of samples per triangle once pixels are small relative to triangles.
//
// Failure behaviour: ff::Error naming the file / vertex / value for a file that is not a PNG, a
// corrupt PNG, NaN or negative intensities or loads, and loads that are not finite.
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "formfinding/mesh/mesh.h"

namespace ff {

struct PointLoad {
  int vertex = -1;  // 0-based plan vertex id
  double load = 0;  // force, >= 0 (downwards)
};

// The "loads" section of a project (see project.h). At most one intensity source; none means
// intensity 0 (point loads and/or self weight only).
struct LoadSpec {
  enum class Kind { None, Uniform, Image, Csv };
  Kind kind = Kind::Uniform;
  double uniform = 1.0;           // Uniform: q, force per plan area
  std::string image_path;         // Image: resolved path of the PNG
  double image_min = 0, image_max = 1;  // Image: q = min + (max - min) * grey
  std::string csv_path;           // Csv: resolved path of "id,load" (vertex loads, force)
  std::vector<PointLoad> point_loads;
};

// A load-map image: luminance in [0, 1], row-major, row 0 = top of the image (largest y).
struct GreyImage {
  int width = 0, height = 0;
  std::vector<double> grey;  // width * height
  double at(int row, int col) const { return grey[static_cast<size_t>(row) * width + col]; }
};

// Reads a PNG as luminance. Throws ff::Error("FILE is not a PNG image ...") etc.
GreyImage readGreyPng(const std::string& path);
// Writes an 8- or 16-bit greyscale PNG (grey clamped to [0, 1]); atomic. For tests and tools.
void writeGreyPng(const GreyImage& image, const std::string& path, int bit_depth = 8);

// #V: sum of incident triangle areas / 3 (the hat functions' integrals).
Eigen::VectorXd vertexAreaShares(const TriMesh& plan);

// rho_i = q * vertexAreaShares(plan)_i. Throws for q negative or not finite.
Eigen::VectorXd uniformVertexLoads(const TriMesh& plan, double q);

// Samples the image stretched over the plan's bounding box (see above): q(x, y) = a + (b - a) g.
class ImageLoadMap {
 public:
  ImageLoadMap(GreyImage image, double xmin, double ymin, double xmax, double ymax, double a, double b);
  double intensity(double x, double y) const;   // bilinear, clamped at the edges
  double pixelSize() const;                     // the smaller pixel extent in plan units
 private:
  GreyImage image_;
  double x0_, y0_, sx_, sy_, a_, b_;
};

// rho_i = integral of q psi_i over the plan (quadrature described above). Throws ff::Error for
// min or max negative or not finite.
Eigen::VectorXd imageVertexLoads(const TriMesh& plan, const GreyImage& image, double min, double max);

// Consistent loads of an intensity field q(x, y) (force per plan area), each triangle split into
// n^2 similar sub-triangles (n >= 1) with a degree-2 rule on each (exact for q linear).
Eigen::VectorXd integrateVertexLoads(const TriMesh& plan, const std::function<double(double, double)>& q, int n);

// The vertex loads of a spec: intensity source + point loads, validated (checkLoads). Does not
// include self weight (ShellProblem::self_weight is iterated by the solver).
Eigen::VectorXd computeVertexLoads(const TriMesh& plan, const LoadSpec& spec);

// Throws ff::Error naming the first vertex whose load is NaN, infinite or negative; `what` names
// the source in the message (e.g. "loads.csv").
void checkLoads(const Eigen::VectorXd& loads, const std::string& what);

}  // namespace ff
