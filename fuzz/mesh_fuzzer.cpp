// libFuzzer target: mesh loading and validation (formfinding/mesh_io.h) for every format. The
// first byte selects the extension (obj, off, ply, stl by value % 4), the rest is the file. A
// soup that validates must build a mesh with the same vertex and face counts.
#include "formfinding/mesh/mesh_io.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  static const char* names[] = {"mesh.obj", "mesh.off", "mesh.ply", "mesh.stl"};
  const std::string path = ff_fuzz::writeInput(names[data[0] % 4], data + 1, size - 1);
  ff_fuzz::expectOnlyFfErrors("mesh", [&] {
    const ff::TriangleSoup soup = ff::readTriangleSoup(path);
    const ff::TriMesh mesh = ff::meshFromSoup(soup);
    if (mesh.n_vertices() != static_cast<size_t>(soup.V.rows()) || mesh.n_faces() != static_cast<size_t>(soup.F.rows())) {
      std::fprintf(stderr, "mesh: validated soup gave a mesh of another size\n");
      std::abort();
    }
  });
  return 0;
}
