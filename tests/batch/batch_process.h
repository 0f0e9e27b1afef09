#pragma once
// Runs `hoverguard batch` as a child process the test can kill (kill_resume_test, disk_full_test),
// and reads a batch directory back for comparison.

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace hoverguard::testing {

// Starts HOVERGUARD_BINARY with `arguments`, its stdout and stderr into `log_path`.
inline pid_t StartHoverguard(const std::vector<std::string>& arguments, const std::string& log_path) {
  const pid_t pid = ::fork();
  if (pid != 0) return pid;
  const int log = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (log >= 0) {
    ::dup2(log, 1);
    ::dup2(log, 2);
  }
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(HOVERGUARD_BINARY));
  for (const std::string& a : arguments) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  ::execv(HOVERGUARD_BINARY, argv.data());
  ::_exit(127);
}

// Waits for the child; its exit code, or 128 + the signal that ended it.
inline int WaitHoverguard(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// runs.jsonl's lines without their `timing` (each run's wall and CPU milliseconds), sorted (a
// batch appends them in the order its runs finish): everything else of a run is deterministic.
inline std::vector<std::string> SortedLines(const std::string& path) {
  std::vector<std::string> lines;
  std::istringstream in(ReadFile(path));
  for (std::string line; std::getline(in, line);) {
    nlohmann::json run = nlohmann::json::parse(line);
    run.erase("timing");
    lines.push_back(run.dump());
  }
  std::sort(lines.begin(), lines.end());
  return lines;
}

// summary.json without its `timing` block (wall and CPU times, runs run by this invocation),
// the only part that may differ between an interrupted and an uninterrupted batch.
inline std::string SummaryWithoutTiming(const std::string& path) {
  nlohmann::json summary = nlohmann::json::parse(ReadFile(path));
  summary.erase("timing");
  return summary.dump();
}

}  // namespace hoverguard::testing
