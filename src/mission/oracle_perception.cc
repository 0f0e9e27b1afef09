#include "src/mission/oracle_perception.h"

#include "control/parameter_checks.h"

namespace hoverguard {

OraclePerception::OraclePerception(const GroundTruth& truth, double range)
    : truth_(truth), range_(range) {
  RequirePositive("oracle.range", range);
}

PerceptionUpdate OraclePerception::Update(double t, const Eigen::Vector3d& p_I) const {
  PerceptionUpdate update;
  update.time = t;
  for (const ObstacleClearance& o : truth_.Clearance(p_I, range_).obstacles) {
    if (o.inside) continue;  // a collision: the monitor ends the run
    Plane plane;
    plane.id = o.object_id + 1;
    plane.n_I = o.normal_I;
    plane.c = o.closest_point_I.dot(o.normal_I);
    update.planes.push_back(plane);
    update.contacts_I.push_back(o.closest_point_I);
  }
  return update;
}

}  // namespace hoverguard
