#include "src/output/job_directory.h"

#include <filesystem>
#include <iterator>
#include <stdexcept>
#include <system_error>

namespace hoverguard {

namespace fs = std::filesystem;

bool PrepareJobDirectory(const std::string& dir, const std::string& manifest_file, bool resume,
                         const std::string& what) {
  const fs::path path(dir);
  std::error_code error;
  const bool exists = fs::exists(path, error);
  // Killed while writing the manifest: only its temporary (found by tests/batch/kill_resume_test.cc).
  if (resume && exists && !fs::exists(path / manifest_file, error) &&
      fs::is_regular_file(path / (manifest_file + ".tmp"), error) &&
      std::distance(fs::directory_iterator(path, error), fs::directory_iterator()) == 1) {
    fs::remove(path / (manifest_file + ".tmp"), error);
  }
  if (exists && !fs::is_directory(path, error)) throw std::runtime_error(dir + ": not a directory");
  if (resume && exists && !fs::is_empty(path, error)) return true;
  if (exists && !fs::is_empty(path, error)) {
    throw std::runtime_error(dir + ": not empty (use --resume to complete the " + what +
                             " it holds, or another directory)");
  }
  fs::create_directories(path, error);
  if (error) throw std::runtime_error(dir + ": cannot create directory: " + error.message());
  return false;
}

}  // namespace hoverguard
