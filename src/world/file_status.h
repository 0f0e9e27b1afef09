#pragma once
// Why a file named in a world or mission file cannot be read, in words a user can act on.

#include <string>

namespace hoverguard {

// "" when `path` is a readable regular file; otherwise the reason: "no such file", "a symbolic
// link to a missing file (<target>)", "too many levels of symbolic links (a symbolic link
// loop)", "not a regular file", "cannot be read: <system message>". An empty file is not
// refused here (callers decide).
std::string UnreadableFileReason(const std::string& path);

}  // namespace hoverguard
