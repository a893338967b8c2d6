// libFuzzer target: load-map PNG images (formfinding/load_map.h, readGreyPng). Every pixel read
// must be a luminance in [0, 1].
#include <cmath>

#include "formfinding/shell/load_map.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = ff_fuzz::writeInput("map.png", data, size);
  ff_fuzz::expectOnlyFfErrors("load map", [&] {
    const ff::GreyImage img = ff::readGreyPng(path);
    if (img.width <= 0 || img.height <= 0 ||
        img.grey.size() != static_cast<size_t>(img.width) * static_cast<size_t>(img.height)) {
      std::fprintf(stderr, "load map: inconsistent image size\n");
      std::abort();
    }
    for (double g : img.grey)
      if (!(g >= 0 && g <= 1)) {
        std::fprintf(stderr, "load map: luminance %g outside [0, 1]\n", g);
        std::abort();
      }
  });
  return 0;
}
