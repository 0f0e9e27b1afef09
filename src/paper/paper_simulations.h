#pragma once
// The simulations of Section V, as scenarios of the single-wall closed loop:
//   sim1   Lemma 1, eq. (15), kappa = 8, chi (18) with kappa* = 16, d* = 10; d, d_dot measured.
//   sim2a  Simulation 2 case 1: eq. (15) as sim1, d_dot unknown, so sigma_ddot = 0.
//   sim2b  Simulation 2 case 2: sigma = chi(d), kappa* = 2, sigma_dot = sigma_ddot = 0.
//   sim3   Lemma 2, eq. (16), kappa = 8, chi (18) with d* = 1, kappa* = 80, for several d0;
//          plus d0 = 11 m with kappa* = 160, the value for which the paper's claim holds exactly.
// All start at rest at x(0) = (-d0, 0, 0) before a wall with n0 = -e1 at the origin, with the
// Section V stick, sensors that see the wall while d < 10 m, 100 s.

#include <string>
#include <vector>

#include "src/paper/wall_simulation.h"

namespace hoverguard {

struct PaperSimulation {
  std::string id;
  std::string title;
  std::vector<WallScenario> runs;
};

const std::vector<std::string>& PaperSimulationIds();  // sim1, sim2a, sim2b, sim3
// Throws std::invalid_argument naming the id when it is unknown.
PaperSimulation MakePaperSimulation(const std::string& id);

// d0 values of sim3 with the printed kappa* = 80.
const std::vector<double>& Simulation3InitialDistances();

}  // namespace hoverguard
