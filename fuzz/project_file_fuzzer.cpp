// libFuzzer target: project files (formfinding/project.h), read through loadProject as the CLI
// does, then written back and re-parsed (toJson/parseProject must round-trip what they accept).
#include "formfinding/io/project.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = ff_fuzz::writeInput("project.json", data, size);
  ff_fuzz::expectOnlyFfErrors("project file", [&] {
    const ff::Project p = ff::loadProject(path);
    const ff::Project q = ff::parseProject(ff::toJson(p), p.base_dir);
    if (ff::toJson(q) != ff::toJson(p)) {
      std::fprintf(stderr, "project file: toJson/parseProject do not round-trip\n");
      std::abort();
    }
  });
  return 0;
}
