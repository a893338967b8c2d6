#include "formfinding/base/atomic_file_set.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "formfinding/base/error.h"

namespace ff {

namespace {

std::string stagingName(const std::string& final_path) {
  const std::filesystem::path p(final_path);
  const std::string name = p.stem().string() + ".tmp-stage-" + std::to_string(::getpid()) + p.extension().string();
  return (p.parent_path() / name).string();
}

bool samePath(const std::string& a, const std::string& b) {
  return std::filesystem::path(a).lexically_normal() == std::filesystem::path(b).lexically_normal();
}

}  // namespace

AtomicFileSet::~AtomicFileSet() { discard(); }

void AtomicFileSet::discard() {
  for (const auto& s : staged_) std::remove(s.first.c_str());
  staged_.clear();
  removed_.clear();
}

std::string AtomicFileSet::staged(const std::string& final_path) const {
  for (const auto& s : staged_)
    if (samePath(s.second, final_path)) return s.first;
  return "";
}

void AtomicFileSet::remove(const std::string& final_path) { removed_.push_back(final_path); }

void AtomicFileSet::write(const std::string& final_path, const std::function<void(const std::string&)>& write) {
  if (!staged(final_path).empty()) {
    discard();
    throw Error("cannot write " + final_path + " twice in one result: give the files different names");
  }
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
  std::vector<std::string> written;
  written.reserve(staged_.size());
  for (const auto& s : staged_) written.push_back(s.second);
  staged_.clear();
  std::vector<std::string> removed;
  removed.swap(removed_);
  for (const std::string& path : removed) {
    bool keep = false;
    for (const std::string& w : written) keep = keep || samePath(w, path);
    std::error_code ec;
    if (!keep && !std::filesystem::remove(path, ec) && ec)
      throw Error("cannot remove the stale file " + path + ": " + ec.message());
  }
}

}  // namespace ff
