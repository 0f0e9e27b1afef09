#include "src/paper/paper_report.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "control/section_v_pilot.h"
#include "src/output/csv_writer.h"
#include "src/output/figure_writer.h"

namespace hoverguard {
namespace {

// NaN is not JSON: write null instead.
nlohmann::json Number(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

void WriteTraceCsv(const PaperSimulationReport& report, const std::string& path) {
  CsvWriter csv(path, {"run", "d0", "t", "d", "sigma", "sigma_dot", "sigma_ddot", "eta",
                       "detected", "stick_x", "xdot_xi_x", "xdot_r_x", "x", "y", "z", "xdot",
                       "ydot", "zdot", "roll", "pitch", "yaw", "thrust", "wx", "wy", "wz",
                       "gamma_norm", "Fe_hat_x", "Fe_hat_z"});
  for (std::size_t r = 0; r < report.runs.size(); ++r) {
    const PaperRunReport& run = report.runs[r];
    const double d0 = run.scenario.wall.Distance(run.scenario.p0_I);
    for (const TraceSample& s : run.result.trace) {
      csv.WriteRow({static_cast<double>(r), d0, s.t, s.d, s.sigma, s.sigma_dot, s.sigma_ddot,
                    s.eta, s.detected ? 1.0 : 0.0, s.stick_I.x(), s.xdot_xi_I.x(),
                    s.xdot_r_I.x(), s.p_I.x(), s.p_I.y(), s.p_I.z(), s.xdot_I.x(), s.xdot_I.y(),
                    s.xdot_I.z(), s.euler_rpy.x(), s.euler_rpy.y(), s.euler_rpy.z(), s.thrust,
                    s.w_B.x(), s.w_B.y(), s.w_B.z(), s.gamma_norm, s.F_hat_I.x(),
                    s.F_hat_I.z()});
    }
  }
  csv.Close();
}

void WriteFigure(const PaperSimulationReport& report, const std::string& path) {
  Figure figure;
  figure.title = report.simulation.title;
  figure.x_label = "t [s]";
  PlotPanel d_panel{"d [m]", {}, {}}, sigma_panel{"sigma [m/s]", {}, {}};
  for (const PaperRunReport& run : report.runs) {
    PlotSeries d{run.scenario.label, {}, {}}, sigma{run.scenario.label, {}, {}};
    for (const TraceSample& s : run.result.trace) {
      d.x.push_back(s.t);
      d.y.push_back(s.d);
      sigma.x.push_back(s.t);
      sigma.y.push_back(s.sigma);
    }
    d_panel.series.push_back(std::move(d));
    sigma_panel.series.push_back(std::move(sigma));
    if (report.runs.size() == 1) {
      for (const PhaseReport& phase : run.phases) {
        if (phase.eta > 0) d_panel.reference_levels.push_back(phase.d_analytic);
      }
    }
  }
  figure.panels = {d_panel, sigma_panel};
  WriteFigurePng(figure, path);
}

nlohmann::json RunJson(const PaperRunReport& run) {
  const WallScenario& s = run.scenario;
  const WallSimulationResult& r = run.result;
  nlohmann::json phases = nlohmann::json::array();
  for (const PhaseReport& p : run.phases) {
    phases.push_back({{"t_begin", p.t_begin}, {"t_end", p.t_end}, {"eta", p.eta},
                      {"d_end", p.d_end}, {"d_analytic", Number(p.d_analytic)},
                      {"analytic_formula", p.analytic_formula},
                      {"relative_error", Number(p.relative_error)},
                      {"d_min_last_quarter", p.d_min_last_quarter},
                      {"d_max_last_quarter", p.d_max_last_quarter},
                      {"sigma_end", p.sigma_end},
                      {"velocity_error_end", p.velocity_error_end}});
  }
  return {{"label", s.label},
          {"d0", s.wall.Distance(s.p0_I)},
          {"sigma_mode", SigmaModeName(s.sigma.mode)},
          {"kappa", s.sigma.kappa},
          {"chi", {{"kappa_star", s.chi.kappa_star}, {"d_star", s.chi.d_star}}},
          {"measured", {{"d_dot", s.measure_d_dot}, {"d_ddot", s.measure_d_ddot}}},
          {"detection_range", s.detection_range},
          {"first_detection", {{"t", r.first_detection_time}, {"d", r.first_detection_d}}},
          {"min_d", r.min_d},
          {"min_d_time", r.min_d_time},
          {"finite", r.finite},
          {"guard_ticks", {{"gamma", r.gamma_guard_steps}, {"attitude", r.attitude_guard_steps}}},
          {"saturated_ticks",
           {{"thrust", r.thrust_saturated_steps}, {"rate", r.rate_saturated_steps}}},
          {"dynamics_steps", r.steps},
          {"wall_seconds", run.wall_seconds},
          {"phases", phases}};
}

nlohmann::json ClaimJson(const Simulation3Claim& claim) {
  return {{"run", claim.run_label},
          {"max_abs_d_difference_vs_sim1", claim.max_abs_d_difference},
          {"at_t", claim.max_abs_d_difference_time},
          {"d_end_sim1", claim.d_end_sim1},
          {"d_end_sim3", claim.d_end_sim3}};
}

}  // namespace

PaperSimulationReport RunPaperSimulation(const PaperSimulation& simulation,
                                         const FlightStackConfig& stack) {
  PaperSimulationReport report;
  report.simulation = simulation;
  for (const WallScenario& scenario : simulation.runs) {
    PaperRunReport run;
    run.scenario = scenario;
    const auto start = std::chrono::steady_clock::now();
    run.result = RunWallSimulation(scenario, stack, SectionVStick);
    run.wall_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    run.phases = AnalyzePhases(scenario, run.result, SectionVConstantPhases(scenario.duration));
    report.runs.push_back(std::move(run));
  }
  return report;
}

Simulation3Claim CompareWithSimulation1(const PaperRunReport& sim3_run,
                                        const PaperRunReport& sim1_run) {
  Simulation3Claim claim;
  claim.run_label = sim3_run.scenario.label;
  const auto& a = sim3_run.result.trace;
  const auto& b = sim1_run.result.trace;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    const double difference = std::abs(a[i].d - b[i].d);
    if (difference > claim.max_abs_d_difference) {
      claim.max_abs_d_difference = difference;
      claim.max_abs_d_difference_time = a[i].t;
    }
  }
  for (std::size_t i = 0; i < std::min(sim1_run.phases.size(), sim3_run.phases.size()); ++i) {
    if (sim1_run.phases[i].eta <= 0) continue;
    claim.d_end_sim1.push_back(sim1_run.phases[i].d_end);
    claim.d_end_sim3.push_back(sim3_run.phases[i].d_end);
  }
  return claim;
}

void WritePaperOutputs(const std::vector<PaperSimulationReport>& reports,
                       const FlightStackConfig& stack, const std::string& out_dir) {
  std::error_code error;
  std::filesystem::create_directories(out_dir, error);
  if (error) throw std::runtime_error(out_dir + ": cannot create directory: " + error.message());

  nlohmann::json summary;
  summary["stack"] = {{"dt", stack.dt},
                      {"control_decimation", stack.control_decimation},
                      {"use_true_external_force", stack.use_true_external_force},
                      {"observer_bandwidth", stack.observer.bandwidth},
                      {"reference_filter_bandwidth", stack.reference_filter.bandwidth},
                      {"actuator_limits", stack.vehicle.limits.enabled},
                      {"controller",
                       {{"k1", stack.controller.k1}, {"k2", stack.controller.k2},
                        {"k3", stack.controller.k3}, {"alpha", stack.controller.alpha},
                        {"beta", stack.controller.beta}}}};
  const PaperRunReport* sim1 = nullptr;
  PaperSimulationReport sim1_reference;  // run only when sim3 is written without sim1
  for (const PaperSimulationReport& report : reports) {
    const std::string base = out_dir + "/" + report.simulation.id;
    WriteTraceCsv(report, base + ".csv");
    WriteFigure(report, base + ".png");
    nlohmann::json runs = nlohmann::json::array();
    for (const PaperRunReport& run : report.runs) runs.push_back(RunJson(run));
    summary["simulations"][report.simulation.id] = {{"title", report.simulation.title},
                                                    {"runs", runs}};
    if (report.simulation.id == "sim1") sim1 = &report.runs.front();
  }
  for (const PaperSimulationReport& report : reports) {
    if (report.simulation.id != "sim3") continue;
    if (sim1 == nullptr) {  // the claim needs Simulation 1 beside it
      sim1_reference = RunPaperSimulation(MakePaperSimulation("sim1"), stack);
      sim1 = &sim1_reference.runs.front();
    }
    nlohmann::json claims = nlohmann::json::array();
    for (const PaperRunReport& run : report.runs) {
      if (run.scenario.wall.Distance(run.scenario.p0_I) > run.scenario.detection_range) {
        claims.push_back(ClaimJson(CompareWithSimulation1(run, *sim1)));
      }
    }
    summary["sim3_claim"] = {
        {"claim", "with d0 > 10 m, Simulation 3's d(t) equals Fig. 2's (Simulation 1)"},
        {"comparisons", claims}};
  }

  const std::string path = out_dir + "/summary.json";
  std::ofstream out(path);
  out << summary.dump(2) << '\n';
  out.close();
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace hoverguard
