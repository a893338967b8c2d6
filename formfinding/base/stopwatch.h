#pragma once
// Wall-clock time of a step, for the timings in reports (steady clock: never goes backwards, not
// affected by changes of the system time). Starts when constructed.
#include <chrono>

namespace ff {

class Stopwatch {
 public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  // Seconds since construction, >= 0.
  double seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }

 private:
  std::chrono::steady_clock::time_point start_;
};

}  // namespace ff
