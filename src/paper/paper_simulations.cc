#include "src/paper/paper_simulations.h"

#include <cstdio>
#include <stdexcept>

namespace hoverguard {
namespace {

WallScenario SectionVScenario(const std::string& label, double d0) {
  WallScenario s;
  s.label = label;
  s.p0_I = Eigen::Vector3d(-d0, 0.0, 0.0);
  s.duration = 100.0;
  s.detection_range = 10.0;
  return s;
}

std::string Label(const char* prefix, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%s%g", prefix, value);
  return buffer;
}

}  // namespace

const std::vector<std::string>& PaperSimulationIds() {
  static const std::vector<std::string> ids = {"sim1", "sim2a", "sim2b", "sim3"};
  return ids;
}

const std::vector<double>& Simulation3InitialDistances() {
  static const std::vector<double> d0 = {11.0, 8.0, 5.0, 3.0};
  return d0;
}

PaperSimulation MakePaperSimulation(const std::string& id) {
  PaperSimulation sim;
  sim.id = id;
  if (id == "sim1") {
    sim.title = "Simulation 1: eq. (15), d and d_dot measured";
    WallScenario s = SectionVScenario("d0=11", 11.0);
    s.sigma.mode = SigmaMode::kFirstOrder;
    s.sigma.kappa = 8.0;
    s.chi = {16.0, 10.0};
    sim.runs.push_back(s);
  } else if (id == "sim2a") {
    sim.title = "Simulation 2, case 1: eq. (15), sigma_ddot = 0";
    WallScenario s = SectionVScenario("d0=11", 11.0);
    s.sigma.mode = SigmaMode::kFirstOrder;
    s.sigma.kappa = 8.0;
    s.chi = {16.0, 10.0};
    s.measure_d_dot = false;
    s.measure_d_ddot = false;
    sim.runs.push_back(s);
  } else if (id == "sim2b") {
    sim.title = "Simulation 2, case 2: sigma = chi(d), sigma_dot = sigma_ddot = 0";
    WallScenario s = SectionVScenario("d0=11", 11.0);
    s.sigma.mode = SigmaMode::kStatic;
    s.chi = {2.0, 10.0};
    s.measure_d_dot = false;
    s.measure_d_ddot = false;
    sim.runs.push_back(s);
  } else if (id == "sim3") {
    sim.title = "Simulation 3: optical flow, eq. (16)";
    for (double d0 : Simulation3InitialDistances()) {
      WallScenario s = SectionVScenario(Label("d0=", d0), d0);
      s.sigma.mode = SigmaMode::kOpticalFlow;
      s.sigma.kappa = 8.0;
      s.chi = {80.0, 1.0};
      sim.runs.push_back(s);
    }
    WallScenario corrected = sim.runs.front();
    corrected.label = "d0=11 kappa*=160";
    corrected.chi.kappa_star = 160.0;
    sim.runs.push_back(corrected);
  } else {
    throw std::invalid_argument("paper simulation \"" + id +
                                "\": unknown; expected sim1, sim2a, sim2b, sim3 or all");
  }
  return sim;
}

}  // namespace hoverguard
