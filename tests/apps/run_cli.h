#pragma once
// Runs the hoverguard binary (HOVERGUARD_BINARY, set by tests/apps/CMakeLists.txt) as a user
// would, capturing stdout and stderr together and the exit code.

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace hoverguard::testing {

struct CommandResult {
  int exit_code = -1;  // -1 when the process did not exit normally
  std::string output;  // stdout and stderr
};

inline CommandResult RunCli(const std::string& arguments) {
  const std::string command = std::string(HOVERGUARD_BINARY) + " " + arguments + " 2>&1";
  CommandResult result;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return result;
  std::array<char, 4096> buffer;
  while (fgets(buffer.data(), buffer.size(), pipe) != nullptr) result.output += buffer.data();
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

}  // namespace hoverguard::testing
