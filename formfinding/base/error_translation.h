#pragma once
// The numerics below the domain library (solver/, e.g. IpoptOptions::validate) name a bad argument
// with std::invalid_argument; the domain library's callers expect ff::Error (error.h).
// throwAsError runs check() and rethrows such an exception as ff::Error with the same message.
#include <stdexcept>
#include <utility>

#include "formfinding/base/error.h"

namespace ff {

template <class Check>
void throwAsError(Check&& check) {
  try {
    std::forward<Check>(check)();
  } catch (const std::invalid_argument& e) {
    throw Error(e.what());
  }
}

}  // namespace ff
