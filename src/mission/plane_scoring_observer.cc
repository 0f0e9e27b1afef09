#include "src/mission/plane_scoring_observer.h"

#include <algorithm>
#include <chrono>

namespace hoverguard {

PlaneScoringObserver::PlaneScoringObserver(const GroundTruth& truth, const WorldModel& world,
                                           double d_star, double ray_reach,
                                           const OracleParams& oracle)
    : truth_(truth), true_planes_(world, d_star + 1.0, oracle), d_star_(d_star),
      ray_reach_(ray_reach) {}

PlaneScoringObserver::PlaneScoringObserver(const GroundTruth& truth, const WorldModel& world,
                                           const MissionConfig& mission)
    : PlaneScoringObserver(truth, world, mission.avoidance.chi.d_star,
                           std::max(SensingRange(mission), mission.avoidance.chi.d_star + 1.0),
                           mission.perception.oracle) {}

void PlaneScoringObserver::OnPerception(const PerceptionEvent& event) {
  const auto a = std::chrono::steady_clock::now();
  const Eigen::Vector3d& p = event.body.p_I;
  scores_.Add(truth_, true_planes_.Update(event.t, p), event.update, p, d_star_, ray_reach_);
  validation_ms_ +=
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - a).count();
}

}  // namespace hoverguard
