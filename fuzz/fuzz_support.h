#pragma once
// Shared by the libFuzzer targets: the readers under test take file paths (no in-memory entry
// point), so each input is written to a per-process temporary file with the extension the reader
// dispatches on. A reader must either succeed or throw ff::Error (one clear line); any other
// exception escaping is a finding (a message that is not ours, e.g. "[json.exception...]"), and
// so are crashes, sanitizer reports, hangs and runaway memory, which libFuzzer catches itself.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>

#include "formfinding/base/error.h"

namespace ff_fuzz {

// The folder of this process's temporary inputs (created once).
inline const std::string& workDir() {
  // Never destroyed: the atexit clean-up below runs after static destructors registered later.
  static const std::string* dir = [] {
    auto* d = new std::string(
        (std::filesystem::temp_directory_path() / ("ff_fuzz_" + std::to_string(::getpid()))).string());
    std::filesystem::create_directories(*d);
    std::atexit([] { std::error_code ec; std::filesystem::remove_all(workDir(), ec); });
    return d;
  }();
  return *dir;
}

// Writes the bytes to workDir()/name and returns the path.
inline std::string writeInput(const std::string& name, const uint8_t* data, size_t size) {
  const std::string path = workDir() + "/" + name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

// Runs f; ff::Error is the expected way to refuse an input. Anything else aborts with the message.
template <typename F>
void expectOnlyFfErrors(const char* what, F&& f) {
  try {
    f();
  } catch (const ff::Error&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: an exception that is not ff::Error escaped: %s\n", what, e.what());
    std::abort();
  }
}

}  // namespace ff_fuzz
