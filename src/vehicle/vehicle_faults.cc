#include "src/vehicle/vehicle_faults.h"

#include <cmath>
#include <stdexcept>

#include "control/parameter_checks.h"

namespace hoverguard {
namespace {

constexpr double kTimeSlack = 1e-9;  // [s] see the header

void CheckInterval(const std::string& path, double start_s, double duration_s) {
  RequireNonNegative(path + ".start_s", start_s);
  RequirePositive(path + ".duration_s", duration_s);
}

}  // namespace

bool FaultIntervalContains(double start_s, double duration_s, double t) {
  return start_s <= t + kTimeSlack && t + kTimeSlack < start_s + duration_s;
}

const char* GustShapeName(GustShape shape) {
  return shape == GustShape::kStep ? "step" : "one_minus_cosine";
}

Eigen::Vector3d WindGust::At(double t) const {
  if (!FaultIntervalContains(start_s, duration_s, t)) return Eigen::Vector3d::Zero();
  if (shape == GustShape::kStep) return wind_I;
  return wind_I * (0.5 * (1.0 - std::cos(2.0 * M_PI * (t - start_s) / duration_s)));
}

Eigen::Vector3d VehicleFaults::Wind(const Eigen::Vector3d& base_I, double t) const {
  Eigen::Vector3d wind = base_I;
  for (const WindGust& g : gusts) {
    if (FaultIntervalContains(g.start_s, g.duration_s, t)) wind += g.At(t);
  }
  return wind;
}

ActuatorLimits VehicleFaults::Limits(const ActuatorLimits& base, double t) const {
  ActuatorLimits limits = base;
  for (const ThrustLoss& loss : thrust_losses) {
    if (FaultIntervalContains(loss.start_s, loss.duration_s, t)) {
      limits.thrust_max *= 1.0 - loss.fraction;
    }
  }
  return limits;
}

double VehicleFaults::MaxGustSpeed() const {
  double speed = 0.0;
  for (const WindGust& g : gusts) speed += g.wind_I.norm();
  return speed;
}

void VehicleFaults::Validate(const std::string& path, const ActuatorLimits& limits) const {
  for (std::size_t i = 0; i < gusts.size(); ++i) {
    const std::string p = path + ".gusts[" + std::to_string(i) + "]";
    CheckInterval(p, gusts[i].start_s, gusts[i].duration_s);
    for (int k = 0; k < 3; ++k)
      RequireFinite(p + ".wind_I[" + std::to_string(k) + "]", gusts[i].wind_I[k]);
  }
  double scale = 1.0;  // every loss at once: the lowest thrust_max the run may see
  for (std::size_t i = 0; i < thrust_losses.size(); ++i) {
    const std::string p = path + ".thrust_losses[" + std::to_string(i) + "]";
    const ThrustLoss& loss = thrust_losses[i];
    CheckInterval(p, loss.start_s, loss.duration_s);
    RequireInRange(p + ".fraction", loss.fraction, 0.0, 1.0);
    if (loss.fraction >= 1.0) {
      throw std::invalid_argument(p + ".fraction = " + FormatValue(loss.fraction) +
                                  ": must be < 1");
    }
    if (!limits.enabled) {
      throw std::invalid_argument(
          p + ".fraction = " + FormatValue(loss.fraction) +
          ": a thrust loss lowers limits.thrust_max, and the limits are off");
    }
    scale *= 1.0 - loss.fraction;
    if (scale * limits.thrust_max < limits.thrust_min) {
      throw std::invalid_argument(p + ".fraction = " + FormatValue(loss.fraction) +
                                  ": leaves thrust_max " + FormatValue(scale * limits.thrust_max) +
                                  " N below thrust_min " + FormatValue(limits.thrust_min) + " N");
    }
  }
}

}  // namespace hoverguard
