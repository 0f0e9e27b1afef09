#pragma once
// A test's scratch folder: made empty when the test starts, removed with all it holds when the
// object goes (the test passed or failed), so that a run of the suite leaves the temporary
// directory as it found it. With the environment variable HOVERGUARD_KEEP_TEST_FILES set, the
// folder is kept and its path printed on stderr, to look at what a failing test wrote.

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>

namespace hoverguard::testing {

class ScratchDir {
 public:
  // <base>/hoverguard_<name>_<pid>: the process id keeps two suites running at once apart.
  explicit ScratchDir(const std::string& name,
                      const std::filesystem::path& base = std::filesystem::temp_directory_path())
      : path_(base / ("hoverguard_" + name + "_" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }

  ~ScratchDir() {
    if (std::getenv("HOVERGUARD_KEEP_TEST_FILES") != nullptr) {
      std::fprintf(stderr, "HOVERGUARD_KEEP_TEST_FILES: kept %s\n", path_.c_str());
      return;
    }
    std::error_code ignored;  // a destructor must not throw
    std::filesystem::remove_all(path_, ignored);
  }

  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  const std::filesystem::path& path() const { return path_; }

  // The path of `relative` inside the folder (nothing is made there).
  std::string Path(const std::string& relative) const { return (path_ / relative).string(); }

 private:
  std::filesystem::path path_;
};

}  // namespace hoverguard::testing
