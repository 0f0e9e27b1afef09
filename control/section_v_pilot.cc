#include "control/section_v_pilot.h"

#include <algorithm>
#include <cmath>

namespace hoverguard {

Eigen::Vector3d SectionVStick(double t) {
  double u;
  if (t <= 20.0) u = 5.0;
  else if (t <= 30.0) u = 10.0;
  else if (t <= 40.0) u = 10.0 + 3.0 * std::sin(M_PI * t);
  else if (t <= 60.0) u = 15.0;
  else if (t <= 80.0) u = 20.0;
  else u = -1.0;
  return {u, 0.0, 0.0};
}

std::vector<StickPhase> SectionVConstantPhases(double duration) {
  const std::vector<StickPhase> all = {
      {0.0, 20.0, 5.0}, {20.0, 30.0, 10.0}, {40.0, 60.0, 15.0}, {60.0, 80.0, 20.0},
      {80.0, 1e300, -1.0}};
  std::vector<StickPhase> phases;
  for (StickPhase phase : all) {
    if (phase.t_begin >= duration) break;
    phase.t_end = std::min(phase.t_end, duration);
    phases.push_back(phase);
  }
  return phases;
}

}  // namespace hoverguard
