// runIsolated: whatever the work does in the child (answer, crash, abort, throw, runaway
// allocation), the parent survives and is told which.
#include "formfinding/base/isolated_call.h"

#include <gtest/gtest.h>

#include <csignal>
#include <cstdlib>
#include <new>
#include <stdexcept>
#include <vector>

namespace {

using Outcome = ff::IsolatedResult::Outcome;
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kAddressSanitizer = true;
#else
constexpr bool kAddressSanitizer = false;
#endif
#else
constexpr bool kAddressSanitizer = false;
#endif
constexpr std::size_t kMargin = std::size_t{1} << 30;

TEST(IsolatedCall, AnswerLargerThanAPipeBufferArrivesWhole) {
  std::string expected(3 << 20, '\0');
  for (size_t i = 0; i < expected.size(); ++i) expected[i] = static_cast<char>(i * 7919 % 251);
  const ff::IsolatedResult r = ff::runIsolated([&] { return expected; }, kMargin);
  EXPECT_EQ(r.outcome, Outcome::kFinished);
  EXPECT_EQ(r.bytes, expected);
}

TEST(IsolatedCall, ChildStateDoesNotReachTheParent) {
  static int counter = 0;
  const ff::IsolatedResult r = ff::runIsolated([] { counter = 42; return std::string("x"); }, kMargin);
  EXPECT_EQ(r.outcome, Outcome::kFinished);
  EXPECT_EQ(counter, 0);
}

TEST(IsolatedCall, SegfaultAndAbortAreReportedAsCrashes) {
  ff::IsolatedResult r = ff::runIsolated([]() -> std::string { std::raise(SIGSEGV); return "not reached"; }, kMargin);
  EXPECT_EQ(r.outcome, Outcome::kCrashed);
  EXPECT_EQ(r.signal, SIGSEGV);
  EXPECT_TRUE(r.bytes.empty());
  r = ff::runIsolated([]() -> std::string { std::abort(); }, kMargin);
  EXPECT_EQ(r.outcome, Outcome::kCrashed);
  EXPECT_EQ(r.signal, SIGABRT);
}

TEST(IsolatedCall, ExceptionsAreReportedByKind) {
  EXPECT_EQ(ff::runIsolated([]() -> std::string { throw std::bad_alloc(); }, kMargin).outcome, Outcome::kOutOfMemory);
  EXPECT_EQ(ff::runIsolated([]() -> std::string { throw std::runtime_error("x"); }, kMargin).outcome, Outcome::kThrew);
  EXPECT_EQ(ff::runIsolated([]() -> std::string { throw 3; }, kMargin).outcome, Outcome::kThrew);
}

TEST(IsolatedCall, AllocationBeyondTheMarginFailsInTheChild) {
  const ff::IsolatedResult r = ff::runIsolated(
      [] {
        std::vector<char> big(std::size_t{4} << 30, 1);  // 4 GiB > the 1 GiB margin
        return std::string(1, big[12345]);
      },
      kMargin);
  EXPECT_NE(r.outcome, Outcome::kFinished);
  if (!kAddressSanitizer) EXPECT_EQ(r.outcome, Outcome::kOutOfMemory);  // ASan's allocator dies instead
}

}  // namespace
