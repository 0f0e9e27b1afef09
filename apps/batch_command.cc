#include "apps/batch_command.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "apps/exit_codes.h"
#include "src/batch/batch_merge.h"
#include "src/batch/batch_report.h"
#include "src/batch/batch_runner.h"
#include "src/batch/batch_summary.h"
#include "src/batch/junit_writer.h"
#include "src/report/batch_replays.h"

namespace hoverguard {
namespace {

struct BatchCommandOptions {
  BatchOptions batch;
  std::string shard = "1/1";
  std::string junit;
  bool assert_no_collision = false;
  bool no_report = false;  // skip DIR/report.html and the replays
};

// A progress bar on a terminal, a plain line every 10% (and at the end) otherwise.
class ProgressPrinter {
 public:
  ProgressPrinter() : tty_(isatty(fileno(stderr)) != 0) {}
  void operator()(const BatchProgress& p) {
    const double rate = p.elapsed_s > 0 ? (p.done - start_done_) / p.elapsed_s : 0.0;
    if (first_) {
      start_done_ = p.done;
      first_ = false;
    }
    const double eta = rate > 0 ? (p.total - p.done) / rate : 0.0;
    if (tty_) {
      const int width = 30;
      const int filled = p.total > 0 ? static_cast<int>(width * p.done / p.total) : width;
      std::fprintf(stderr, "\r[%s%s] %ld/%ld runs, %ld collisions, %ld failures, %.2f runs/s, ETA %.0f s ",
                   std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(),
                   p.done, p.total, p.collisions, p.failures, rate, eta);
      if (p.done == p.total) std::fprintf(stderr, "\n");
    } else {
      const long step = std::max(1L, p.total / 10);
      if (p.done == p.total || p.done / step != last_bucket_) {
        last_bucket_ = p.done / step;
        std::fprintf(stderr, "batch: %ld/%ld runs, %ld collisions, %ld failures, %.2f runs/s, ETA %.0f s\n",
                     p.done, p.total, p.collisions, p.failures, rate, eta);
      }
    }
  }

 private:
  bool tty_;
  bool first_ = true;
  long start_done_ = 0, last_bucket_ = -1;
};

int RunBatchCommand(BatchCommandOptions& o) {
  BatchResult result;
  try {
    ParseShard(o.shard, &o.batch.shard_index, &o.batch.shard_count);
    if (!o.junit.empty()) {  // refuse an unwritable report path before flying anything
      std::FILE* probe = std::fopen((o.junit + ".tmp").c_str(), "w");
      if (probe == nullptr) throw std::invalid_argument("--junit " + o.junit + ": cannot be written");
      std::fclose(probe);
      std::remove((o.junit + ".tmp").c_str());
    }
    ProgressPrinter printer;
    result = RunBatch(o.batch, [&](const BatchProgress& p) { printer(p); });
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return exit_codes::ExitCodeFor(e);
  }
  const nlohmann::json s = nlohmann::json::parse(result.summary_json);
  const nlohmann::json& all = s["all"];
  std::printf("batch of %ld runs (%ld resumed) of %s, seed %llu: %ld collisions, rate %.4f "
              "[95%% CI %.4f, %.4f]; %ld failures, rate %.4f [95%% CI %.4f, %.4f]; min clearance "
              "%s m; %.1f s wall, peak RSS %.0f MB\n",
              static_cast<long>(result.runs.size()), result.resumed, o.batch.mission_path.c_str(),
              static_cast<unsigned long long>(o.batch.seed), all["collisions"].get<long>(),
              all["collision_rate"]["estimate"].get<double>(),
              all["collision_rate"]["ci95_lower"].get<double>(),
              all["collision_rate"]["ci95_upper"].get<double>(), all["failures"].get<long>(),
              all["failure_rate"]["estimate"].get<double>(),
              all["failure_rate"]["ci95_lower"].get<double>(),
              all["failure_rate"]["ci95_upper"].get<double>(),
              all["min_clearance_m"]["min"].dump().c_str(), result.wall_s, result.peak_rss_mb);
  std::printf("%s%s", ByLawTable(result.summary_json).c_str(),
              CollidedAndFailedLines(o.batch, result).c_str());
  if (!o.no_report) {
    try {
      std::vector<std::string> lines;
      for (const BatchRun& run : result.runs) lines.push_back(run.line);
      const BatchReportOutcome report = WriteBatchReport(o.batch, lines);
      std::printf("wrote %s (%zu replays under %s/replays)\n", report.report_path.c_str(),
                  report.replays.size(), o.batch.out_dir.c_str());
      for (const std::string& m : report.mismatches) std::fprintf(stderr, "warning: replay %s\n", m.c_str());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "error: report: %s\n", e.what());
      return exit_codes::ExitCodeFor(e);
    }
  }
  if (!o.junit.empty()) {
    try {
      WriteJUnit(o.junit, "hoverguard batch " + o.batch.mission_path, BatchJUnitCases(o.batch, result));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "error: %s\n", e.what());
      return exit_codes::ExitCodeFor(e);
    }
  }
  if (o.assert_no_collision && (!result.collided.empty() || !result.failed.empty())) {
    std::fprintf(stderr, "error: %zu of %zu runs collided and %zu failed (--assert-no-collision)\n",
                 result.collided.size(), result.runs.size(), result.failed.size());
    return exit_codes::kAssertionFailed;
  }
  return exit_codes::kOk;
}

}  // namespace

void AddBatchCommand(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<BatchCommandOptions>();
  o->batch.out_dir = "out/batch";
  CLI::App* cmd = app.add_subcommand("batch", "Fly many varied runs of a mission (Monte Carlo)");
  cmd->footer(
      "Exit codes: 0 every run done (collisions and failed runs are counted in summary.json); 2 "
      "bad input (nothing written); 3 under --assert-no-collision, a run collided or failed; 5 an "
      "output file could not be written (disk full: the journal keeps every finished run, "
      "--resume completes the batch).");
  cmd->add_option("mission", o->batch.mission_path, "the mission file; its `batch:` section says what varies")
      ->required();
  o->batch.jobs = static_cast<int>(std::max(1L, sysconf(_SC_NPROCESSORS_ONLN)));  // before --jobs shows it
  cmd->add_option("--runs", o->batch.runs, "number of runs")->required()->default_str("");
  cmd->add_option("--jobs", o->batch.jobs, "parallel runs (the default is the number of cores)");
  cmd->add_option("--seed", o->batch.seed, "batch seed S: run i's seed derives from (S, i)");
  cmd->add_option("--law", o->batch.law,
                  "fly every run with this law (replaces avoidance.law and batch.laws)");
  cmd->add_option("--out", o->batch.out_dir, "output directory (must be new or empty, or --resume)");
  cmd->add_flag("--resume", o->batch.resume, "complete the missing runs of the batch in --out");
  cmd->add_flag("--assert-no-collision", o->assert_no_collision,
                "exit 3 when any run collided or failed (diverged, bound_violated, exception)");
  cmd->add_flag("--no-report", o->no_report,
                "do not write DIR/report.html nor re-fly the collided and the five "
                "lowest-clearance runs into DIR/replays/ (3D replays)");
  cmd->add_option("--junit", o->junit, "also write a JUnit XML report, one test case per run");
  cmd->add_option("--shard", o->shard, "run the K-th of M disjoint slices of the runs (K/M)");
  std::error_code error;  // the replay commands name this very binary
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", error);
  o->batch.hoverguard_binary = error ? "hoverguard" : self.string();
  cmd->callback([o, &exit_code] { exit_code = RunBatchCommand(*o); });
}

void AddMergeCommand(CLI::App& app, int& exit_code) {
  auto dirs = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand("merge", "Combine the shards of one batch into one result");
  cmd->footer("Exit codes: 0 merged; 2 bad input (not shards of one batch, missing runs, OUT not "
              "empty: nothing written); 5 an output file could not be written.");
  cmd->add_option("dirs", *dirs, "the shards' output directories")->required();
  cmd->add_option("--out", *out, "the merged batch's directory (new or empty)")->required();
  cmd->callback([dirs, out, &exit_code] {
    try {
      const MergeResult r = MergeShards(*dirs, *out);
      std::printf("merged %zu shards into %s: %ld runs, %ld collisions, %ld failures\n",
                  dirs->size(), out->c_str(), r.runs, r.collisions, r.failures);
      exit_code = exit_codes::kOk;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "error: %s\n", e.what());
      exit_code = exit_codes::ExitCodeFor(e);
    }
  });
}

}  // namespace hoverguard
