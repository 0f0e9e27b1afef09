#pragma once
// Writing a file so that it is never seen half written: the text goes to "<path>.tmp", which is
// then renamed over `path` (atomic on POSIX file systems).

#include <string>

namespace hoverguard {

// Throws OutputError (output_error.h, a std::runtime_error) naming the path and the system's
// reason when it cannot be written; no .tmp is left behind.
void WriteFileAtomically(const std::string& path, const std::string& text);

}  // namespace hoverguard
