#include "src/batch/batch_runner.h"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>

#include <nlohmann/json.hpp>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "src/batch/batch_manifest.h"
#include "src/batch/run_metrics.h"
#include "src/batch/batch_summary.h"
#include "src/batch/runs_journal.h"
#include "src/mission/mission_loader.h"
#include "src/mission/mission_report.h"
#include "src/mission/mission_runner.h"
#include "src/mission/mission_variation.h"
#include "src/output/atomic_file.h"
#include "src/output/job_directory.h"
#include "src/world/world_loader.h"

namespace hoverguard {
namespace fs = std::filesystem;

void BatchOptions::Validate() const {
  if (runs < 1) throw std::invalid_argument("--runs = " + std::to_string(runs) + ": must be >= 1");
  if (jobs < 1) throw std::invalid_argument("--jobs = " + std::to_string(jobs) + ": must be >= 1");
  if (law && law->empty()) throw std::invalid_argument("--law = \"\": must name a law");
  if (shard_count < 1 || shard_index < 1 || shard_index > shard_count) {
    throw std::invalid_argument("--shard = " + std::to_string(shard_index) + "/" +
                                std::to_string(shard_count) + ": must be K/M with 1 <= K <= M");
  }
  if (out_dir.empty()) throw std::invalid_argument("--out: must name a directory");
}

void ParseShard(const std::string& text, int* index, int* count) {
  const auto bad = [&] {
    return std::invalid_argument("--shard = \"" + text + "\": must be K/M with integers 1 <= K <= M");
  };
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos || slash == 0 || slash + 1 == text.size()) throw bad();
  const std::string k = text.substr(0, slash), m = text.substr(slash + 1);
  for (const std::string& part : {k, m}) {
    if (part.size() > 9 || part.find_first_not_of("0123456789") != std::string::npos) throw bad();
  }
  *index = std::stoi(k);
  *count = std::stoi(m);
  if (*count < 1 || *index < 1 || *index > *count) throw bad();
}

std::string ReplayCommand(const BatchOptions& options, const RunKey& run, bool several_laws) {
  return options.hoverguard_binary + " " +
         ReplayArguments(options.mission_path, options.seed, run.index, run.law) + " --out " +
         options.out_dir + "/replay_" + std::to_string(run.index) +
         (several_laws ? "_" + run.law : "");
}

std::vector<std::string> BatchLaws(const MissionConfig& base) {
  return base.batch.laws.empty() ? std::vector<std::string>{base.avoidance.law} : base.batch.laws;
}

MissionConfig WithLawOverride(MissionConfig mission, const std::string& law) {
  if (law.empty()) return mission;
  SelectLaw(mission.avoidance, law);
  mission.batch.laws = {law};
  return mission;
}

MissionConfig MissionForBatchRun(const MissionConfig& base, std::uint64_t batch_seed, long index,
                                 const std::string& law) {
  MissionConfig mission = MissionForRun(base, batch_seed, index);
  SelectLaw(mission.avoidance, law);  // as `hoverguard run --law` does: the replay is this run
  return mission;
}

namespace {

double PeakRssMb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024.0;  // Linux: kilobytes
}

// Refuses what must not be touched before anything is written.
void PrepareDirectory(const BatchOptions& options, const BatchManifest& manifest) {
  const fs::path dir(options.out_dir);
  if (PrepareJobDirectory(options.out_dir, "batch.json", options.resume, "batch")) {
    const BatchManifest found = ReadManifest((dir / "batch.json").string());
    if (!found.SameBatchAs(manifest) || found.shard_index != manifest.shard_index) {
      std::string diff = found.Difference(manifest);
      if (diff.empty()) {
        diff = "shard " + std::to_string(found.shard_index) + " vs " +
               std::to_string(manifest.shard_index);
      }
      throw std::runtime_error(options.out_dir + ": --resume: the directory holds another batch (" +
                               diff + ")");
    }
    return;
  }
  WriteManifest((dir / "batch.json").string(), manifest);
}

nlohmann::json Vector(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

// What run (index, law) flew with: every value the batch may vary, drawn or not (issue 12).
nlohmann::json DrawnValues(const MissionConfig& m) {
  nlohmann::json drawn = {{"seed", m.seed},
          {"world_seed", m.world_seed ? nlohmann::json(*m.world_seed) : nlohmann::json(nullptr)},
          {"start_position_m", Vector(m.start.p_I)},
          {"start_yaw_deg", m.start.yaw_deg},
          {"goal_position_m", Vector(m.goal.p_I)},
          {"pilot_speed_mps", m.pilot.speed},
          {"wind_mps", Vector(m.stack.wind_I)},
          {"lidar_range_sigma_m", m.perception.lidar.noise.range_sigma},
          {"lidar_dropout_probability", m.perception.lidar.noise.dropout_probability},
          {"perception_mode", PerceptionModeName(m.perception.mode)},
          {"law", m.avoidance.law}};
  // The run's injected faults (issue 14), as flown, only when the mission has any.
  if (!m.faults.empty()) {
    nlohmann::json faults = nlohmann::json::array();
    for (const FaultConfig& f : m.faults) faults.push_back(nlohmann::json::parse(FaultConfigJson(f)));
    drawn["faults"] = faults;
  }
  return drawn;
}

nlohmann::json Finite(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

// One run: its mission, its world (shared unless the batch varies the world's seed), the flight.
// A run that cannot be set up (its varied mission or its world refused) is a failed run, so one
// bad draw does not end the batch.
// The run's world, prepared once per world when the runs share a cache.
std::shared_ptr<const PreparedWorld> PreparedFor(const MissionConfig& mission, const BatchWorlds& worlds) {
  const auto load = [&]() -> std::shared_ptr<const WorldModel> {
    if (worlds.shared != nullptr) {  // not owned: it outlives the batch's runs
      return std::shared_ptr<const WorldModel>(std::shared_ptr<const WorldModel>(), worlds.shared);
    }
    if (worlds.load) return std::make_shared<const WorldModel>(worlds.load(mission));
    WorldLoadReport report;
    return std::make_shared<const WorldModel>(LoadWorld(mission.world_file, report, mission.world_seed));
  };
  if (worlds.cache == nullptr) return std::make_shared<const PreparedWorld>(load());
  std::string key;
  if (worlds.shared != nullptr) {
    key = "shared world " + std::to_string(reinterpret_cast<std::uintptr_t>(worlds.shared));
  } else {
    key = "world seed " + (mission.world_seed ? std::to_string(*mission.world_seed) : std::string("none")) +
          " of " + (worlds.key.empty() ? mission.world_file : worlds.key);
  }
  return worlds.cache->Get(key, load);
}

std::string FlyRun(const MissionConfig& base, std::uint64_t batch_seed, const RunKey& run,
                   const BatchWorlds& worlds, const FlyFunction& fly, bool* collided, bool* failed) {
  MissionConfig mission = base;
  mission.avoidance.law = run.law;
  MissionResult result;
  bool drawn = false;  // MissionForBatchRun succeeded: `mission` holds the run's values
  try {
    mission = MissionForBatchRun(base, batch_seed, run.index, run.law);
    drawn = true;
    if (!fly) {  // RunMission, on the world prepared once for all the runs that fly it
      CheckMissionRunnable(mission);  // a bad mission refused before its world is prepared
      MissionRunOptions options;
      options.time_stages = false;  // a batch reports no stage times (mission_runner.h)
      result = RunMission(mission, *PreparedFor(mission, worlds), options);
    } else if (worlds.shared != nullptr) {
      result = fly(mission, *worlds.shared);
    } else if (worlds.load) {
      result = fly(mission, worlds.load(mission));
    } else {
      WorldLoadReport report;
      const WorldModel world = LoadWorld(mission.world_file, report, mission.world_seed);
      result = fly(mission, world);
    }
  } catch (const std::exception& e) {
    result = MissionResult{};
    result.mission = mission.name;
    result.world = mission.world_file;
    result.seed = BatchRunSeed(batch_seed, run.index);
    result.perception = PerceptionModeName(mission.perception.mode);
    result.goal_enabled = mission.goal.enabled;
    result.min_clearance_m = std::numeric_limits<double>::quiet_NaN();  // nothing was measured
    result.completed = false;
    result.failure = {FailureKind::kException, 0.0, std::string("setup: ") + e.what()};
    result.goal_status = mission.goal.enabled ? GoalStatus::kFailed : GoalStatus::kNoGoal;
  }
  // The telemetry measures (run_metrics.h), before the telemetry is dropped.
  nlohmann::json stuck = nullptr, stuck_time = nullptr;
  double rms_jerk = std::numeric_limits<double>::quiet_NaN();
  try {
    if (mission.goal.enabled && drawn && !result.telemetry.empty()) {  // else null: never flown
      const StuckResult s = DetectStuck(result.telemetry, mission.goal.p_I, mission.goal.radius);
      stuck = s.stuck;
      if (s.stuck) stuck_time = s.time_s;
    }
    rms_jerk = RmsJerk(result.telemetry);
  } catch (const std::invalid_argument&) {
    // Telemetry times that do not increase (the loop logs on control ticks, so never expected):
    // the measures stay null (not measured) rather than ending the batch.
  }
  result.telemetry.clear();
  *collided = result.collided;
  *failed = !result.completed;
  nlohmann::json line = nlohmann::json::parse(MissionSummaryJson(result, -1));
  nlohmann::json out;
  out["index"] = run.index;
  for (auto it = line.begin(); it != line.end(); ++it) out[it.key()] = it.value();
  out["law"] = run.law;  // the run's key (the summary's own "law" is the same for a real flight)
  out["world_seed"] = mission.world_seed ? nlohmann::json(*mission.world_seed) : nlohmann::json(nullptr);
  out["drawn"] = drawn ? DrawnValues(mission) : nlohmann::json(nullptr);  // null: refused draws
  out["stuck"] = stuck;
  out["stuck_time_s"] = stuck_time;
  out["rms_jerk_mps3"] = Finite(rms_jerk);
  return out.dump();
}

// Whether a runs.jsonl line is a failed run (lines of older versions have no "failure").
bool LineFailed(const nlohmann::json& line) {
  const auto it = line.find("failure");
  return (it != line.end() && !it->is_null()) || !line.value("completed", true);
}

}  // namespace

PreparedWorldCache::PreparedWorldCache(std::size_t capacity) : capacity_(std::max<std::size_t>(1, capacity)) {}

std::shared_ptr<const PreparedWorld> PreparedWorldCache::Get(
    const std::string& key, const std::function<std::shared_ptr<const WorldModel>()>& load) {
  std::shared_ptr<Entry> entry;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    recent_.remove(key);
    recent_.push_front(key);
    std::shared_ptr<Entry>& slot = entries_[key];
    if (!slot) slot = std::make_shared<Entry>();
    entry = slot;
    while (recent_.size() > capacity_) {  // the least recently asked for go
      entries_.erase(recent_.back());
      recent_.pop_back();
    }
  }
  // One preparation per entry; the others wait. A throw leaves the flag unset (retried).
  std::call_once(entry->once, [&] {
    entry->prepared = std::make_shared<const PreparedWorld>(load());
    std::lock_guard<std::mutex> lock(mutex_);
    ++built_;
  });
  return entry->prepared;
}

long PreparedWorldCache::built() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return built_;
}

std::string FlyBatchRun(const MissionConfig& base, std::uint64_t batch_seed, const RunKey& run,
                        const BatchWorlds& worlds, const FlyFunction& fly, bool* collided,
                        bool* failed) {
  return FlyRun(base, batch_seed, run, worlds, fly, collided, failed);
}

bool RunLineFailed(const std::string& line) { return LineFailed(nlohmann::json::parse(line)); }

BatchResult RunBatch(const BatchOptions& options,
                     const std::function<void(const BatchProgress&)>& progress) {
  options.Validate();
  // The mission and its variation, checked on run 0 before anything is written.
  const MissionConfig base =
      WithLawOverride(LoadMission(options.mission_path), options.law.value_or(""));
  const std::vector<std::string> laws = BatchLaws(base);
  // Every law, in every perception mode the batch cycles through (runs 0 .. modes-1).
  const long checked = std::min<long>(
      options.runs, std::max<long>(1, static_cast<long>(base.batch.perception_modes.size())));
  try {
    for (long i = 0; i < checked; ++i) {
      for (const std::string& law : laws) {
        CheckMissionRunnable(MissionForBatchRun(base, options.seed, i, law));
      }
    }
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(options.mission_path + ": " + e.what());
  }
  // The telemetry is kept: stuck and jerk are measured on it (run_metrics.h) before it is dropped.
  const FlyFunction& fly = options.fly;  // empty: RunMission on the prepared worlds
  std::unique_ptr<WorldModel> shared_world;
  if (!base.batch.world_seed) {
    WorldLoadReport report;
    shared_world = std::make_unique<WorldModel>(LoadWorld(base.world_file, report, base.world_seed));
  }

  BatchManifest manifest;
  manifest.mission_path = options.mission_path;
  manifest.mission_hash = HashFile(options.mission_path);
  manifest.seed = options.seed;
  manifest.runs = options.runs;
  manifest.laws = laws;
  manifest.shard_index = options.shard_index;
  manifest.shard_count = options.shard_count;
  PrepareDirectory(options, manifest);

  RunsJournal journal((fs::path(options.out_dir) / "runs.jsonl").string(), options.resume);
  BatchResult result;
  result.laws = laws;
  result.torn_lines = journal.loaded().torn_tail ? 1 : 0;
  std::map<RunKey, BatchRun> finished;
  for (const auto& [key, line] : journal.loaded().lines) {
    RequireRunRecord(journal.path(), key.index, key.law, line);
    const nlohmann::json j = nlohmann::json::parse(line);
    if (key.index < 0 || key.index >= options.runs ||
        key.index % options.shard_count != options.shard_index - 1) {
      throw std::runtime_error(journal.path() + ": run " + std::to_string(key.index) +
                               " does not belong to this batch shard");
    }
    if (std::find(laws.begin(), laws.end(), key.law) == laws.end()) {
      throw std::runtime_error(journal.path() + ": run " + std::to_string(key.index) + " flew law \"" +
                               key.law + "\", which this batch does not fly");
    }
    finished[key] = BatchRun{key.index, key.law, j.value("seed", std::uint64_t{0}),
                             j["collided"].get<bool>(), LineFailed(j), line};
  }
  result.resumed = static_cast<long>(finished.size());

  std::vector<RunKey> todo;
  long total = 0;
  for (long i = options.shard_index - 1; i < options.runs; i += options.shard_count) {
    for (const std::string& law : laws) {
      ++total;
      if (!finished.count({i, law})) todo.push_back({i, law});
    }
  }

  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  std::mutex mutex;  // guards `finished` and the progress callback
  BatchProgress state;
  state.total = total;
  state.done = result.resumed;
  for (const auto& [index, run] : finished) {
    state.collisions += run.collided;
    state.failures += run.failed;
  }
  if (progress) progress(state);

  // The worlds prepared once each: the shared one, or the last 2 x jobs world seeds (run i's
  // laws, scheduled together, fly one world).
  PreparedWorldCache cache(2 * static_cast<std::size_t>(options.jobs) + 1);
  BatchWorlds worlds;
  worlds.shared = shared_world.get();
  worlds.cache = &cache;
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism,
                              static_cast<std::size_t>(options.jobs));
  tbb::task_arena arena(options.jobs);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, todo.size(), 1),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                        for (std::size_t k = range.begin(); k != range.end(); ++k) {
                          const RunKey& run = todo[k];
                          bool collided = false, failed = false;
                          const std::string line =
                              FlyRun(base, options.seed, run, worlds, fly, &collided, &failed);
                          journal.Append(line);
                          std::lock_guard<std::mutex> lock(mutex);
                          finished[run] = BatchRun{run.index, run.law,
                                                   BatchRunSeed(options.seed, run.index), collided,
                                                   failed, line};
                          ++state.done;
                          state.collisions += collided;
                          state.failures += failed;
                          state.elapsed_s = std::chrono::duration<double>(
                                                std::chrono::steady_clock::now() - start)
                                                .count();
                          if (progress) progress(state);
                        }
                      });
  });

  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.cpu_s = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  result.peak_rss_mb = PeakRssMb();
  std::vector<std::string> lines;
  for (long i = options.shard_index - 1; i < options.runs; i += options.shard_count) {
    for (const std::string& law : laws) {
      const BatchRun& run = finished.at({i, law});
      result.runs.push_back(run);
      lines.push_back(run.line);
      if (run.collided) result.collided.push_back({i, law});
      if (run.failed) result.failed.push_back({i, law});
    }
  }
  BatchTiming timing{result.wall_s, result.cpu_s, static_cast<long>(todo.size()), result.peak_rss_mb};
  result.summary_json =
      BatchSummaryJson(lines, options.mission_path, options.seed, total, laws, timing);
  WriteFileAtomically((fs::path(options.out_dir) / "summary.json").string(),
                      result.summary_json + "\n");
  return result;
}

}  // namespace hoverguard
