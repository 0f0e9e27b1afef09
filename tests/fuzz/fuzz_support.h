#pragma once
// Shared by the fuzz harnesses (tests/fuzz/README.md): where the source tree is, and a private
// scratch directory for inputs that must be files.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

#include "tests/scratch_dir.h"

namespace hoverguard::fuzz {

// The repository the harness was built from (worlds/, meshes/ for relative paths).
inline std::string SourceDir() { return HOVERGUARD_SOURCE_DIR; }

// A directory of this process's own under /dev/shm (else the temporary directory), created once
// and removed when the process exits normally (a crash leaves it, with the input being read).
inline const std::string& ScratchDir() {
  static const testing::ScratchDir dir("fuzz", [] {
    std::error_code error;
    return std::filesystem::is_directory("/dev/shm", error) ? std::filesystem::path("/dev/shm")
                                                           : std::filesystem::temp_directory_path();
  }());
  static const std::string path = dir.path().string();
  return path;
}

inline void WriteBytes(const std::string& path, const std::uint8_t* data, std::size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out) {
    std::fprintf(stderr, "fuzz harness: cannot write %s\n", path.c_str());
    std::abort();
  }
}

// A property the code under test broke (not an input it refused): reported as a crash.
[[noreturn]] inline void Broken(const std::string& what) {
  std::fprintf(stderr, "fuzz harness: property broken: %s\n", what.c_str());
  std::abort();
}

}  // namespace hoverguard::fuzz
