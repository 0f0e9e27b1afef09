#pragma once
// The output directory of a resumable job (a batch, a sweep): one manifest file, written
// atomically (atomic_file.h) before anything else, then the job's results.

#include <string>

namespace hoverguard {

// Prepares `dir` for a job whose manifest is `dir/manifest_file` ("batch.json", "sweep.json").
// Returns true when `resume` is set and `dir` holds a job (the caller compares its manifest
// with its own and refuses another job's); false when `dir` is missing or empty (then created;
// the caller writes its manifest). A job killed while writing its manifest leaves only
// `manifest_file.tmp`: with `resume` it starts afresh. Throws std::runtime_error naming `dir`
// for a file that is not a directory, a non-empty directory without `resume` ("use --resume to
// complete the <what> it holds"), or a directory that cannot be created.
bool PrepareJobDirectory(const std::string& dir, const std::string& manifest_file, bool resume,
                         const std::string& what);

}  // namespace hoverguard
