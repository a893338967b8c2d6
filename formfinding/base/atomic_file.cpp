#include "formfinding/base/atomic_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "formfinding/base/error.h"

namespace ff {

namespace fs = std::filesystem;

namespace {

std::string temporaryName(const std::string& path) {
  return path + ".tmp-" + std::to_string(::getpid());
}

void renameInto(const std::string& tmp, const std::string& path) {
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    std::remove(tmp.c_str());
    throw Error("cannot write " + path + ": " + reason);
  }
}

}  // namespace

void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write, bool binary) {
  const std::string tmp = temporaryName(path);
  {
    std::ofstream out(tmp, binary ? std::ios::binary | std::ios::trunc : std::ios::trunc);
    if (!out) {
      const std::string reason = std::strerror(errno);
      throw Error("cannot write " + path + ": " + reason + " (check that the folder exists and is writable)");
    }
    try {
      write(out);
    } catch (...) {
      out.close();
      std::remove(tmp.c_str());
      throw;
    }
    out.flush();
    if (!out) {
      out.close();
      std::remove(tmp.c_str());
      throw Error("cannot write " + path + ": write failed (disk full?)");
    }
    out.close();
    if (out.fail()) {
      std::remove(tmp.c_str());
      throw Error("cannot write " + path + ": closing the file failed (disk full?)");
    }
  }
  renameInto(tmp, path);
}

void writePathAtomically(const std::string& path, const std::function<bool(const std::string&)>& write,
                         const std::string& what) {
  const std::string tmp = temporaryName(path);
  bool ok = false;
  try {
    ok = write(tmp);
  } catch (...) {
    std::remove(tmp.c_str());
    throw;
  }
  std::error_code ec;
  if (!ok || !fs::exists(tmp, ec)) {
    std::remove(tmp.c_str());
    throw Error("cannot write " + what + " " + path + " (check that the folder exists, is writable and has space)");
  }
  renameInto(tmp, path);
}

void prepareOutputFolder(const std::string& dir) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw Error("output folder " + dir + " is a file: choose another -o");
  if (!fs::exists(dir, ec)) {
    fs::create_directories(dir, ec);
    if (ec) throw Error("cannot create output folder " + dir + ": " + ec.message());
  }
  if (::access(dir.c_str(), W_OK) != 0)
    throw Error("output folder " + dir + " is not writable: choose another -o or fix its permissions");
}

}  // namespace ff
