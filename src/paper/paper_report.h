#pragma once
// Runs the paper's simulations and writes, for each, DIR/<sim>.csv (the trace), DIR/<sim>.png
// (d and sigma against time, as Figs. 2-5), and DIR/summary.json (per constant-stick phase: eta,
// d at the phase's end, the analytic d_e beside it; and the check of Simulation 3's claim).

#include <string>
#include <vector>

#include "src/paper/paper_simulations.h"
#include "src/paper/phase_analysis.h"

namespace hoverguard {

struct PaperRunReport {
  WallScenario scenario;
  WallSimulationResult result;
  std::vector<PhaseReport> phases;
  double wall_seconds = 0;  // measured wall-clock time of the run (not of writing it)
};

struct PaperSimulationReport {
  PaperSimulation simulation;
  std::vector<PaperRunReport> runs;
};

PaperSimulationReport RunPaperSimulation(const PaperSimulation& simulation,
                                         const FlightStackConfig& stack);

// Simulation 3's claim (Section V): with d0 > 10 m its d(t) equals Fig. 2's.
struct Simulation3Claim {
  std::string run_label;            // the sim3 run compared
  double max_abs_d_difference = 0;  // max_t |d_sim3(t) - d_sim1(t)| [m]
  double max_abs_d_difference_time = 0;
  std::vector<double> d_end_sim1, d_end_sim3;  // per positive-eta phase
};
Simulation3Claim CompareWithSimulation1(const PaperRunReport& sim3_run,
                                        const PaperRunReport& sim1_run);

// Creates out_dir if needed. Throws std::runtime_error naming the path on I/O failure.
void WritePaperOutputs(const std::vector<PaperSimulationReport>& reports,
                       const FlightStackConfig& stack, const std::string& out_dir);

}  // namespace hoverguard
