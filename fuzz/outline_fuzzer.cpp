// libFuzzer target: plan outlines (formfinding/outline.h), JSON or DXF (first byte selects:
// even = .json, odd = .dxf; the rest is the file).
#include "formfinding/plan/outline.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const std::string path = ff_fuzz::writeInput((data[0] & 1) ? "outline.dxf" : "outline.json", data + 1, size - 1);
  ff_fuzz::expectOnlyFfErrors("outline", [&] {
    const ff::Outline o = ff::readOutline(path);
    ff::validateOutline(o);  // readOutline validated: a second check must agree
    (void)ff::outlineArea(o);
  });
  return 0;
}
