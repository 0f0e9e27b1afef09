#pragma once
// The joystick profile of Section V: x_dot_xi = (u(t), 0, 0) with
//   u = 5 on (0, 20], 10 on (20, 30], 10 + 3 sin(pi t) on (30, 40], 15 on (40, 60],
//       20 on (60, 80], -1 for t > 80   [m/s]
// (u(0) = 5 too: the profile is taken as right-continuous at 0).

#include <vector>

#include <Eigen/Core>

namespace hoverguard {

Eigen::Vector3d SectionVStick(double t);

// The profile's constant-stick phases, for checking equilibria (Lemma 1, property 2).
struct StickPhase {
  double t_begin = 0.0;  // [s]
  double t_end = 0.0;    // [s]
  double stick = 0.0;    // first component of x_dot_xi [m/s]
};
std::vector<StickPhase> SectionVConstantPhases(double duration);

}  // namespace hoverguard
