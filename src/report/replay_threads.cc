#include "src/report/replay_threads.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <thread>
#include <vector>

namespace hoverguard {

void RunReplayTasks(std::size_t tasks, int jobs, const std::function<void(std::size_t)>& task) {
  std::vector<std::exception_ptr> failure(tasks);
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t k = next++; k < tasks; k = next++) {
      try {
        task(k);
      } catch (...) {
        failure[k] = std::current_exception();
      }
    }
  };
  const std::size_t threads = std::min<std::size_t>(tasks, static_cast<std::size_t>(std::max(1, jobs)));
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  for (const std::exception_ptr& e : failure) {
    if (e) std::rethrow_exception(e);
  }
}

}  // namespace hoverguard
