#pragma once
// A perception (lidar or oracle, src/loop/perception.h) with an optical-flow sensor beside it
// (Section IV): the planes and returns are the wrapped perception's, and MeasureFlow gives, per
// plane the law tracks, Lemma 2's phi_perp = -<phi, n_i> from a camera looking along -n_i
// (sensing/optical_flow_sensor.h, MeasureNormalFlow): the vehicle's true motion and the true depth
// of the world's surface along that ray (Embree), plus the sensor's noise. The state is the
// wrapped perception's and the noise generator (seeded by the mission, DeriveSeed(seed, 3)), so a
// snapshot copies both.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sensing/embree_scene.h"
#include "sensing/optical_flow_sensor.h"
#include "src/loop/perception.h"

namespace hoverguard {

class FlowSensing : public Perception {
 public:
  // `inner` and `scene` must outlive this object; `config` is validated ("optical_flow").
  FlowSensing(const Perception& inner, const EmbreeScene& scene, const OpticalFlowConfig& config,
              std::uint64_t noise_seed);

  std::string name() const override { return inner_.name(); }
  bool CanDeliverReturns() const override { return inner_.CanDeliverReturns(); }
  std::unique_ptr<PerceptionState> Initial() const override;
  PerceptionUpdate Update(PerceptionState& state, double t, const Eigen::Vector3d& p_I,
                          const Eigen::Quaterniond& q_IB) const override;
  const LidarScan* LastScan(const PerceptionState& state) const override;
  bool MeasuresFlow() const override { return true; }
  NormalFlowUpdate MeasureFlow(PerceptionState& state, double t, const Eigen::Vector3d& p_I,
                               const Eigen::Quaterniond& q_IB, const Eigen::Vector3d& xdot_I,
                               const std::vector<Plane>& planes) const override;

  const OpticalFlowSensor& sensor() const { return sensor_; }

 private:
  const Perception& inner_;
  const EmbreeScene& scene_;
  OpticalFlowSensor sensor_;
  std::uint64_t noise_seed_;
};

}  // namespace hoverguard
