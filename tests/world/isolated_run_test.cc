#include "src/world/isolated_run.h"

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <memory>
#include <new>
#include <stdexcept>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace hoverguard {
namespace {

TEST(RunIsolated, WorkThatReturnsOrThrowsIsFine) {
  EXPECT_EQ(RunIsolated([] {}), "");
  EXPECT_EQ(RunIsolated([] { throw std::runtime_error("the caller meets it itself"); }), "");
}

TEST(RunIsolated, ACrashTakesDownTheChildOnly) {
  EXPECT_EQ(RunIsolated([] { std::raise(SIGSEGV); }), "crashed (signal 11, Segmentation fault)");
  EXPECT_EQ(RunIsolated([] { std::abort(); }), "crashed (signal 6, Aborted)");
  EXPECT_EQ(RunIsolated([] { std::_Exit(3); }), "failed (exit code 3)");
}

TEST(RunIsolated, AChildThatDoesNotFinishIsKilledAtItsTimeLimit) {
  IsolationLimits limits;
  limits.seconds = 1;
  EXPECT_EQ(RunIsolated([] { std::this_thread::sleep_for(std::chrono::seconds(30)); }, limits),
            "did not finish within 1 s");
}

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define ADDRESS_SANITIZED 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define ADDRESS_SANITIZED 1
#endif

// 1 GiB written, against a limit of 256 MiB: the address space limit stops it (normal builds),
// or its peak resident set is found over the limit (sanitized builds, 3x allowed).
TEST(RunIsolated, MemoryBeyondTheLimitIsReported) {
  IsolationLimits limits;
  limits.memory_bytes = std::uint64_t{256} << 20;
  const std::string reason = RunIsolated(
      [] {
        std::vector<std::vector<char>> blocks;
        for (int k = 0; k < 16; ++k) blocks.emplace_back(std::size_t{64} << 20, 'x');
      },
      limits);
#ifdef ADDRESS_SANITIZED
  EXPECT_EQ(reason.rfind("needed ", 0), 0u) << reason;
  EXPECT_NE(reason.find(" MiB of memory, more than its limit of 256 MiB"), std::string::npos) << reason;
#else
  EXPECT_EQ(reason, "ran out of memory (more than its limit of 256 MiB)");
#endif
  // Within the limit: 64 MiB written.
  EXPECT_EQ(RunIsolated([] { std::vector<char> block(std::size_t{64} << 20, 'x'); }, limits), "");
}

}  // namespace
}  // namespace hoverguard
