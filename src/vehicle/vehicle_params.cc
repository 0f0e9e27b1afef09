#include "src/vehicle/vehicle_params.h"

#include "control/parameter_checks.h"

namespace hoverguard {

void AerodynamicParams::Validate(const std::string& path) const {
  RequireNonNegative(path + ".air_density", air_density);
  RequireNonNegative(path + ".drag_area", drag_area);
  RequireNonNegative(path + ".ram_drag", ram_drag);
}

void ActuatorLimits::Validate(const std::string& path) const {
  RequireNonNegative(path + ".thrust_min", thrust_min);
  RequirePositive(path + ".thrust_max", thrust_max);
  RequireLess(path + ".thrust_min", thrust_min, path + ".thrust_max", thrust_max);
  RequirePositive(path + ".rate_max_roll_pitch", rate_max_roll_pitch);
  RequirePositive(path + ".rate_max_yaw", rate_max_yaw);
}

void VehicleParams::Validate(const std::string& path) const {
  RequirePositive(path + ".mass", mass);
  static const char* kAxis[3] = {"[0]", "[1]", "[2]"};
  for (int i = 0; i < 3; ++i) RequirePositive(path + ".inertia_diagonal" + kAxis[i], inertia_diagonal[i]);
  RequirePositive(path + ".gravity", gravity);
  aero.Validate(path + ".aero");
  limits.Validate(path + ".limits");
}

}  // namespace hoverguard
