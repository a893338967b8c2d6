#pragma once
// Writing outputs so that a failed or interrupted run never leaves a half-written file and never
// destroys an earlier result: write to "<path>.tmp-<pid>" in the same folder, flush, check the
// stream, then rename over <path> (atomic on POSIX). On any failure the temporary is removed and
// ff::Error says which file could not be written and why (e.g. folder missing, not writable,
// disk full).
#include <functional>
#include <ostream>
#include <string>

namespace ff {

// Calls write(stream) on a temporary file next to `path`, then renames it into place.
void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write,
                         bool binary = false);

// For writers that need a file name (OCCT, dxflib, OpenMesh): gives write() a temporary path in
// the same folder; after it returns true the file is renamed to `path`. A false return or an
// exception removes the temporary and throws ff::Error with `what` in the message.
void writePathAtomically(const std::string& path, const std::function<bool(const std::string& tmp_path)>& write,
                         const std::string& what = "file");

// Creates `dir` (and parents) if missing and checks that it is a writable folder; throws
// ff::Error naming the folder otherwise. Call before any solve so bad folders fail fast.
void prepareOutputFolder(const std::string& dir);

}  // namespace ff
