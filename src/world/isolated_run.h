#pragma once
// Runs a piece of work in a child process, so that a third-party reader which crashes, loops or
// allocates without bound on a malformed file (assimp 5.2.5 does all three: tests/fuzz/README.md)
// takes down the child, not the caller, and the caller can refuse the file with a clear error.

#include <cstdint>
#include <functional>
#include <string>

namespace hoverguard {

struct IsolationLimits {
  unsigned seconds = 300;  // wall time before the child is killed (SIGALRM)
  // Memory the child may add to what it shares with the caller at the fork: its peak resident
  // set beyond the caller's is checked when it ends, and (but in sanitized builds, whose shadow
  // memory reserves terabytes of address space) its address space is limited to the caller's
  // plus this, so that it fails instead of exhausting the machine. Sanitized builds allow 3x
  // (AddressSanitizer's own overhead).
  std::uint64_t memory_bytes = std::uint64_t{16} << 30;
};

// Runs `work` in a forked child and waits for it. Returns "" when `work` returned (or threw:
// the caller meets the same exception when it runs the work itself) within the limits, else
// why not: "crashed (signal 11, Segmentation fault)", "did not finish within 300 s", "needed
// 2240 MiB of memory, more than its limit of 1024 MiB", "failed (exit code 1)" (a sanitizer's
// report). The child shares nothing back: it exits without running atexit handlers or the leak
// checker, with its crash handlers reset, so that a sanitizer or a fuzzer in the caller does
// not report the crash it was started to contain. Throws std::runtime_error when fork or
// waitpid fail.
std::string RunIsolated(const std::function<void()>& work, const IsolationLimits& limits = {});

}  // namespace hoverguard
