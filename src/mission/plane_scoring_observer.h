#pragma once
// The lidar planes' scoring (plane_scoring.h) as a run observer (src/loop/run_observer.h): at
// every perception update, the planes within d* scored against the oracle's true planes at the
// same pose. Its own wall time is kept apart (validation_ms) for the run's stage timing.

#include "src/loop/run_observer.h"
#include "src/mission/mission_config.h"
#include "src/mission/oracle_perception.h"
#include "src/mission/plane_scoring.h"
#include "src/validation/ground_truth.h"
#include "src/world/world_model.h"

namespace hoverguard {

class PlaneScoringObserver : public RunObserver {
 public:
  // The truth must outlive this object. ray_reach: how far the rays look (plane_scoring.h).
  PlaneScoringObserver(const GroundTruth& truth, const WorldModel& world, double d_star,
                       double ray_reach, const OracleParams& oracle);
  // As a lidar mission scores its planes: the law's d*, rays reaching the sensing range (at least
  // d* + 1 m), the mission's oracle parameters.
  PlaneScoringObserver(const GroundTruth& truth, const WorldModel& world, const MissionConfig& mission);
  void OnPerception(const PerceptionEvent& event) override;

  PerceptionErrors Errors() const { return scores_.Errors(); }
  double validation_ms() const { return validation_ms_; }

 private:
  const GroundTruth& truth_;
  OraclePerception true_planes_;
  double d_star_, ray_reach_;
  PlaneScores scores_;
  double validation_ms_ = 0.0;
};

}  // namespace hoverguard
