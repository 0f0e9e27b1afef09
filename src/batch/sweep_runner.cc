#include "src/batch/sweep_runner.h"

#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "src/batch/batch_manifest.h"
#include "src/batch/envelope_table.h"
#include "src/batch/runs_journal.h"
#include "src/mission/mission_loader.h"
#include "src/mission/mission_runner.h"
#include "src/mission/mission_variation.h"
#include "src/output/atomic_file.h"
#include "src/output/job_directory.h"
#include "src/world/world_loader.h"

namespace hoverguard {
namespace fs = std::filesystem;

void SweepOptions::Validate() const {
  if (runs < 1) throw SweepInputError("--runs = " + std::to_string(runs) + ": must be >= 1");
  if (jobs < 1) throw SweepInputError("--jobs = " + std::to_string(jobs) + ": must be >= 1");
  if (bootstrap < 1) throw SweepInputError("--bootstrap = " + std::to_string(bootstrap) + ": must be >= 1");
  if (shard_count < 1 || shard_index < 1 || shard_index > shard_count) {
    throw SweepInputError("--shard = " + std::to_string(shard_index) + "/" +
                          std::to_string(shard_count) + ": must be K/M with 1 <= K <= M");
  }
  if (out_dir.empty()) throw SweepInputError("--out: must name a directory");
}

SweepPlan PlanSweep(const SweepOptions& options) {
  options.Validate();
  std::ifstream in(options.mission_path, std::ios::binary);
  if (!in) LoadMission(options.mission_path);  // throws the loader's own message
  std::stringstream text;
  text << in.rdbuf();
  const SweepMissionText split = SplitSweepSection(text.str(), options.mission_path);
  const fs::path dir = fs::path(options.mission_path).parent_path();
  SweepPlan plan;
  plan.base = LoadMissionFromString(split.mission_yaml, options.mission_path,
                                    dir.empty() ? "." : dir.string());
  std::vector<SweepAxis> vary;
  for (const std::string& v : options.vary) vary.push_back(ParseVary(v));
  plan.grid = MakeSweepGrid(plan.base, split.axes, vary);
  const long cells = plan.grid.CellCount();
  plan.total_runs = cells * options.runs * static_cast<long>(plan.grid.laws.size());
  if (plan.total_runs > kMaxSweepRuns && !options.force) {
    throw SweepInputError(options.mission_path + ": the sweep has " + std::to_string(cells) +
                          " cells x " + std::to_string(options.runs) + " runs x " +
                          std::to_string(plan.grid.laws.size()) + " laws = " +
                          std::to_string(plan.total_runs) + " runs, over " +
                          std::to_string(kMaxSweepRuns) + ": give --force to fly it");
  }
  for (long c = 0; c < cells; ++c) {
    plan.cells.push_back(CellMission(plan.base, plan.grid, c));
    plan.world_yaml.push_back(CellWorldYaml(plan.base, plan.grid, c));
    const MissionConfig& m = plan.cells.back();
    plan.v_lim_mps.push_back(MaxSafeStickSpeed(ResolveBrakingEnvelope(m), SensingRange(m)));
    // Every law in every perception mode the cell cycles through, before anything is written.
    const long checked = std::min<long>(
        options.runs, std::max<long>(1, static_cast<long>(m.batch.perception_modes.size())));
    for (long i = 0; i < checked; ++i) {
      for (const std::string& law : plan.grid.laws) {
        try {
          CheckMissionRunnable(MissionForBatchRun(m, options.seed, i, law));
        } catch (const std::invalid_argument& e) {
          std::string values;
          for (const auto& [field, value] : plan.grid.CellValues(c)) {
            values += (values.empty() ? "" : ", ") + field + " = " + value;
          }
          throw SweepInputError(options.mission_path + ": sweep cell " + std::to_string(c) + " (" +
                                values + "), law " + law + ": " + e.what());
        }
      }
    }
  }
  return plan;
}

namespace {

std::string ManifestJson(const SweepOptions& options, const SweepPlan& plan) {
  nlohmann::json j;
  j["kind"] = "hoverguard sweep";
  j["mission_path"] = options.mission_path;
  j["mission_hash"] = HashFile(options.mission_path);
  j["vary"] = options.vary;
  j["seed"] = options.seed;
  j["runs"] = options.runs;
  j["laws"] = plan.grid.laws;
  nlohmann::json axes = nlohmann::json::array();
  for (const SweepAxis& a : plan.grid.axes) axes.push_back({{"field", a.field}, {"values", a.values}});
  j["grid"] = axes;
  j["cells"] = plan.grid.CellCount();
  j["shard_index"] = options.shard_index;
  j["shard_count"] = options.shard_count;
  return j.dump(2) + "\n";
}

nlohmann::json ReadSweepManifest(const std::string& dir) {
  const std::string path = (fs::path(dir) / "sweep.json").string();
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot be read (not a sweep's directory)");
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (!j.is_object() || j.value("kind", "") != "hoverguard sweep") {
    throw std::runtime_error(path + ": not a sweep manifest");
  }
  return j;
}

// The manifest without its shard index: what every shard of one sweep shares.
nlohmann::json SameSweep(nlohmann::json j) {
  j.erase("shard_index");
  return j;
}

void PrepareDirectory(const SweepOptions& options, const std::string& manifest) {
  if (PrepareJobDirectory(options.out_dir, "sweep.json", options.resume, "sweep")) {
    const nlohmann::json found = ReadSweepManifest(options.out_dir);
    if (found != nlohmann::json::parse(manifest)) {
      throw std::runtime_error(options.out_dir +
                               ": --resume: the directory holds another sweep (its sweep.json "
                               "differs: mission content, --vary, seed, runs, grid or shard)");
    }
    return;
  }
  WriteFileAtomically((fs::path(options.out_dir) / "sweep.json").string(), manifest);
}

EnvelopeInput MakeEnvelopeInput(const SweepOptions& options, const SweepPlan& plan) {
  EnvelopeInput input;
  input.grid = &plan.grid;
  input.v_lim_mps = plan.v_lim_mps;
  input.mission_path = options.mission_path;
  input.seed = options.seed;
  input.runs_per_cell = options.runs;
  input.bootstrap = options.bootstrap;
  return input;
}

void Finish(const SweepOptions& options, const std::map<RunKey, std::string>& lines,
            SweepResult* result) {
  const EnvelopeInput input = MakeEnvelopeInput(options, result->plan);
  const Envelope envelope = BuildEnvelope(input, lines);
  WriteEnvelope(options.out_dir, input, envelope);
  result->envelope_csv = envelope.csv;
  result->envelope_json = envelope.json;
  result->critical_text = envelope.text;
  if (options.report) options.report(options, result->plan, envelope.json, lines);
  result->runs = static_cast<long>(lines.size());
  for (const auto& [key, line] : lines) {
    const nlohmann::json j = nlohmann::json::parse(line);
    result->collisions += j["collided"].get<bool>();
    result->failures += RunLineFailed(line);
  }
}

}  // namespace

WorldModel LoadSweepCellWorld(const SweepPlan& plan, long cell, const MissionConfig& run) {
  const std::optional<std::string>& yaml = plan.world_yaml.at(static_cast<std::size_t>(cell));
  if (!yaml) {
    WorldLoadReport report;
    return LoadWorld(run.world_file, report, run.world_seed);
  }
  const std::string base_dir = fs::path(run.world_file).parent_path().string();
  return LoadWorldFromString(*yaml, run.world_file + " (sweep cell " + std::to_string(cell) + ")",
                             base_dir.empty() ? "." : base_dir, nullptr, run.world_seed);
}

SweepResult RunSweep(const SweepOptions& options,
                     const std::function<void(const SweepProgress&)>& progress) {
  SweepResult result;
  result.plan = PlanSweep(options);
  const SweepPlan& plan = result.plan;
  const SweepGrid& grid = plan.grid;
  const long cells = grid.CellCount();
  const FlyFunction& fly = options.fly;  // empty: RunMission on the prepared worlds
  // Worlds: one per distinct cell world when the runs share it (no batch.world_seed), else each
  // run loads its own (its world seed), from the cell's world text.
  std::map<std::string, std::shared_ptr<const WorldModel>> shared_by_text;
  std::vector<std::shared_ptr<const WorldModel>> shared(static_cast<std::size_t>(cells));
  std::vector<BatchWorlds> worlds(static_cast<std::size_t>(cells));
  for (long c = 0; c < cells; ++c) {
    const MissionConfig& m = plan.cells[c];
    auto load = [&plan, c](const MissionConfig& run) { return LoadSweepCellWorld(plan, c, run); };
    const std::string key = plan.world_yaml[c].value_or("");
    if (m.batch.world_seed) {
      worlds[c].load = load;
      // Cells of the same world text fly the same world at index i (its world seed): one key.
      worlds[c].key = (plan.world_yaml[c] ? "text " : "file ") + m.world_file + "\n" + key;
    } else {
      if (!shared_by_text.count(key)) shared_by_text[key] = std::make_shared<WorldModel>(load(m));
      shared[c] = shared_by_text[key];
      worlds[c].shared = shared[c].get();
    }
  }
  // The worlds prepared once each (PreparedWorldCache): every shared world, and the world seeds of
  // the last 2 x jobs indices in flight (the runs are scheduled index-major, so all the cells and
  // laws of index i, flying the same worlds, come together).
  std::set<std::string> texts;  // distinct cell worlds
  for (long c = 0; c < cells; ++c) texts.insert(plan.world_yaml[c].value_or(""));
  PreparedWorldCache cache(shared_by_text.size() + 2 * static_cast<std::size_t>(options.jobs) * texts.size());
  for (BatchWorlds& w : worlds) w.cache = &cache;

  PrepareDirectory(options, ManifestJson(options, plan));
  RunsJournal journal((fs::path(options.out_dir) / "runs.jsonl").string(), options.resume);
  result.torn_lines = journal.loaded().torn_tail ? 1 : 0;
  std::map<RunKey, std::string> finished;
  SweepProgress state;
  for (const auto& [key, line] : journal.loaded().lines) {
    if (key.cell < 0 || key.cell >= cells || key.index < 0 || key.index >= options.runs ||
        key.index % options.shard_count != options.shard_index - 1 ||
        std::find(grid.laws.begin(), grid.laws.end(), key.law) == grid.laws.end()) {
      throw std::runtime_error(journal.path() + ": run (cell " + std::to_string(key.cell) +
                               ", index " + std::to_string(key.index) + ", law " + key.law +
                               ") does not belong to this sweep shard");
    }
    finished[key] = line;
    state.collisions += nlohmann::json::parse(line)["collided"].get<bool>();
    state.failures += RunLineFailed(line);
  }
  result.resumed = static_cast<long>(finished.size());
  std::vector<RunKey> todo;  // index outermost: an interrupted sweep has every cell partly done
  for (long i = options.shard_index - 1; i < options.runs; i += options.shard_count) {
    for (long c = 0; c < cells; ++c) {
      for (const std::string& law : grid.laws) {
        ++state.total;
        RunKey key{i, law, c};
        if (!finished.count(key)) todo.push_back(key);
      }
    }
  }
  state.done = result.resumed;
  if (progress) progress(state);

  // The cells' missions flown with oracle perception, for the attribution of collisions.
  std::vector<MissionConfig> oracle_cells = plan.cells;
  for (MissionConfig& m : oracle_cells) {
    m.perception.mode = PerceptionMode::kOracle;
    m.batch.perception_modes.clear();
  }

  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  std::mutex mutex;
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism,
                              static_cast<std::size_t>(options.jobs));
  tbb::task_arena arena(options.jobs);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, todo.size(), 1),
                      [&](const tbb::blocked_range<std::size_t>& range) {
      for (std::size_t k = range.begin(); k != range.end(); ++k) {
        const RunKey& run = todo[k];
        const std::size_t c = static_cast<std::size_t>(run.cell);
        bool collided = false, failed = false;
        nlohmann::json line = nlohmann::json::parse(FlyBatchRun(
            plan.cells[c], options.seed, run, worlds[c], fly, &collided, &failed));
        line["cell"] = run.cell;
        nlohmann::json swept = nlohmann::json::object();
        for (std::size_t a = 0; a < grid.axes.size(); ++a) {
          const std::size_t v = grid.ValueIndex(run.cell, a);
          swept[grid.axes[a].field] = grid.axes[a].numbers.empty()
                                          ? nlohmann::json(grid.axes[a].values[v])
                                          : nlohmann::json(grid.axes[a].numbers[v]);
        }
        line["swept"] = swept;
        nlohmann::json attribution = nullptr;
        if (collided) {
          bool oracle_collided = true;
          if (line.value("perception_mode", "") == "lidar" && options.attribute) {
            bool refly_failed = false;
            FlyBatchRun(oracle_cells[c], options.seed, run, worlds[c], fly,
                        &oracle_collided, &refly_failed);
          }
          attribution = {{"oracle_collided", oracle_collided},
                         {"failed", oracle_collided ? "control" : "perception"}};
          if (line.value("perception_mode", "") == "lidar" && !options.attribute) attribution = nullptr;
        }
        line["attribution"] = attribution;
        const std::string text = line.dump();
        journal.Append(text);
        std::lock_guard<std::mutex> lock(mutex);
        finished[run] = text;
        ++state.done;
        state.collisions += collided;
        state.failures += failed;
        state.elapsed_s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (progress) progress(state);
      }
    });
  });
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.cpu_s = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  result.runs_flown = static_cast<long>(todo.size());
  Finish(options, finished, &result);
  return result;
}

SweepResult MergeSweepShards(const std::vector<std::string>& shard_dirs, const std::string& out_dir,
                             int bootstrap, const decltype(SweepOptions::report)& report) {
  if (shard_dirs.empty()) throw std::runtime_error("sweep merge: no shard directory given");
  std::vector<nlohmann::json> manifests;
  for (const std::string& dir : shard_dirs) manifests.push_back(ReadSweepManifest(dir));
  const nlohmann::json& first = manifests.front();
  const int count = first.value("shard_count", 1);
  std::set<int> shards;
  for (std::size_t i = 0; i < manifests.size(); ++i) {
    if (SameSweep(manifests[i]) != SameSweep(first)) {
      throw std::runtime_error("sweep merge: " + shard_dirs[i] + " holds another sweep than " +
                               shard_dirs[0]);
    }
    if (!shards.insert(manifests[i].value("shard_index", 1)).second) {
      throw std::runtime_error("sweep merge: shard " + std::to_string(manifests[i].value("shard_index", 1)) +
                               "/" + std::to_string(count) + " given twice (" + shard_dirs[i] + ")");
    }
  }
  for (int k = 1; k <= count; ++k) {
    if (!shards.count(k)) {
      throw std::runtime_error("sweep merge: shard " + std::to_string(k) + "/" + std::to_string(count) +
                               " is missing");
    }
  }
  SweepOptions options;
  options.mission_path = first["mission_path"].get<std::string>();
  options.vary = first["vary"].get<std::vector<std::string>>();
  options.seed = first["seed"].get<std::uint64_t>();
  options.runs = first["runs"].get<long>();
  options.out_dir = out_dir;
  options.bootstrap = bootstrap;
  options.report = report;
  SweepResult result;
  result.plan = PlanSweep(options);
  if (HashFile(options.mission_path) != first["mission_hash"].get<std::string>()) {
    throw std::runtime_error("sweep merge: " + options.mission_path +
                             " changed since the shards were flown (its content hash differs)");
  }
  std::map<RunKey, std::string> lines;
  for (const std::string& dir : shard_dirs) {
    const std::string journal = (fs::path(dir) / "runs.jsonl").string();
    const JournalLoad load = ReadJournal(journal);
    for (const auto& [key, line] : load.lines) lines[key] = line;
  }
  const long cells = result.plan.grid.CellCount();
  for (long c = 0; c < cells; ++c) {
    for (long i = 0; i < options.runs; ++i) {
      for (const std::string& law : result.plan.grid.laws) {
        if (!lines.count({i, law, c})) {
          throw std::runtime_error("sweep merge: run (cell " + std::to_string(c) + ", index " +
                                   std::to_string(i) + ", law " + law +
                                   ") is missing: finish its shard with --resume");
        }
      }
    }
  }
  if (static_cast<long>(lines.size()) != result.plan.total_runs) {
    throw std::runtime_error("sweep merge: the shards hold runs of another sweep");
  }
  std::error_code error;
  if (fs::exists(out_dir, error) && !fs::is_empty(out_dir, error)) {
    throw std::runtime_error("sweep merge: --out " + out_dir + ": not empty");
  }
  fs::create_directories(out_dir, error);
  if (error) throw std::runtime_error("sweep merge: --out " + out_dir + ": " + error.message());
  std::string text;
  for (const auto& [key, line] : lines) text += line + "\n";
  WriteFileAtomically((fs::path(out_dir) / "runs.jsonl").string(), text);
  nlohmann::json merged = first;
  merged["shard_index"] = 1;
  merged["shard_count"] = 1;
  WriteFileAtomically((fs::path(out_dir) / "sweep.json").string(), merged.dump(2) + "\n");
  Finish(options, lines, &result);
  return result;
}

}  // namespace hoverguard
