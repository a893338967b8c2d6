#include "formfinding/shell/shell_problem.h"

#include "formfinding/base/error.h"

namespace ff {

const char* toString(CompressionMethod m) {
  switch (m) {
    case CompressionMethod::Newton: return "newton";
    case CompressionMethod::Ipopt: return "ipopt";
    case CompressionMethod::Flips: return "flips";
  }
  return "newton";
}

CompressionMethod parseCompressionMethod(const std::string& name) {
  if (name == "newton") return CompressionMethod::Newton;
  if (name == "ipopt") return CompressionMethod::Ipopt;
  if (name == "flips") return CompressionMethod::Flips;
  throw Error("unknown method \"" + name + "\": use \"newton\", \"ipopt\" or \"flips\"");
}

}  // namespace ff
