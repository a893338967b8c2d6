#pragma once
// A small study of the bundled dome for the study runners' tests: its plan meshed from the outline
// at max_edge (0.8 m: ~170 vertices, a few ms a case), explicit cases "flips" (converges) and
// "infeasible_H" (H far too small: the case fails), then the sweep rise x loads.uniform.
#include <fstream>
#include <string>

namespace fftest {

// Writes dir/NAME.json and returns its path. rises and loads are JSON lists ("[1.0, 2.0]").
inline std::string writeSmallStudy(const std::string& dir, const std::string& name = "small",
                                   const std::string& rises = "[1.0, 2.0, 3.0]", const std::string& loads = "[1.0, 2.0]",
                                   double max_edge = 0.8) {
  const std::string path = dir + "/" + name + ".json";
  std::ofstream(path) << R"({"name": ")" << name << R"(", "base": ")" << FF_SOURCE_DIR
                      << R"(/projects/dome/project.json",
  "overrides": {"plan": {"outline": "outline.json", "max_edge": )"
                      << max_edge << R"(}, "method": "newton"},
  "cases": [{"name": "flips", "overrides": {"method": "flips", "rise": 2.0}},
            {"name": "infeasible_H", "overrides": {"H": 0.5}}],
  "sweep": {"rise": )" << rises << R"(, "loads.uniform": )" << loads << "}}\n";
  return path;
}

}  // namespace fftest
