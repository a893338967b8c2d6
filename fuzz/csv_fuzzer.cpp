// libFuzzer target: CSV tables and per-vertex value files (formfinding/csv.h).
#include "formfinding/base/csv.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = ff_fuzz::writeInput("values.csv", data, size);
  ff_fuzz::expectOnlyFfErrors("csv", [&] {
    const ff::CsvTable t = ff::readCsv(path);
    for (size_t r = 0; r < t.rows.size(); ++r)
      for (int c = 0; c < static_cast<int>(t.rows[r].size()); ++c) {
        try { (void)t.number(r, c); } catch (const ff::Error&) {}
        try { (void)t.integer(r, c); } catch (const ff::Error&) {}
      }
  });
  ff_fuzz::expectOnlyFfErrors("csv values", [&] { (void)ff::readVertexValues(path, "load", 16, false); });
  ff_fuzz::expectOnlyFfErrors("csv values", [&] { (void)ff::readVertexValues(path, "load", 16, true); });
  return 0;
}
