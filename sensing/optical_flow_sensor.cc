#include "sensing/optical_flow_sensor.h"

#include <cmath>
#include <stdexcept>

#include <boost/random/normal_distribution.hpp>

#include "control/parameter_checks.h"

namespace hoverguard {

std::vector<Eigen::Vector3d> DefaultFlowDirections() {
  const double c = std::cos(M_PI / 6.0), s = std::sin(M_PI / 6.0);
  return {Eigen::Vector3d(1, 0, 0),  Eigen::Vector3d(c, 0, -s), Eigen::Vector3d(c, 0, s),
          Eigen::Vector3d(c, -s, 0), Eigen::Vector3d(c, s, 0)};
}

void OpticalFlowConfig::Validate(const std::string& path) const {
  if (directions_S.empty()) throw std::invalid_argument(path + ".directions_S: must not be empty");
  for (std::size_t i = 0; i < directions_S.size(); ++i) {
    const double norm = directions_S[i].norm();
    if (!directions_S[i].allFinite() || !(norm > 1e-12)) {
      throw std::invalid_argument(path + ".directions_S[" + std::to_string(i) +
                                  "]: must be finite and non-zero (norm = " + FormatValue(norm) + ")");
    }
  }
  mount.Validate(path + ".mount");
  RequireNonNegative(path + ".min_range", min_range);
  RequirePositive(path + ".max_range", max_range);
  RequireLess(path + ".min_range", min_range, path + ".max_range", max_range);
  RequireNonNegative(path + ".flow_sigma", flow_sigma);
  RequirePositive(path + ".rate_hz", rate_hz);
}

OpticalFlowSensor::OpticalFlowSensor(const OpticalFlowConfig& config) : config_(config) {
  config_.Validate("optical_flow");
  for (const Eigen::Vector3d& d : config_.directions_S) {
    directions_S_.push_back(d.normalized().cast<float>());
  }
}

void OpticalFlowSensor::Measure(const EmbreeScene& scene, const Eigen::Vector3d& p_IB,
                                const Eigen::Quaterniond& q_IB, const Eigen::Vector3d& xdot_I,
                                double time, std::mt19937_64& rng,
                                OpticalFlowMeasurement* out) const {
  out->time = time;
  out->T_IS = config_.mount.SensorPose(p_IB, q_IB);
  out->readings.resize(directions_S_.size());
  for (std::size_t i = 0; i < directions_S_.size(); ++i) {
    const Eigen::Vector3d eta_I = (out->T_IS.linear() * directions_S_[i].cast<double>()).normalized();
    out->readings[i] = Cast(scene, out->T_IS.translation(), eta_I, xdot_I, rng);
  }
}

FlowReading OpticalFlowSensor::MeasureAlong(const EmbreeScene& scene, const Eigen::Vector3d& p_IB,
                                            const Eigen::Quaterniond& q_IB,
                                            const Eigen::Vector3d& eta_I,
                                            const Eigen::Vector3d& xdot_I,
                                            std::mt19937_64& rng) const {
  return Cast(scene, config_.mount.SensorPose(p_IB, q_IB).translation(), eta_I, xdot_I, rng);
}

FlowReading OpticalFlowSensor::Cast(const EmbreeScene& scene, const Eigen::Vector3d& origin_I,
                                    const Eigen::Vector3d& eta_I, const Eigen::Vector3d& xdot_I,
                                    std::mt19937_64& rng) const {
  FlowReading reading;
  reading.eta_I = eta_I;
  // The scene takes the origin in double (its own centred frame).
  const RayHit hit = scene.CastRay(origin_I, eta_I.cast<float>(), 0.0f,
                                   static_cast<float>(config_.max_range));
  if (!hit.hit) return reading;  // kMiss
  reading.object_id = hit.object_id;
  if (hit.range < config_.min_range) {
    reading.status = ReturnStatus::kTooClose;
    return reading;
  }
  reading.status = ReturnStatus::kHit;
  reading.depth = hit.range;
  reading.phi_I = xdot_I / reading.depth;
  if (config_.flow_sigma > 0.0) {
    boost::random::normal_distribution<double> gaussian(0.0, config_.flow_sigma);
    const double nx = gaussian(rng), ny = gaussian(rng), nz = gaussian(rng);
    reading.phi_I += Eigen::Vector3d(nx, ny, nz);
  }
  return reading;
}

NormalFlow EstimateNormalFlow(const OpticalFlowMeasurement& measurement, const Eigen::Vector3d& n0_I,
                              double min_cos) {
  if (!n0_I.allFinite() || std::abs(n0_I.norm() - 1.0) > 1e-6) {
    throw std::invalid_argument("n0_I: must be a unit vector (norm = " + FormatValue(n0_I.norm()) + ")");
  }
  RequireInRange("min_cos", min_cos, 1e-6, 1.0);
  // Least squares for phi in phi_i = c_i phi: phi = sum c_i phi_i / sum c_i^2.
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double weight = 0.0;
  NormalFlow out;
  for (const FlowReading& r : measurement.readings) {
    if (r.status != ReturnStatus::kHit) continue;
    const double c = -r.eta_I.dot(n0_I);
    if (c < min_cos) continue;
    sum += c * r.phi_I;
    weight += c * c;
    ++out.directions_used;
  }
  if (out.directions_used == 0) return out;
  out.status = NormalFlowStatus::kOk;
  out.phi_I = sum / weight;
  out.phi_perp = -out.phi_I.dot(n0_I);
  return out;
}

NormalFlowReading MeasureNormalFlow(const OpticalFlowSensor& sensor, const EmbreeScene& scene,
                                    const Eigen::Vector3d& p_IB, const Eigen::Quaterniond& q_IB,
                                    const Eigen::Vector3d& xdot_I, const Plane& plane,
                                    std::mt19937_64& rng) {
  // As unit as the avoidance requires of a plane (control/multi_plane_avoidance.h), then exact.
  if (!plane.n_I.allFinite() || std::abs(plane.n_I.norm() - 1.0) > 1e-4) {
    throw std::invalid_argument("plane " + std::to_string(plane.id) + ".n_I: must be a unit vector "
                                "(norm = " + FormatValue(plane.n_I.norm()) + ")");
  }
  const Eigen::Vector3d n = plane.n_I.normalized();
  NormalFlowReading out;
  out.plane_id = plane.id;
  const FlowReading r = sensor.MeasureAlong(scene, p_IB, q_IB, -n, xdot_I, rng);
  if (r.status != ReturnStatus::kHit) return out;
  out.valid = true;
  out.phi_perp = -r.phi_I.dot(n);  // Section IV: phi_perp := -<phi, n0>
  return out;
}

}  // namespace hoverguard
