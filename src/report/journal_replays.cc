#include "src/report/journal_replays.h"

#include <algorithm>
#include <cmath>
#include <atomic>
#include <exception>
#include <filesystem>
#include <thread>
#include <vector>

#include "src/mission/mission_report.h"
#include "src/output/atomic_file.h"
#include "src/report/run_replay.h"

namespace hoverguard {

std::vector<std::string> RunReplayTasks(std::size_t tasks, int jobs,
                                        const std::function<std::string(std::size_t)>& replay) {
  std::vector<std::exception_ptr> failure(tasks);
  std::vector<std::string> mismatch(tasks);
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t k = next++; k < tasks; k = next++) {
      try {
        mismatch[k] = replay(k);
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
  std::vector<std::string> out;
  for (std::string& m : mismatch) {
    if (!m.empty()) out.push_back(std::move(m));
  }
  return out;
}

MissionResult FlyAndWriteReplay(const std::string& dir, const MissionConfig& mission,
                                const WorldModel& world) {
  std::filesystem::create_directories(dir);
  const RecordedRun run = FlyRecorded(mission, world);
  WriteRunReplay(dir, mission, run.result, world, run.recording);
  WriteFileAtomically((std::filesystem::path(dir) / "summary.json").string(),
                      MissionSummaryJson(run.result));
  return run.result;
}

std::string ReplayMismatch(const std::string& name, const nlohmann::json& line,
                           const MissionResult& result) {
  const double journal_clearance = line.contains("min_clearance_m") && line["min_clearance_m"].is_number()
                                       ? line["min_clearance_m"].get<double>()
                                       : INFINITY;
  if (line.value("collided", false) == result.collided && journal_clearance == result.min_clearance_m) {
    return "";
  }
  return name + ": re-flown collided " + (result.collided ? "true" : "false") + ", min clearance " +
         std::to_string(result.min_clearance_m) + " m; the journal's line says otherwise";
}

}  // namespace hoverguard
