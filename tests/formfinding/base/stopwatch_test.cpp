// base/stopwatch.h: seconds since construction, never negative, growing with the time slept.
#include "formfinding/base/stopwatch.h"

#include <gtest/gtest.h>

#include <thread>

namespace {

TEST(Stopwatch, CountsTheSecondsSinceItWasStarted) {
  const ff::Stopwatch watch;
  const double first = watch.seconds();
  EXPECT_GE(first, 0.0);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const double second = watch.seconds();
  EXPECT_GE(second, first + 0.019);
  EXPECT_LT(second, 60.0);
}

}  // namespace
