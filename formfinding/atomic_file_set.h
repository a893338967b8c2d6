#pragma once
// Several output files of one result, written all or nothing: each file is first written (by any
// writer, itself atomic) to a staging name next to its final name, keeping the extension
// ("packed.obj" -> "packed.tmp-stage-<pid>.obj", so extension-dispatching writers still work);
// commit() renames them all into place. If a write throws (disk full, folder not writable) or
// commit() is never reached, the staged files are removed, so an earlier result in the folder is
// left exactly as it was. Errors name the final file, not the staging name.
#include <functional>
#include <string>
#include <vector>

namespace ff {

class AtomicFileSet {
 public:
  AtomicFileSet() = default;
  AtomicFileSet(const AtomicFileSet&) = delete;
  AtomicFileSet& operator=(const AtomicFileSet&) = delete;
  ~AtomicFileSet();  // removes staged files unless committed

  // Calls write(staging_path); the writer must create the file at staging_path. Any exception
  // removes every staged file; an ff::Error is re-thrown with the staging path replaced by
  // final_path.
  void write(const std::string& final_path, const std::function<void(const std::string& staging_path)>& write);
  // Renames every staged file to its final path (in the order written). Throws ff::Error if a
  // rename fails (the files not yet renamed are removed).
  void commit();

 private:
  std::vector<std::pair<std::string, std::string>> staged_;  // (staging, final)
  void discard();
};

}  // namespace ff
