#pragma once
// Several output files of one result, written all or nothing: each file is first written (by any
// writer, itself atomic) to a staging name next to its final name, keeping the extension
// ("packed.obj" -> "packed.tmp-stage-<pid>.obj", so extension-dispatching writers still work);
// commit() renames them all into place. If a write throws (disk full, folder not writable) or
// commit() is never reached, the staged files are removed, so an earlier result in the folder is
// left exactly as it was. Errors name the final file, not the staging name.
// A set can also carry removals (a stale file of an earlier result that the new one does not
// have): they happen in commit(), after the renames, so they too happen only with the new set.
// Readers that need the new files before the commit (e.g. an export written from the new result
// into the same set) find them with staged().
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
  // A final path already in the set (written twice) throws ff::Error before write is called.
  void write(const std::string& final_path, const std::function<void(const std::string& staging_path)>& write);
  // Removes final_path (if it exists) in commit(), after every staged file is in place; nothing
  // is removed if the set is never committed. A path that is (or will be) written is not removed.
  void remove(const std::string& final_path);
  // The staging path of final_path if it was written to the set and not yet committed, else "".
  // Paths are compared after lexical normalisation ("DIR//a.obj" == "DIR/./a.obj").
  std::string staged(const std::string& final_path) const;
  // Renames every staged file to its final path (in the order written). Throws ff::Error if a
  // rename fails (the files not yet renamed are removed, the removals are not done). A removal
  // that fails other than for a missing file throws ff::Error naming the file (the new files
  // are in place then).
  void commit();

 private:
  std::vector<std::pair<std::string, std::string>> staged_;  // (staging, final)
  std::vector<std::string> removed_;                        // final paths removed in commit()
  void discard();
};

}  // namespace ff
