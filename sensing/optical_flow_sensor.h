#pragma once
// A translational optical-flow sensor for Section IV of the paper, looking along a few fixed
// directions eta_i (several optical-flow sensors "pointing in different directions", option ii
// of Section III and [7]).
//
// The paper: "the translational optical flow phi corresponds to xdot/d" for a planar textured
// obstacle at distance d, and the normal flow phi_perp := -<phi, n0> = -ddot/d (Section IV).
//
// Model. Each direction i is a camera looking along eta_i; its ray is cast against the world
// (Embree) and meets a surface at depth lambda_i. With an IMU (derotated: the rotational flow is
// removed) the camera reports the translational optical flow of what it sees, as [6], [7] do:
//   phi_i = xdot / lambda_i + noise,   noise ~ N(0, flow_sigma^2 I_3),
// in the world frame I (the IMU's attitude rotates it there). This is the issue's model ("phi =
// xdot/d along each viewing direction, d from the raycast depth"). A single pixel would see only
// the part of xdot/lambda_i across its line of sight; the full vector comes from the flow over
// the camera's image patch, which this model does not simulate.
//
// Estimation (EstimateNormalFlow). For a plane with unit normal n0 (away from the obstacle) at
// distance d, a ray with c_i = -<eta_i, n0> > 0 meets it at lambda_i = d / c_i, so
//   phi_i = c_i phi,   phi = xdot / d,
// and least squares over the directions that see the obstacle gives phi = sum c_i phi_i / sum c_i^2,
// hence phi_perp = -<phi, n0> = -ddot/d exactly for a plane (one direction suffices).
//
// Per plane (MeasureNormalFlow, what a mission's hua law reads in place of -d_dot/d): a camera
// looking along -n0 (the paper's sensors "pointing in different directions", idealised as one
// steered along each tracked plane's normal) sees the surface at the true depth lambda along -n0
// in the world, so phi_perp = -<x_dot, n0> / lambda + -<noise, n0> (= -d_dot/d exactly when the
// surface is the plane; on a curved surface, or a plane the vehicle has moved along since it was
// estimated, lambda is what the world has there, and a ray that misses gives no reading).
// Noise: each component from boost's normal distribution on the generator's raw bits (the same
// numbers with any standard library).

#include <cstddef>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "control/normal_flow.h"
#include "control/plane.h"
#include "sensing/embree_scene.h"
#include "sensing/lidar.h"
#include "sensing/sensor_mount.h"

namespace hoverguard {

// Forward (x) and four directions 30 deg off it: up, down, left, right (sensor frame, NED).
std::vector<Eigen::Vector3d> DefaultFlowDirections();

struct OpticalFlowConfig {
  std::vector<Eigen::Vector3d> directions_S = DefaultFlowDirections();  // non-zero (normalised)
  SensorMount mount;       // where the sensor head sits on the body
  double min_range = 0.1;  // [m] >= 0, < max_range: closer surfaces give no flow (out of focus)
  double max_range = 10.0;  // [m] > 0: the paper's sensors see the wall below d* = 10 m
  double flow_sigma = 0.0;  // [1/s] >= 0, std of the noise on each component of phi_i
  double rate_hz = 100.0;   // [Hz] > 0: measurements per second (a mission's flow rate)
  // Throws std::invalid_argument, e.g. "optical_flow.max_range = 0: must be finite and > 0".
  void Validate(const std::string& path = "optical_flow") const;
};

struct FlowReading {
  ReturnStatus status = ReturnStatus::kMiss;  // kHit, kMiss or kTooClose
  Eigen::Vector3d eta_I = Eigen::Vector3d::UnitX();  // viewing direction in the world (unit)
  double depth = 0.0;                                 // [m] lambda_i; 0 without a hit
  Eigen::Vector3d phi_I = Eigen::Vector3d::Zero();    // [1/s] translational flow; 0 without a hit
  std::int32_t object_id = -1;                        // WorldObject::id seen; -1 if none
};

struct OpticalFlowMeasurement {
  double time = 0.0;                                       // [s]
  Eigen::Isometry3d T_IS = Eigen::Isometry3d::Identity();  // sensor head pose at `time`
  std::vector<FlowReading> readings;                       // one per direction, in config order
};

class OpticalFlowSensor {
 public:
  explicit OpticalFlowSensor(const OpticalFlowConfig& config);  // validates, path "optical_flow"

  // Measures from the body at (p_IB, q_IB) moving at xdot_I. `rng` is drawn only if flow_sigma > 0
  // (three normals per direction that hits). Reuses out->readings. rate_hz is not used here
  // (the caller measures at that rate).
  void Measure(const EmbreeScene& scene, const Eigen::Vector3d& p_IB,
               const Eigen::Quaterniond& q_IB, const Eigen::Vector3d& xdot_I, double time,
               std::mt19937_64& rng, OpticalFlowMeasurement* out) const;

  // One camera at the sensor head (the mount's position on the body at p_IB, q_IB) looking along
  // the world direction eta_I (unit): the surface it sees and phi = x_dot / depth + noise.
  FlowReading MeasureAlong(const EmbreeScene& scene, const Eigen::Vector3d& p_IB,
                           const Eigen::Quaterniond& q_IB, const Eigen::Vector3d& eta_I,
                           const Eigen::Vector3d& xdot_I, std::mt19937_64& rng) const;

  const OpticalFlowConfig& config() const { return config_; }

 private:
  FlowReading Cast(const EmbreeScene& scene, const Eigen::Vector3d& origin_I,
                   const Eigen::Vector3d& eta_I, const Eigen::Vector3d& xdot_I,
                   std::mt19937_64& rng) const;
  OpticalFlowConfig config_;
  std::vector<Eigen::Vector3f> directions_S_;  // unit
};

enum class NormalFlowStatus {
  kOk,
  kNotSeen,  // no direction sees the obstacle (none hits with c_i >= min_cos)
};

struct NormalFlow {
  NormalFlowStatus status = NormalFlowStatus::kNotSeen;
  double phi_perp = 0.0;                           // [1/s] -<phi, n0> = -ddot/d for a plane
  Eigen::Vector3d phi_I = Eigen::Vector3d::Zero();  // [1/s] the estimate of xdot/d
  int directions_used = 0;
};

// phi and phi_perp from the readings that hit with c_i = -<eta_i, n0_I> >= min_cos (a direction
// grazing the plane sees it far away and poorly). n0_I: unit normal away from the obstacle.
// Readings that hit another object than the plane bias the estimate (no outlier rejection).
NormalFlow EstimateNormalFlow(const OpticalFlowMeasurement& measurement,
                              const Eigen::Vector3d& n0_I, double min_cos = 0.2);

// Per plane, Lemma 2's phi_perp from a camera looking along its -n_I (MeasureAlong): valid when
// it hits within [min_range, max_range], phi_perp = -<phi, n_I>. Throws std::invalid_argument for
// a normal that is not finite or not unit within 1e-4 (as the avoidance's planes are).
NormalFlowReading MeasureNormalFlow(const OpticalFlowSensor& sensor, const EmbreeScene& scene,
                                    const Eigen::Vector3d& p_IB, const Eigen::Quaterniond& q_IB,
                                    const Eigen::Vector3d& xdot_I, const Plane& plane,
                                    std::mt19937_64& rng);

}  // namespace hoverguard
