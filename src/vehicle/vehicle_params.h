#pragma once
// Parameters of the simulated VTOL vehicle: a ducted-fan tail-sitter as in Section V.
// The paper gives no physical parameters. The defaults below are ASSUMED, chosen of the order
// of a 0.5 m-class ducted fan (the HoverEye class of [18], [19]); none is identified from data:
//   mass 2.5 kg, inertia diag(0.045, 0.045, 0.030) kg m^2,
//   quadratic body drag 1/2 rho C_D A |v_a| v_a with C_D A = 0.04 m^2,
//   momentum ("ram") drag of the duct, -k_ram (v_a - <v_a, b3> b3), k_ram = 0.3 N s/m,
//   acting on the air-relative velocity across the duct axis b3 = R e3,
//   thrust in [0, 2 m g] (thrust-to-weight 2) and |w_1|, |w_2| <= 4 rad/s, |w_3| <= 2 rad/s.

#include <string>

#include <Eigen/Core>

namespace hoverguard {

struct AerodynamicParams {
  double air_density = 1.225;  // [kg/m^3] >= 0 (ISA sea level)
  double drag_area = 0.04;     // [m^2] >= 0, C_D A of the body (assumed)
  double ram_drag = 0.3;       // [N s/m] >= 0, duct momentum drag (assumed)
  void Validate(const std::string& path) const;
};

// Actuator limits: off for the paper's reproduction (the paper has none), on elsewhere.
struct ActuatorLimits {
  bool enabled = true;
  double thrust_min = 0.0;       // [N] >= 0: a ducted fan does not reverse
  double thrust_max = 49.05;     // [N] > thrust_min: 2 m g for the default mass
  double rate_max_roll_pitch = 4.0;  // [rad/s] > 0, bound on |w_d,1|, |w_d,2|
  double rate_max_yaw = 2.0;         // [rad/s] > 0, bound on |w_d,3|
  void Validate(const std::string& path) const;
};

struct VehicleParams {
  double mass = 2.5;  // [kg] > 0
  Eigen::Vector3d inertia_diagonal = Eigen::Vector3d(0.045, 0.045, 0.030);  // [kg m^2] > 0
  double gravity = 9.81;  // [m/s^2] > 0, along +e3 (NED)
  AerodynamicParams aero;
  ActuatorLimits limits;
  // Throws std::invalid_argument, e.g. "vehicle.mass = -1: must be finite and > 0".
  void Validate(const std::string& path = "vehicle") const;
};

}  // namespace hoverguard
