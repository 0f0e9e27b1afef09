#pragma once
// One flight's verdict checked against brute force (brute_force.h), for the verdict tests:
// no false collision, no missed contact, the telemetry's clearance within 1 mm of brute force
// wherever the judge reports one, the minimum clearance within 1 mm of brute force where it was
// measured, never negative without a collision and never positive with one.
#include <algorithm>
#include <limits>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "src/mission/mission_loader.h"
#include "src/mission/mission_runner.h"
#include "src/world/world_loader.h"
#include "tests/verdicts/brute_force.h"

namespace hoverguard::verdicts {

inline std::string Vec(const Eigen::Vector3d& p) {
  std::ostringstream s;
  s.precision(17);
  s << "[" << p.x() << ", " << p.y() << ", " << p.z() << "]";
  return s.str();
}

struct Flight {
  MissionConfig mission;
  WorldModel world;
  MissionResult result;
};

inline Flight FlyMission(MissionConfig mission) {
  Flight f;
  f.world = LoadWorld(mission.world_file);
  f.mission = std::move(mission);
  f.result = RunMission(f.mission, f.world);
  return f;
}

// row_stride: check every k-th telemetry row (brute force over a 10^5-triangle terrain costs
// milliseconds a row).
inline void ExpectVerdictAgreesWithBruteForce(const Flight& f, int row_stride = 1) {
  const MissionResult& r = f.result;
  const double radius = f.mission.validation.shape.BoundingRadius();
  const double far_value = f.mission.validation.clearance_radius - radius;  // "nothing near"
  ASSERT_TRUE(r.completed) << "the run failed: " << r.failure.message;
  ASSERT_FALSE(r.telemetry.empty());

  double brute_min = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < r.telemetry.size(); i += row_stride) {
    const TelemetrySample& row = r.telemetry[i];
    if (r.collided && row.t >= r.collision.time) break;  // after the contact: not a clearance
    const BruteForceNearest nearest = NearestSurface(f.world, row.p_I);
    const double brute = nearest.distance - radius;
    brute_min = std::min(brute_min, brute);
    // Before any contact the sphere is clear of every surface, so the judge must agree...
    EXPECT_GT(brute, -1e-9) << "t = " << row.t << ": the sphere overlaps object "
                            << nearest.object_id << " and no collision was reported";
    // ... and report the clearance it measures exactly.
    if (brute < far_value - 1e-3) {
      EXPECT_NEAR(row.clearance, brute, 1e-3) << "t = " << row.t << ", p = " << Vec(row.p_I);
    } else {
      EXPECT_GE(row.clearance, std::min(brute, far_value) - 1e-3) << "t = " << row.t;
    }
  }
  if (std::isfinite(r.min_clearance_m)) {
    // The reported minimum, where it was measured: brute force agrees to 1 mm (a collision's
    // minimum is the penetration, which brute force gives as the centre's distance - radius).
    const double brute_at_min = NearestSurface(f.world, r.min_clearance_p_I).distance - radius;
    EXPECT_NEAR(r.min_clearance_m, brute_at_min, 1e-3)
        << "at t = " << r.min_clearance_time << ", p = " << Vec(r.min_clearance_p_I);
  }
  if (r.collided) {
    // No false collision: the sphere at the reported pose (or along its last step, when only the
    // swept volume touched) reaches a surface, and the contact point is on one.
    const BruteForceNearest at = NearestSurface(f.world, r.collision.p_I);
    const double step_reach = r.collision.swept_only ? r.max_speed_mps * f.mission.stack.dt : 0.0;
    EXPECT_LE(at.distance, radius + step_reach + 1e-6)
        << "collision with " << r.collision_object << " at t = " << r.collision.time
        << " but the nearest surface is " << at.distance << " m from the centre";
    EXPECT_LT(NearestSurface(f.world, r.collision.contact_I).distance, 1e-6)
        << "contact point " << Vec(r.collision.contact_I) << " is on no surface";
    EXPECT_LE(r.min_clearance_m, 1e-9) << "a collision with a positive minimum clearance";
  } else {
    EXPECT_GE(r.min_clearance_m, 0.0) << "negative clearance without a collision";
    // The reported minimum is no larger than any sampled clearance.
    EXPECT_LE(r.min_clearance_m, std::min(brute_min, far_value) + 1e-6);
  }
}

}  // namespace hoverguard::verdicts
