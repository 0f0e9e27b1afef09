#include "apps/run_command.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string>

#include "apps/data_paths.h"
#include "apps/exit_codes.h"
#include "src/mission/mission_loader.h"
#include "src/mission/mission_report.h"
#include "src/mission/mission_runner.h"
#include "src/mission/mission_variation.h"
#include "src/report/run_replay.h"
#include "src/world/world_loader.h"

namespace hoverguard {
namespace {

struct RunOptions {
  std::string mission = DefaultMissionPath();
  std::string out_dir = "out/run";
  std::optional<std::uint64_t> seed;
  std::string perception;  // "" keeps the mission's
  std::optional<std::string> law;  // replaces the mission's avoidance.law
  bool assert_no_collision = false;
  std::optional<std::uint64_t> batch_seed;  // with run_index: replay run i of a batch
  std::optional<long> run_index;
  bool replay = false;  // also DIR/replay.html, replay.json and the run's PNG figures
};

// Creates DIR and proves it writable before anything is simulated; returns "" or the reason.
std::string PrepareOutput(const std::string& dir) {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) return dir + ": cannot create directory: " + error.message();
  const std::string probe = dir + "/.hoverguard_write_test";
  {
    std::ofstream out(probe);
    if (!out) return dir + ": directory is not writable";
  }
  std::filesystem::remove(probe, error);
  return "";
}

int Run(const RunOptions& options) {
  MissionConfig mission;
  WorldModel world;
  try {
    mission = LoadMission(options.mission);
    if (options.batch_seed.has_value() != options.run_index.has_value()) {
      throw std::invalid_argument("--batch-seed and --run-index go together (replaying run i of a batch)");
    }
    if (options.batch_seed && options.seed) {
      throw std::invalid_argument("--seed cannot be combined with --batch-seed: the run's seed derives from it");
    }
    if (options.batch_seed) mission = MissionForRun(mission, *options.batch_seed, *options.run_index);
    if (options.seed) mission.seed = *options.seed;
    if (!options.perception.empty()) {
      mission.perception.mode = ParsePerceptionMode("--perception", options.perception);
    }
    if (options.law) {
      if (options.law->empty()) throw std::invalid_argument("--law = \"\": must name a law");
      if (*options.law != mission.avoidance.law) {
        std::fprintf(stderr, "note: flying law %s instead of the mission's %s (its parameters "
                     "for %s are not used)\n", options.law->c_str(), mission.avoidance.law.c_str(),
                     mission.avoidance.law.c_str());
      }
      SelectLaw(mission.avoidance, *options.law);
    }
    CheckMissionRunnable(mission);  // the law's name and parameters, before --out is created
    WorldLoadReport report;
    world = LoadWorld(mission.world_file, report, mission.world_seed);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return exit_codes::kBadInput;
  }
  if (const std::string problem = PrepareOutput(options.out_dir); !problem.empty()) {
    std::fprintf(stderr, "error: --out %s\n", problem.c_str());
    return exit_codes::kBadInput;
  }
  MissionResult result;
  try {
    if (options.replay) {
      const RecordedRun run = FlyRecorded(mission, world);
      result = run.result;
      WriteMissionOutputs(result, options.out_dir);
      WriteRunReplay(options.out_dir, mission, result, world, run.recording);
    } else {
      result = RunMission(mission, world);
      WriteMissionOutputs(result, options.out_dir);
    }
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "error: %s: %s\n", options.mission.c_str(), e.what());
    return exit_codes::kBadInput;
  }
  std::printf("mission \"%s\" in %s, law %s\n%s", result.mission.c_str(),
              mission.world_file.c_str(), mission.avoidance.law.c_str(),
              MissionSummaryText(result).c_str());
  std::printf("wrote %s/telemetry.csv and %s/summary.json\n", options.out_dir.c_str(),
              options.out_dir.c_str());
  if (options.replay) {
    std::printf("wrote %s/replay.html (open it in a browser; offline), replay.json, "
                "run_timeseries.png and run_map.png\n", options.out_dir.c_str());
  }
  if (!result.completed) {
    std::fprintf(stderr, "error: %s: the run failed (%s) at t = %.3f s: %s\n",
                 options.mission.c_str(), FailureKindName(result.failure.kind),
                 result.failure.time, result.failure.message.c_str());
    return exit_codes::kRunFailed;
  }
  if (result.collided && options.assert_no_collision) return exit_codes::kAssertionFailed;
  return exit_codes::kOk;
}

}  // namespace

void AddRunCommand(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<RunOptions>();
  CLI::App* run = app.add_subcommand("run", "Fly one mission and validate it against the ground truth");
  run->footer(
      "Exit codes: 0 a completed run (collided or not); 2 bad input (mission, world, --out); 3 a "
      "collision under --assert-no-collision; 4 a failed run (diverged, bound_violated or "
      "exception: summary.failure), whose summary and telemetry up to the failure are written; 5 an "
      "output file could not be written.");
  run->add_option("mission", options->mission,
                  "the mission file (YAML, schema: " + SchemaPath() + ")");
  run->add_option("--out", options->out_dir, "output directory (created if missing)");
  run->add_option("--seed", options->seed, "overrides the mission's seed");
  run->add_option("--perception", options->perception, "overrides the mission's: lidar or oracle");
  run->add_option("--law", options->law,
                  "overrides the mission's avoidance.law (hua, none, ...): the mission flown "
                  "with another law, from that law's defaults");
  run->add_option("--batch-seed", options->batch_seed,
                  "with --run-index: replay run i of `hoverguard batch --seed S` bit for bit");
  run->add_option("--run-index", options->run_index, "the run of the batch to replay (0-based)")
      ->check(CLI::NonNegativeNumber);
  run->add_flag("--replay", options->replay,
                "also write DIR/replay.html (a self-contained 3D replay with timeline and plots), "
                "DIR/replay.json (`hoverguard replay DIR` rebuilds the page from it) and the "
                "PNG figures run_timeseries.png and run_map.png");
  run->add_flag("--assert-no-collision", options->assert_no_collision,
                "exit with code 3 when the run collided (a failed run exits 4 regardless)");
  run->callback([options, &exit_code] { exit_code = Run(*options); });
}

}  // namespace hoverguard
