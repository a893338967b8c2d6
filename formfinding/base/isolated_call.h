#pragma once
// Runs third-party code that may crash on malformed input (Debian's dxflib) in a forked child
// process, so a crash there becomes an error message instead of killing the program or the GUI
// with its unsaved work.
//
// The child: stderr goes to /dev/null (no sanitizer report, no glibc "double free" line on the
// user's terminal), fatal signals take their default action (no libFuzzer crash artifact for a
// bug that is not ours), and its address space may grow by at most `extra_address_space` bytes
// beyond the parent's, so a runaway allocation fails inside the child instead of swapping the
// machine. `work` returns its answer as bytes, which travel back through a pipe.
//
// Only async-signal-tolerant work belongs here: the child of a multi-threaded parent runs only
// the calling thread (glibc keeps malloc and stdio usable after fork; nothing else is promised).
//
// Failure behaviour: never throws for what happens in the child; throws ff::Error only when no
// child can be started (pipe or fork fails).
#include <cstddef>
#include <functional>
#include <string>

namespace ff {

struct IsolatedResult {
  enum class Outcome {
    kFinished,     // work returned; bytes is its answer
    kCrashed,      // killed by `signal`
    kOutOfMemory,  // work threw std::bad_alloc
    kThrew,        // work threw anything else
  };
  Outcome outcome = Outcome::kFinished;
  int signal = 0;
  std::string bytes;
};

IsolatedResult runIsolated(const std::function<std::string()>& work, std::size_t extra_address_space);

}  // namespace ff
