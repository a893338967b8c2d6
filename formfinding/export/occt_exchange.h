#pragma once
// What the OpenCASCADE writers of export/ (step_export.cpp, block_step.cpp) share. OCCT's data
// exchange settings (Interface_Static) are process-global: a writer holds occtDataExchangeMutex()
// while it changes and uses them, and sets them through OcctStaticParameters, which restores the
// previous values on destruction (so an export does not change how a later import in the same
// process scales lengths). No OCCT type appears here.
#include <mutex>
#include <string>
#include <utility>
#include <vector>

namespace ff {

std::mutex& occtDataExchangeMutex();

class OcctStaticParameters {
 public:
  OcctStaticParameters() = default;
  OcctStaticParameters(const OcctStaticParameters&) = delete;
  OcctStaticParameters& operator=(const OcctStaticParameters&) = delete;
  void set(const char* name, const char* value);
  void set(const char* name, int value);
  ~OcctStaticParameters();

 private:
  std::vector<std::pair<std::string, std::string>> strings_;
  std::vector<std::pair<std::string, int>> ints_;
};

// A length unit as OCCT names it ("write.step.unit", "write.iges.unit", "xstep.cascade.unit").
struct OcctUnit {
  const char* name;    // "m", "mm", "cm", "ft", "in"
  const char* occt;    // "M", "MM", "CM", "FT", "INCH"
  double metres;       // metres per unit
};
// Throws ff::Error for a unit other than m, mm, cm, ft, in.
OcctUnit occtUnit(const std::string& unit);

// Removes OCCT's default message printers (its progress and trace output on stdout), once.
void silenceOcct();

}  // namespace ff
