#include "apps/paper_command.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <stdexcept>
#include <memory>
#include <string>
#include <vector>

#include <spdlog/spdlog.h>

#include "apps/exit_codes.h"
#include "control/parameter_checks.h"
#include "src/paper/paper_report.h"

namespace hoverguard {
namespace {

struct PaperOptions {
  std::string which = "all";
  std::string out_dir;
  bool true_force = false;
  double dt = 1e-3;
};

int RunPaper(const PaperOptions& options) {
  RequirePositive("--dt", options.dt);
  FlightStackConfig stack = PaperFlightStack();
  stack.use_true_external_force = options.true_force;
  stack.dt = options.dt;
  stack.log_interval = std::max(stack.log_interval, options.dt);
  stack.Validate();
  // Fail before simulating when the output cannot be written.
  std::error_code error;
  std::filesystem::create_directories(options.out_dir, error);
  if (error) {
    throw std::runtime_error(options.out_dir + ": cannot create directory: " + error.message());
  }

  std::vector<std::string> ids;
  if (options.which == "all") ids = PaperSimulationIds();
  else ids = {options.which};

  std::vector<PaperSimulationReport> reports;
  const auto start = std::chrono::steady_clock::now();
  for (const std::string& id : ids) {
    reports.push_back(RunPaperSimulation(MakePaperSimulation(id), stack));
    for (const PaperRunReport& run : reports.back().runs) {
      spdlog::info("{} {}: min d = {:.3f} m at t = {:.2f} s, {:.1f} ms", id, run.scenario.label,
                   run.result.min_d, run.result.min_d_time, 1e3 * run.wall_seconds);
      for (const PhaseReport& phase : run.phases) {
        if (phase.eta > 0) {
          spdlog::info("    eta = {:>4.1f} m/s: d(t = {:>3.0f} s) = {:.3f} m, {} = {:.3f} m ({:+.2f}%)",
                       phase.eta, phase.t_end, phase.d_end, phase.analytic_formula,
                       phase.d_analytic, 100.0 * phase.relative_error);
        }
      }
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  WritePaperOutputs(reports, stack, options.out_dir);
  spdlog::info("simulated in {:.3f} s; wrote {}/summary.json, <sim>.csv and <sim>.png", seconds,
               options.out_dir);
  return exit_codes::kOk;
}

}  // namespace

void AddPaperCommand(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<PaperOptions>();
  CLI::App* paper = app.add_subcommand("paper", "Reproduce the simulations of Section V");
  paper->add_option("simulation", options->which, "sim1, sim2a, sim2b, sim3 or all")
      ->check(CLI::IsMember({"sim1", "sim2a", "sim2b", "sim3", "all"}));
  paper->add_option("--out", options->out_dir, "output directory (created if missing)")
      ->required();
  paper->add_flag("--true-force", options->true_force,
                  "give the controller the true F_e instead of the observer's estimate");
  paper->add_option("--dt", options->dt, "dynamics and control step [s]");
  paper->callback([options, &exit_code] { exit_code = RunPaper(*options); });
}

}  // namespace hoverguard
