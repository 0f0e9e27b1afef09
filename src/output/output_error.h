#pragma once
// An output file that could not be written (disk full, quota, I/O error): distinct from bad
// input, so that the command line can exit with its own code (the README's exit-code table).
// The message starts with the file's path and ends with the system's reason.

#include <stdexcept>

namespace hoverguard {

class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace hoverguard
