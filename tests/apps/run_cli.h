#pragma once
// Runs the hoverguard binary (HOVERGUARD_BINARY, set by tests/apps/CMakeLists.txt) as a user
// would, capturing stdout and stderr together and the exit code.

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

namespace hoverguard::testing {

struct CommandResult {
  int exit_code = -1;  // -1 when the process did not exit normally
  std::string output;  // stdout and stderr
};

// Runs a /bin/sh command line (stderr is joined to stdout).
inline CommandResult RunShell(const std::string& command_line) {
  const std::string command = "{ " + command_line + "; } 2>&1";
  CommandResult result;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return result;
  std::array<char, 4096> buffer;
  while (fgets(buffer.data(), buffer.size(), pipe) != nullptr) result.output += buffer.data();
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

inline CommandResult RunCli(const std::string& arguments) {
  return RunShell(std::string(HOVERGUARD_BINARY) + " " + arguments);
}

inline std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace hoverguard::testing
