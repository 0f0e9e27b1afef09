#pragma once
// Replays flown side by side: task(k) for k in [0, tasks) on min(tasks, jobs) threads, each
// task once; the first exception (by k) is rethrown after every thread has joined. A replay is a
// single-threaded run whose numbers do not depend on the thread, so the files are the same
// whatever `jobs`.

#include <cstddef>
#include <functional>

namespace hoverguard {

void RunReplayTasks(std::size_t tasks, int jobs, const std::function<void(std::size_t)>& task);

}  // namespace hoverguard
