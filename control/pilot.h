#pragma once
// Pilot models: where the stick x_dot_xi of eq. (10) comes from in a simulation.
//  - section_v: the joystick profile of Section V, SectionVStick(t) (section_v_pilot.h);
//  - careless:  flies straight at `speed` toward a goal, ignoring obstacles (the avoidance's job);
//  - random:    an Ornstein-Uhlenbeck stick per axis, dv = theta (mean - v) dt + sigma sqrt(2 theta) dW,
//               whose stationary law is N(mean, sigma^2); advanced by its exact discretisation
//                 v_{k+1} = mean + e^{-theta dt} (v_k - mean) + sigma sqrt(1 - e^{-2 theta dt}) N(0, 1);
//  - profile:   samples (t_k, v_k), linearly interpolated, the first held before t_0 and the last
//               after t_K.
// The section_v, random and profile sticks are given in `frame`: kWorld takes them as NED
// components, kHeading as (forward, right, down) rotated by the vehicle's yaw psi,
//   v_I = (cos psi f - sin psi r, sin psi f + cos psi r, down).
// The careless pilot aims at goal_I in the world frame whatever `frame` says.

#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace hoverguard {

enum class PilotKind { kSectionV, kCareless, kRandom, kProfile };
const char* PilotKindName(PilotKind kind);  // "section_v", "careless", "random", "profile"
// Throws std::invalid_argument naming `path` and the text when it is none of the names above.
PilotKind ParsePilotKind(const std::string& path, const std::string& text);

enum class StickFrame { kWorld, kHeading };  // heading: stick (forward, right, down) rotated by the vehicle's yaw
const char* StickFrameName(StickFrame frame);  // "world", "heading"
StickFrame ParseStickFrame(const std::string& path, const std::string& text);

struct PilotParams {
  PilotKind kind = PilotKind::kCareless;
  StickFrame frame = StickFrame::kWorld;
  // careless: flies straight at `speed` toward goal_I, ignoring obstacles; stick 0 within goal_radius of the goal
  double speed = 3.0;                                   // [m/s] > 0
  Eigen::Vector3d goal_I = Eigen::Vector3d(30, 0, -1.5);  // [m] NED, finite
  double goal_radius = 1.0;                             // [m] >= 0
  // random: Ornstein-Uhlenbeck stick v' = theta (mean - v) dt + sigma sqrt(2 theta) dW per axis (stationary std sigma),
  // seeded by the caller's generator; vertical axis optional (else held at random_mean's); norm clamped to max_speed
  Eigen::Vector3d random_mean = Eigen::Vector3d(2, 0, 0);  // [m/s] finite, in `frame`
  double random_theta = 0.5;   // [1/s] > 0, mean reversion rate (correlation time 1/theta)
  double random_sigma = 1.5;   // [m/s] >= 0, stationary standard deviation per axis
  bool random_vertical = false;
  double max_speed = 8.0;      // [m/s] > 0, bound of the random stick's norm
  // profile: samples (t_k strictly increasing, v_k), linear interpolation, held after the last sample
  std::vector<double> profile_t;           // [s] finite, strictly increasing, non-empty for kProfile
  std::vector<Eigen::Vector3d> profile_v;  // [m/s] finite, one per profile_t, in `frame`
  // section_v: SectionVStick(t) (section_v_pilot.h)
  void Validate(const std::string& path) const;
};

struct PilotState {
  Eigen::Vector3d random_v = Eigen::Vector3d::Zero();  // the OU process, in `frame`, before the clamp
  bool random_started = false;  // false: the first Step() starts the process at random_mean
};

class Pilot {
 public:
  explicit Pilot(const PilotParams& params);  // validates, path "pilot"

  // The stick x_dot_xi in the world frame at time t, vehicle position p_I and yaw [rad]. The random
  // pilot gives random_mean until its first Step().
  Eigen::Vector3d Stick(const PilotState& state, double t, const Eigen::Vector3d& p_I,
                        double yaw) const;
  // Advances the random pilot (exact OU discretisation) by dt; other kinds return state unchanged.
  PilotState Step(const PilotState& state, double dt, std::mt19937_64& rng) const;

  const PilotParams& params() const { return params_; }

 private:
  Eigen::Vector3d Profile(double t) const;
  PilotParams params_;
};

}  // namespace hoverguard
