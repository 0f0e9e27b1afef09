#include "src/world/isolated_run.h"

#include <cerrno>
#include <csignal>
#include <cstring>
#include <fstream>
#include <new>
#include <stdexcept>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define HOVERGUARD_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define HOVERGUARD_ASAN 1
#endif
#ifdef HOVERGUARD_ASAN
#include <sanitizer/common_interface_defs.h>
#endif

namespace hoverguard {
namespace {

constexpr int kOutOfMemoryExit = 86;  // the child's operator new failed under its limit
#ifdef HOVERGUARD_ASAN
constexpr std::uint64_t kSanitizerFactor = 3;
#else
constexpr std::uint64_t kSanitizerFactor = 1;
#endif

[[noreturn]] void ChildOutOfMemory() { _exit(kOutOfMemoryExit); }

// This process's address space and resident set [bytes], from /proc/self/statm.
struct MemoryUse {
  std::uint64_t address_space = 0, resident = 0;
};

MemoryUse CurrentMemoryUse() {
  std::ifstream statm("/proc/self/statm");
  std::uint64_t size_pages = 0, resident_pages = 0;
  statm >> size_pages >> resident_pages;
  const std::uint64_t page = static_cast<std::uint64_t>(sysconf(_SC_PAGESIZE));
  return {size_pages * page, resident_pages * page};
}

[[noreturn]] void RunChild(const std::function<void()>& work, const IsolationLimits& limits,
                           const MemoryUse& at_fork) {
  // Default actions for the crash signals: the child dies of them, without the handlers of a
  // sanitizer or a fuzzer in the parent (which would report, or write the input as a finding).
  for (int signal : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT, SIGALRM}) std::signal(signal, SIG_DFL);
#ifdef HOVERGUARD_ASAN
  __sanitizer_set_death_callback(nullptr);  // a fuzzer's callback writes the input as a crash
#else
  const rlimit memory{at_fork.address_space + limits.memory_bytes, at_fork.address_space + limits.memory_bytes};
  setrlimit(RLIMIT_AS, &memory);
#endif
  (void)at_fork;
  const rlimit no_core{0, 0};
  setrlimit(RLIMIT_CORE, &no_core);
  std::set_new_handler(ChildOutOfMemory);
  alarm(limits.seconds);
  try {
    work();
  } catch (...) {  // the parent meets the same exception when it runs the work itself
  }
  _exit(0);
}

std::string Mebibytes(std::uint64_t bytes) { return std::to_string(bytes >> 20) + " MiB"; }

}  // namespace

std::string RunIsolated(const std::function<void()>& work, const IsolationLimits& limits) {
  const MemoryUse at_fork = CurrentMemoryUse();
  const pid_t child = fork();
  if (child < 0) throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
  if (child == 0) RunChild(work, limits, at_fork);
  int status = 0;
  rusage usage{};
  while (wait4(child, &status, 0, &usage) < 0) {
    if (errno != EINTR) throw std::runtime_error(std::string("waitpid failed: ") + std::strerror(errno));
  }
  const std::string over_limit = "more than its limit of " + Mebibytes(limits.memory_bytes);
  if (WIFEXITED(status)) {
    const int code = WEXITSTATUS(status);
    if (code == kOutOfMemoryExit) return "ran out of memory (" + over_limit + ")";
    if (code != 0) return "failed (exit code " + std::to_string(code) + ")";
    const std::uint64_t peak = static_cast<std::uint64_t>(usage.ru_maxrss) * 1024;  // KiB
    const std::uint64_t added = peak > at_fork.resident ? peak - at_fork.resident : 0;
    if (added > limits.memory_bytes * kSanitizerFactor) {
      return "needed " + Mebibytes(added / kSanitizerFactor) + " of memory, " + over_limit;
    }
    return "";
  }
  if (WIFSIGNALED(status)) {
    const int signal = WTERMSIG(status);
    if (signal == SIGALRM) return "did not finish within " + std::to_string(limits.seconds) + " s";
    return "crashed (signal " + std::to_string(signal) + ", " + strsignal(signal) + ")";
  }
  return "ended with status " + std::to_string(status);
}

}  // namespace hoverguard
