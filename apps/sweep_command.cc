#include "apps/sweep_command.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "apps/exit_codes.h"
#include "src/batch/batch_runner.h"
#include "src/batch/sweep_runner.h"
#include "src/report/sweep_replays.h"

namespace hoverguard {
namespace {

struct SweepCommandOptions {
  SweepOptions sweep;
  std::string shard = "1/1";
  bool no_attribution = false;
  bool no_report = false;  // skip DIR/report.html and the replays
};

void PrintResult(const SweepResult& r) {
  std::printf("sweep of %ld cells x %zu laws: %ld runs (%ld resumed, %ld flown in %.1f s, %.1f "
              "runs/s), %ld collisions, %ld failures\n",
              r.plan.grid.CellCount(), r.plan.grid.laws.size(), r.runs, r.resumed, r.runs_flown,
              r.wall_s, r.wall_s > 0 ? r.runs_flown / r.wall_s : 0.0, r.collisions, r.failures);
  if (!r.critical_text.empty()) {
    std::printf("critical speeds (logistic fit, 95%% bootstrap interval; collision rate 1%% and "
                "50%%):\n%s",
                r.critical_text.c_str());
  }
}

// SweepOptions::report: DIR/report.html and its replays (src/report/sweep_replays.h).
void WriteReportAndSay(const SweepOptions& options, const SweepPlan& plan,
                       const std::string& envelope_json, const std::map<RunKey, std::string>& lines) {
  const SweepReportOutcome report = WriteSweepReport(options, plan, envelope_json, lines);
  std::printf("wrote %s (%zu replays under %s/replays)\n", report.report_path.c_str(),
              report.replays.size(), options.out_dir.c_str());
  for (const std::string& m : report.mismatches) std::fprintf(stderr, "warning: replay %s\n", m.c_str());
}

}  // namespace

void AddSweepCommand(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<SweepCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "sweep", "Fly a grid of paired batches (speed, density, d*, kappa*, lidar, wind, perception, "
               "law) and write the safety envelope");
  cmd->footer("Exit codes: 0 every run done (collisions are counted in envelope.csv); 2 bad input "
              "(nothing written).");
  cmd->add_option("mission", o->sweep.mission_path,
                  "the mission file; its `sweep:` section (and --vary) give the grid")
      ->required();
  cmd->add_option("--runs", o->sweep.runs, "runs per cell and law")->required();
  cmd->add_option("--out", o->sweep.out_dir, "output directory (new or empty, or --resume)")->required();
  cmd->add_option("--vary", o->sweep.vary,
                  "FIELD=A,B,C or FIELD=START:STOP:STEP (repeatable; replaces the file's axis)")
      ->allow_extra_args(false);  // one FIELD=VALUES per --vary: a positional after it stays one
  o->sweep.jobs = static_cast<int>(std::max(1L, sysconf(_SC_NPROCESSORS_ONLN)));
  cmd->add_option("--jobs", o->sweep.jobs, "parallel runs (default: the number of cores)");
  cmd->add_option("--seed", o->sweep.seed, "sweep seed S: run i of every cell derives from (S, i)");
  cmd->add_flag("--resume", o->sweep.resume, "complete the missing runs of the sweep in --out");
  cmd->add_option("--shard", o->shard, "fly the K-th of M disjoint slices of the run indices (K/M)");
  cmd->add_flag("--force", o->sweep.force, "allow a grid of more than 10^6 runs");
  cmd->add_option("--bootstrap", o->sweep.bootstrap, "bootstrap refits per critical speed (1000)");
  cmd->add_flag("--no-attribution", o->no_attribution,
                "do not re-fly collided lidar runs with oracle perception");
  cmd->add_flag("--no-report", o->no_report,
                "do not write DIR/report.html and the replays of each curve's first collision");
  cmd->callback([o, &exit_code] {
    SweepResult result;
    try {
      ParseShard(o->shard, &o->sweep.shard_index, &o->sweep.shard_count);
      o->sweep.attribute = !o->no_attribution;
      if (!o->no_report) o->sweep.report = WriteReportAndSay;
      result = RunSweep(o->sweep, [](const SweepProgress& p) {
        const long step = std::max(1L, p.total / 10);
        if (p.done == p.total || p.done % step == 0) {
          std::fprintf(stderr, "sweep: %ld/%ld runs, %ld collisions, %ld failures, %.0f s\n", p.done,
                       p.total, p.collisions, p.failures, p.elapsed_s);
        }
      });
    } catch (const std::exception& e) {
      std::fprintf(stderr, "error: %s\n", e.what());
      exit_code = exit_codes::ExitCodeFor(e);
      return;
    }
    PrintResult(result);
    exit_code = exit_codes::kOk;
  });

  auto dirs = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>();
  auto bootstrap = std::make_shared<int>(1000);
  CLI::App* merge = app.add_subcommand("sweep-merge", "Combine the shards of one sweep");
  merge->add_option("dirs", *dirs, "the shards' output directories")->required();
  merge->add_option("--out", *out, "the merged sweep's directory (new or empty)")->required();
  merge->add_option("--bootstrap", *bootstrap, "bootstrap refits per critical speed (1000)");
  auto no_report = std::make_shared<bool>(false);
  merge->add_flag("--no-report", *no_report,
                  "do not write DIR/report.html and the replays of each curve's first collision");
  merge->callback([dirs, out, bootstrap, no_report, &exit_code] {
    try {
      PrintResult(MergeSweepShards(*dirs, *out, *bootstrap,
                                   *no_report ? decltype(SweepOptions::report){} : WriteReportAndSay));
      exit_code = exit_codes::kOk;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "error: %s\n", e.what());
      exit_code = exit_codes::ExitCodeFor(e);
    }
  });
}

}  // namespace hoverguard
