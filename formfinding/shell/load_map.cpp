#include "formfinding/shell/load_map.h"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>

#include "formfinding/base/atomic_file.h"
#include "formfinding/base/csv.h"
#include "formfinding/base/error.h"
#include "formfinding/base/format_number.h"
#include "formfinding/mesh/mesh_geometry.h"

namespace ff {

namespace {

// libpng reports errors by longjmp; the message is kept here. State lives on the heap so that
// nothing the longjmp skips over needs a destructor.
struct PngReadState {
  std::FILE* file = nullptr;
  png_structp png = nullptr;
  png_infop info = nullptr;
  char message[256] = {0};
  GreyImage image;
  std::vector<png_byte> row, all;
  ~PngReadState() {
    if (png) png_destroy_read_struct(&png, info ? &info : nullptr, nullptr);
    if (file) std::fclose(file);
  }
};

void pngError(png_structp png, png_const_charp msg) {
  auto* message = static_cast<char*>(png_get_error_ptr(png));
  std::snprintf(message, 256, "%s", msg);
  png_longjmp(png, 1);
}
void pngWarning(png_structp, png_const_charp) {}

// Fills state->image; returns false (message set) on a libpng error.
bool readPngRows(PngReadState* s) {
  if (setjmp(png_jmpbuf(s->png))) return false;
  png_init_io(s->png, s->file);
  png_set_sig_bytes(s->png, 8);
  png_read_info(s->png, s->info);
  const png_uint_32 width = png_get_image_width(s->png, s->info);
  const png_uint_32 height = png_get_image_height(s->png, s->info);
  if (double(width) * height > 1e8) {
    std::snprintf(s->message, sizeof s->message, "%u x %u pixels is more than the 1e8 a load map may have; downscale it",
                  unsigned(width), unsigned(height));
    return false;
  }
  const int color = png_get_color_type(s->png, s->info);
  const int depth = png_get_bit_depth(s->png, s->info);
  if (color == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(s->png);
  if (color == PNG_COLOR_TYPE_GRAY && depth < 8) png_set_expand_gray_1_2_4_to_8(s->png);
  if (color & PNG_COLOR_MASK_ALPHA) png_set_strip_alpha(s->png);
  const int passes = png_set_interlace_handling(s->png);
  png_read_update_info(s->png, s->info);
  const int channels = png_get_channels(s->png, s->info);
  const int out_depth = png_get_bit_depth(s->png, s->info);
  if ((channels != 1 && channels != 3) || (out_depth != 8 && out_depth != 16)) {
    std::snprintf(s->message, sizeof s->message, "unsupported PNG layout (%d channels, %d bit)", channels, out_depth);
    return false;
  }
  const int bytes = out_depth / 8;
  const double scale = out_depth == 16 ? 65535.0 : 255.0;
  s->image.width = static_cast<int>(width);
  s->image.height = static_cast<int>(height);
  s->image.grey.assign(static_cast<size_t>(width) * height, 0.0);
  s->row.assign(png_get_rowbytes(s->png, s->info), 0);
  // Interlaced images: every pass goes over the whole image, kept in s->all.
  if (passes > 1) s->all.assign(s->row.size() * height, 0);
  for (int pass = 0; pass < passes; ++pass) {
    for (png_uint_32 r = 0; r < height; ++r) {
      png_bytep dst = passes > 1 ? s->all.data() + r * s->row.size() : s->row.data();
      png_read_row(s->png, dst, nullptr);
      if (passes > 1 && pass + 1 < passes) continue;
      for (png_uint_32 c = 0; c < width; ++c) {
        auto sample = [&](int ch) {
          const png_byte* p = dst + (static_cast<size_t>(c) * channels + ch) * bytes;
          const unsigned v = bytes == 2 ? (unsigned(p[0]) << 8 | p[1]) : p[0];
          return v / scale;
        };
        const double g = channels == 1 ? sample(0) : 0.2126 * sample(0) + 0.7152 * sample(1) + 0.0722 * sample(2);
        s->image.grey[static_cast<size_t>(r) * width + c] = std::min(1.0, std::max(0.0, g));
      }
    }
  }
  png_read_end(s->png, nullptr);
  return true;
}

struct PngWriteState {
  std::FILE* file = nullptr;
  png_structp png = nullptr;
  png_infop info = nullptr;
  char message[256] = {0};
  std::vector<png_byte> row;
  ~PngWriteState() {
    if (png) png_destroy_write_struct(&png, info ? &info : nullptr);
    if (file) std::fclose(file);
  }
};

bool writePngRows(PngWriteState* s, const GreyImage* image, int depth) {
  if (setjmp(png_jmpbuf(s->png))) return false;
  png_init_io(s->png, s->file);
  png_set_IHDR(s->png, s->info, image->width, image->height, depth, PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(s->png, s->info);
  const int bytes = depth / 8;
  const double scale = depth == 16 ? 65535.0 : 255.0;
  s->row.assign(static_cast<size_t>(image->width) * bytes, 0);
  for (int r = 0; r < image->height; ++r) {
    for (int c = 0; c < image->width; ++c) {
      const double g = std::min(1.0, std::max(0.0, image->at(r, c)));
      const unsigned v = static_cast<unsigned>(std::lround(g * scale));
      if (bytes == 2) {
        s->row[2 * c] = static_cast<png_byte>(v >> 8);
        s->row[2 * c + 1] = static_cast<png_byte>(v & 0xff);
      } else {
        s->row[c] = static_cast<png_byte>(v);
      }
    }
    png_write_row(s->png, s->row.data());
  }
  png_write_end(s->png, nullptr);
  return true;
}

// Barycentric split of a triangle into n^2 similar sub-triangles, each integrated with the
// degree-2 Strang-Fix rule (points (2/3,1/6,1/6) and permutations, weights 1/3): exact for
// q * psi with q linear. Accumulates area * weight * q * lambda_k into out[k].
template <class Q>
void integrateTriangle(const Eigen::Vector2d& p0, const Eigen::Vector2d& p1, const Eigen::Vector2d& p2, double area,
                       int n, const Q& q, double out[3]) {
  const double sub_area = area / (double(n) * n);
  const double w = sub_area / 3.0;
  const double inv = 1.0 / n;
  static const double rule[3][2] = {{2.0 / 3, 1.0 / 6}, {1.0 / 6, 2.0 / 3}, {1.0 / 6, 1.0 / 6}};
  auto sample = [&](double a, double b) {  // barycentric (a, b, 1-a-b) of the big triangle
    const double c = 1.0 - a - b;
    const Eigen::Vector2d x = c * p0 + a * p1 + b * p2;
    const double v = w * q(x.x(), x.y());
    out[0] += v * c;
    out[1] += v * a;
    out[2] += v * b;
  };
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j + i < n; ++j) {
      // Upward sub-triangle with corners (i, j), (i+1, j), (i, j+1) in the (a, b) grid.
      for (const auto& r : rule) sample((i + r[0]) * inv, (j + r[1]) * inv);
      // Downward sub-triangle with corners (i+1, j), (i, j+1), (i+1, j+1).
      if (i + j + 1 < n)
        for (const auto& r : rule) sample((i + 1 - r[0]) * inv, (j + 1 - r[1]) * inv);
    }
  }
}

// The vertex ids of plan face f and its corners' plan positions (x, y), in the face's order.
void planCorners(const TriMesh& plan, TriMesh::FaceHandle f, int ids[3], Eigen::Vector2d p[3]) {
  int k = 0;
  for (const auto& v : plan.fv_range(f)) {
    ids[k] = v.idx();
    const auto& x = plan.point(v);
    p[k++] = {x[0], x[1]};
  }
}

template <class Q, class N>
Eigen::VectorXd integrate(const TriMesh& plan, const Q& q, const N& subdivisions) {
  Eigen::VectorXd loads = Eigen::VectorXd::Zero(plan.n_vertices());
  for (const auto& f : plan.faces()) {
    int ids[3];
    Eigen::Vector2d p[3];
    planCorners(plan, f, ids, p);
    const double area = 0.5 * std::abs((p[1] - p[0]).x() * (p[2] - p[0]).y() - (p[1] - p[0]).y() * (p[2] - p[0]).x());
    double out[3] = {0, 0, 0};
    integrateTriangle(p[0], p[1], p[2], area, subdivisions(p), q, out);
    for (int c = 0; c < 3; ++c) loads[ids[c]] += out[c];
  }
  return loads;
}

void bbox(const TriMesh& plan, double& xmin, double& ymin, double& xmax, double& ymax) {
  xmin = ymin = std::numeric_limits<double>::infinity();
  xmax = ymax = -std::numeric_limits<double>::infinity();
  for (const auto& v : plan.vertices()) {
    const auto& x = plan.point(v);
    xmin = std::min(xmin, x[0]);
    xmax = std::max(xmax, x[0]);
    ymin = std::min(ymin, x[1]);
    ymax = std::max(ymax, x[1]);
  }
}

}  // namespace

GreyImage readGreyPng(const std::string& path) {
  auto s = std::make_unique<PngReadState>();
  s->file = std::fopen(path.c_str(), "rb");
  if (!s->file)
    throw Error("cannot open load map " + path + ": " + std::strerror(errno) + "; check the \"image\" path");
  png_byte signature[8] = {0};
  const size_t got = std::fread(signature, 1, 8, s->file);
  if (got != 8 || png_sig_cmp(signature, 0, 8) != 0)
    throw Error(path + " is not a PNG image (no PNG signature); save the load map as PNG (grey or colour)");
  s->png = png_create_read_struct(PNG_LIBPNG_VER_STRING, s->message, pngError, pngWarning);
  if (!s->png) throw Error("libpng could not be initialised to read " + path);
  s->info = png_create_info_struct(s->png);
  if (!s->info) throw Error("libpng could not be initialised to read " + path);
  if (!readPngRows(s.get()))
    throw Error(path + " is a corrupt or unsupported PNG (" + s->message + "); re-save it as an 8- or 16-bit PNG");
  if (s->image.width < 1 || s->image.height < 1) throw Error(path + " has no pixels");
  return std::move(s->image);
}

void writeGreyPng(const GreyImage& image, const std::string& path, int bit_depth) {
  if (bit_depth != 8 && bit_depth != 16) throw Error("writeGreyPng: bit depth must be 8 or 16");
  if (image.width < 1 || image.height < 1 || image.grey.size() != size_t(image.width) * image.height)
    throw Error("writeGreyPng: image size does not match its pixels");
  writePathAtomically(
      path,
      [&](const std::string& tmp) {
        auto s = std::make_unique<PngWriteState>();
        s->file = std::fopen(tmp.c_str(), "wb");
        if (!s->file) return false;
        s->png = png_create_write_struct(PNG_LIBPNG_VER_STRING, s->message, pngError, pngWarning);
        if (!s->png) return false;
        s->info = png_create_info_struct(s->png);
        if (!s->info) return false;
        if (!writePngRows(s.get(), &image, bit_depth)) return false;
        const bool ok = std::fflush(s->file) == 0 && !std::ferror(s->file);
        return ok;
      },
      "PNG image");
}

Eigen::VectorXd vertexAreaShares(const TriMesh& plan) {
  return integrate(plan, [](double, double) { return 1.0; }, [](const Eigen::Vector2d*) { return 1; });
}

Eigen::VectorXd uniformVertexLoads(const TriMesh& plan, double q) {
  if (!std::isfinite(q) || q < 0)
    throw Error("loads.uniform = " + formatNumber(q) + " is not a load: give a finite intensity >= 0 (force per plan area)");
  Eigen::VectorXd shares = Eigen::VectorXd::Zero(plan.n_vertices());
  for (const auto& f : plan.faces()) {
    int ids[3];
    Eigen::Vector2d p[3];
    planCorners(plan, f, ids, p);
    const double area = triangleArea({p[0].x(), p[0].y(), 0.0}, {p[1].x(), p[1].y(), 0.0}, {p[2].x(), p[2].y(), 0.0});
    for (int c = 0; c < 3; ++c) shares[ids[c]] += area / 3.0;
  }
  Eigen::VectorXd loads = q * shares;
  checkLoads(loads, "loads.uniform");
  return loads;
}

ImageLoadMap::ImageLoadMap(GreyImage image, double xmin, double ymin, double xmax, double ymax, double a, double b)
    : image_(std::move(image)), a_(a), b_(b) {
  if (image_.width < 1 || image_.height < 1) throw Error("load map image has no pixels");
  if (!(xmax > xmin) || !(ymax > ymin))
    throw Error("load map: the plan's bounding box has zero width or height; the image cannot be stretched over it");
  x0_ = xmin;
  y0_ = ymax;
  sx_ = (xmax - xmin) / image_.width;
  sy_ = (ymax - ymin) / image_.height;
}

double ImageLoadMap::pixelSize() const { return std::min(sx_, sy_); }

double ImageLoadMap::intensity(double x, double y) const {
  const int W = image_.width, H = image_.height;
  double u = (x - x0_) / sx_ - 0.5;  // column coordinate of pixel centres
  double v = (y0_ - y) / sy_ - 0.5;  // row coordinate, row 0 at the top (largest y)
  // Clamped to the image, NaN (an infinite extent over an infinite pixel size) to its first pixel:
  // the casts below see only values in [0, W - 1] and [0, H - 1].
  u = u > 0 ? std::min(u, double(W - 1)) : 0.0;
  v = v > 0 ? std::min(v, double(H - 1)) : 0.0;
  const int c0 = std::min(static_cast<int>(u), std::max(W - 2, 0));
  const int r0 = std::min(static_cast<int>(v), std::max(H - 2, 0));
  const int c1 = std::min(c0 + 1, W - 1), r1 = std::min(r0 + 1, H - 1);
  const double fu = u - c0, fv = v - r0;
  const double g = (1 - fv) * ((1 - fu) * image_.at(r0, c0) + fu * image_.at(r0, c1)) +
                   fv * ((1 - fu) * image_.at(r1, c0) + fu * image_.at(r1, c1));
  return a_ + (b_ - a_) * g;
}

Eigen::VectorXd imageVertexLoads(const TriMesh& plan, const GreyImage& image, double min, double max) {
  if (!std::isfinite(min) || min < 0)
    throw Error("loads.min = " + formatNumber(min) + ": the load map's intensities must be finite and >= 0");
  if (!std::isfinite(max) || max < 0)
    throw Error("loads.max = " + formatNumber(max) + ": the load map's intensities must be finite and >= 0");
  double xmin, ymin, xmax, ymax;
  bbox(plan, xmin, ymin, xmax, ymax);
  const ImageLoadMap map(image, xmin, ymin, xmax, ymax, min, max);
  // Sub-triangles of about half a pixel, at most 16 per side; the total number of samples is
  // capped (~3e7) so huge plans with huge images stay O(#F).
  const double pixel = map.pixelSize();
  auto wanted = [&](const Eigen::Vector2d* p) {
    const double h = std::max({(p[1] - p[0]).norm(), (p[2] - p[1]).norm(), (p[0] - p[2]).norm()});
    const double n = std::ceil(2.0 * h / pixel);
    return n < 16 ? std::max(1, static_cast<int>(n)) : 16;  // (NaN and inf give 16: no cast out of range)
  };
  double samples = 0;
  for (const auto& f : plan.faces()) {
    Eigen::Vector2d p[3];
    int k = 0;
    for (const auto& v : plan.fv_range(f)) {
      const auto& x = plan.point(v);
      p[k++] = {x[0], x[1]};
    }
    const int n = wanted(p);
    samples += 3.0 * n * n;
  }
  const double budget = 3e7;
  const double shrink = samples > budget ? std::sqrt(budget / samples) : 1.0;
  Eigen::VectorXd loads = integrate(
      plan, [&](double x, double y) { return map.intensity(x, y); },
      [&](const Eigen::Vector2d* p) { return std::max(1, static_cast<int>(wanted(p) * shrink)); });
  checkLoads(loads, "the load map");
  return loads;
}

Eigen::VectorXd integrateVertexLoads(const TriMesh& plan, const std::function<double(double, double)>& q, int n) {
  if (n < 1) throw Error("integrateVertexLoads: subdivision must be >= 1");
  return integrate(plan, q, [n](const Eigen::Vector2d*) { return n; });
}

void checkLoads(const Eigen::VectorXd& loads, const std::string& what) {
  for (Eigen::Index i = 0; i < loads.size(); ++i) {
    const double v = loads[i];
    if (std::isnan(v))
      throw Error("vertex " + std::to_string(i) + " has load nan (from " + what + "); every load must be a number >= 0");
    if (!std::isfinite(v))
      throw Error("vertex " + std::to_string(i) + " has load " + formatNumber(v) + " (from " + what +
                  "): the load is too large to represent; use smaller load values or units");
    if (v < 0)
      throw Error("vertex " + std::to_string(i) + " has negative load " + formatNumber(v) + " (from " + what +
                  "); loads act downwards and must be >= 0");
  }
  // Each load finite but their total not: every sum over the plan (H, reactions) would overflow.
  if (!std::isfinite(loads.sum()))
    throw Error("the loads (from " + what + ") are too large: their total overflows; use smaller load values or units");
}

Eigen::VectorXd computeVertexLoads(const TriMesh& plan, const LoadSpec& spec) {
  const int n = static_cast<int>(plan.n_vertices());
  Eigen::VectorXd loads;
  switch (spec.kind) {
    case LoadSpec::Kind::None: loads = Eigen::VectorXd::Zero(n); break;
    case LoadSpec::Kind::Uniform: loads = uniformVertexLoads(plan, spec.uniform); break;
    case LoadSpec::Kind::Image:
      loads = imageVertexLoads(plan, readGreyPng(spec.image_path), spec.image_min, spec.image_max);
      break;
    case LoadSpec::Kind::Csv:
      loads = readVertexValues(spec.csv_path, "load", n, true);
      checkLoads(loads, spec.csv_path);
      break;
  }
  for (size_t k = 0; k < spec.point_loads.size(); ++k) {
    const PointLoad& p = spec.point_loads[k];
    const std::string where = "loads.point_loads[" + std::to_string(k) + "]";
    if (p.vertex < 0 || p.vertex >= n)
      throw Error(where + ".vertex = " + std::to_string(p.vertex) + " is not a vertex of the plan (0-based, the plan has " +
                  std::to_string(n) + " vertices)");
    if (!std::isfinite(p.load) || p.load < 0)
      throw Error(where + ".load = " + formatNumber(p.load) + " must be a finite force >= 0 (downwards)");
    loads[p.vertex] += p.load;
  }
  checkLoads(loads, "the loads section");
  return loads;
}

}  // namespace ff
