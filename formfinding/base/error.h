#pragma once
// The one exception type of the domain library: its message is a single line a designer can act
// on ("what is wrong; how to fix it"). The CLI prints it and exits non-zero; the GUI shows it.
#include <stdexcept>
#include <string>

namespace ff {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace ff
