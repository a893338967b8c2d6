#include "formfinding/atomic_file_set.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "formfinding/error.h"

namespace ff {

namespace {

std::string stagingName(const std::string& final_path) {
  const std::filesystem::path p(final_path);
  const std::string name = p.stem().string() + ".tmp-stage-" + std::to_string(::getpid()) + p.extension().string();
  return (p.parent_path() / name).string();
}

}  // namespace

AtomicFileSet::~AtomicFileSet() { discard(); }

void AtomicFileSet::discard() {
  for (const auto& s : staged_) std::remove(s.first.c_str());
  staged_.clear();
}

void AtomicFileSet::write(const std::string& final_path, const std::function<void(const std::string&)>& write) {
  const std::string staging = stagingName(final_path);
  try {
    write(staging);
  } catch (const Error& e) {
    std::remove(staging.c_str());
    discard();
    std::string m = e.what();
    for (size_t at = m.find(staging); at != std::string::npos; at = m.find(staging, at + final_path.size()))
      m.replace(at, staging.size(), final_path);
    throw Error(m);
  } catch (...) {
    std::remove(staging.c_str());
    discard();
    throw;
  }
  staged_.emplace_back(staging, final_path);
}

void AtomicFileSet::commit() {
  for (size_t k = 0; k < staged_.size(); ++k) {
    if (std::rename(staged_[k].first.c_str(), staged_[k].second.c_str()) != 0) {
      const std::string reason = std::strerror(errno);
      const std::string path = staged_[k].second;
      staged_.erase(staged_.begin(), staged_.begin() + static_cast<long>(k));
      discard();
      throw Error("cannot write " + path + ": " + reason);
    }
  }
  staged_.clear();
}

}  // namespace ff
