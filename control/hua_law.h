#pragma once
// The "hua" avoidance law (control/avoidance_law.h): the paper's multi-plane sigma law with
// hoverguard's stick limits, as a mission flies it. At each control tick:
//   pilot stick -> norm clamped to max_safe_stick_speed (clamp_stick_speed)
//               -> braking envelope toward the latest delivered planes (control/braking_envelope.h)
//               -> joystick prefilter (control/reference_filter.h), stepped with the limited stick
//   x_dot_r = x_dot_xi + sum_i sigma_i n_i over the tracked planes (eq. (10), summed and bounded:
//             control/multi_plane_avoidance.h).
// A delivery hands the planes to MultiPlaneAvoidance::UpdatePlanes (merged, ids continued) and
// keeps them for the envelope. LawOutput: correction = sum_i sigma_i n_i, sigma_max its largest
// sigma_i and that entry's plane id, planes the tracked entries (present or decaying),
// intervening when |sum sigma n| > 0.05 m/s or the envelope limited the stick.
// With measurement.phi_perp_from_flow (the sigma modes optical_flow, telemetry_optical_flow of
// Lemma 2 and Section IV), phi_perp comes from an optical-flow sensor looking along each present
// entry's -n_i (FlowPlanes, DeliverFlow), held between its readings; else -d_dot/d of the plane.

#include <limits>
#include <memory>
#include <vector>

#include "control/avoidance_law.h"
#include "control/braking_envelope.h"
#include "control/chi_function.h"
#include "control/multi_plane_avoidance.h"
#include "control/plane_merge.h"
#include "control/reference_bound.h"
#include "control/reference_filter.h"
#include "control/sigma_filter.h"

namespace hoverguard {

struct HuaLawParams {
  SigmaFilterParams sigma;      // eq. (15) by default, one filter per plane
  PiecewiseChi::Params chi;     // eq. (18)
  MultiPlaneMeasurementOptions measurement;  // H.1: d_dot (and d_ddot) known
  double release_sigma = 1e-4;  // > 0
  PlaneMergeParams merge;
  ReferenceBoundParams bound;   // no bound by default
  BrakingEnvelopeParams braking;
  bool clamp_stick_speed = true;
  double max_safe_stick_speed = std::numeric_limits<double>::infinity();  // [m/s] > 0 (inf: none)
};

struct HuaLawState : AvoidanceLawState {
  ReferenceFilterState prefilter;       // x_dot_xi and its derivatives (rest at the start)
  MultiPlaneAvoidanceState avoidance;   // sigma_i per tracked plane
  std::vector<Plane> known_planes;      // the latest delivered planes (for the envelope)
  std::unique_ptr<AvoidanceLawState> Clone() const override {
    return std::make_unique<HuaLawState>(*this);
  }
};

class HuaLaw : public AvoidanceLaw {
 public:
  // Validates (MultiPlaneAvoidance's paths, "reference_filter"); the prefilter is the platform's.
  HuaLaw(const HuaLawParams& params, const LawPlatform& platform);

  std::string name() const override { return "hua"; }
  // Normal flow only with params.measurement.phi_perp_from_flow (an optical-flow sigma mode).
  LawNeeds needs() const override {
    return {true, false, params_.measurement.phi_perp_from_flow};
  }
  std::unique_ptr<AvoidanceLawState> Initial(const LawVehicleState& vehicle) const override;
  void Deliver(AvoidanceLawState& state, const PerceivedObstacles& obstacles,
               const LawVehicleState& vehicle) const override;
  LawOutput Evaluate(const AvoidanceLawState& state, const Eigen::Vector3d& stick_I,
                     const LawVehicleState& vehicle) const override;
  void Step(AvoidanceLawState& state, const Eigen::Vector3d& stick_I, const LawVehicleState& vehicle,
            const LawOutput& output, double dt) const override;
  // The present tracked entries' planes (the merged surfaces, by id); the readings go to them
  // (MultiPlaneAvoidance::DeliverFlow).
  std::vector<Plane> FlowPlanes(const AvoidanceLawState& state) const override;
  void DeliverFlow(AvoidanceLawState& state, const NormalFlowUpdate& flow) const override;

  const MultiPlaneAvoidance& avoidance() const { return avoidance_; }
  const HuaLawParams& params() const { return params_; }

 private:
  HuaLawParams params_;
  MultiPlaneAvoidance avoidance_;
  ReferenceFilter prefilter_;
};

}  // namespace hoverguard
