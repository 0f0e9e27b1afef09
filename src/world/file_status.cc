#include "src/world/file_status.h"

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <system_error>

namespace hoverguard {

std::string UnreadableFileReason(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code error;
  const fs::file_status status = fs::status(path, error);
  if (error && error.value() == ELOOP) {
    return "too many levels of symbolic links (a symbolic link loop)";
  }
  if (!fs::exists(status)) {
    std::error_code link_error;
    if (fs::is_symlink(fs::symlink_status(path, link_error))) {
      const fs::path target = fs::read_symlink(path, link_error);
      return "a symbolic link to a missing file (" + target.string() + ")";
    }
    return "no such file";
  }
  if (error) return "cannot be read: " + error.message();
  if (!fs::is_regular_file(status)) return "not a regular file";
  std::ifstream in(path, std::ios::binary);
  if (!in.good()) return "cannot be read: permission denied or I/O error";
  return "";
}

}  // namespace hoverguard
