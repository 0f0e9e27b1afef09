#include "sensing/plane_tracker.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "sensing/plane_extraction.h"
#include "tests/sensing/analytic_scene.h"

namespace hoverguard {
namespace {

using Eigen::Vector3d;
using testing::ScanVoxels;
using testing::Trunk;
using testing::Wall;
constexpr double kDeg = M_PI / 180.0;

double AngleDeg(const Vector3d& a, const Vector3d& b) { return std::atan2(a.cross(b).norm(), a.dot(b)) / kDeg; }

ExtractedPlane Measured(const Vector3d& n, const Vector3d& contact, const Vector3d& p,
                        SurfaceKind kind = SurfaceKind::kCurved) {
  ExtractedPlane m;
  m.plane.n_I = n.normalized();
  m.plane.c = m.plane.n_I.dot(contact);
  m.kind = kind;
  m.contact_I = contact;
  m.distance = m.plane.Distance(p);
  m.support.centre_I = contact;
  m.support.half = Vector3d::Constant(0.3);
  return m;
}

// ---------------------------------------------------------------------------------------------

TEST(PlaneTracker, IdsStayStableOver50UpdatesWhileTheVehicleMoves5m) {
  std::mt19937_64 rng(11);
  // A wall 4 m to the east along the path, and trunks on both sides.
  const std::vector<Wall> walls = {{Vector3d(0, 4.0, 0), Vector3d::UnitX(), 30.0, 5.0}};
  const std::vector<Trunk> trunks = {{Vector3d(2, -2, 0), 0.25}, {Vector3d(5, -3, 0), 0.3},
                                     {Vector3d(-1, -4, 0), 0.2}, {Vector3d(7, 2, 0), 0.2},
                                     {Vector3d(3, 1.8, 0), 0.15}};
  PlaneExtractor extractor({});
  PlaneTracker tracker({});
  PlaneTrackerState state;
  std::set<int> first_ids;
  double max_step_deg = 0.0;
  std::vector<Plane> previous;
  for (int k = 0; k < 50; ++k) {
    const Vector3d p(0.1 * k, 0.0, 0.0);  // 5 m along north over 50 updates
    const auto extraction = extractor.Extract(ScanVoxels(p, trunks, walls, rng), p);
    const PlaneTrackerOutput out = tracker.Update(state, extraction.planes, p);
    state = out.state;
    if (k == 0) {
      EXPECT_EQ(out.planes.size(), trunks.size() + walls.size());
      for (const Plane& plane : out.planes) first_ids.insert(plane.id);
    } else {
      EXPECT_TRUE(out.new_ids.empty()) << "update " << k;
      for (int id : out.new_ids) {
        for (const PlaneTrack& t : out.state.tracks) {
          if (t.plane.id == id) {
            std::printf("  update %d: new %s plane n = (%.2f %.2f %.2f), d = %.2f, contact (%.2f %.2f %.2f)\n", k,
                        SurfaceKindName(t.kind), t.plane.n_I.x(), t.plane.n_I.y(), t.plane.n_I.z(),
                        t.plane.Distance(p), t.contact_I.x(), t.contact_I.y(), t.contact_I.z());
          }
        }
      }
      EXPECT_TRUE(out.lost_ids.empty()) << "update " << k;
      std::set<int> ids;
      for (const Plane& plane : out.planes) ids.insert(plane.id);
      EXPECT_EQ(ids, first_ids) << "update " << k;
      for (const Plane& plane : out.planes) {
        for (const Plane& before : previous) {
          if (before.id == plane.id) max_step_deg = std::max(max_step_deg, AngleDeg(before.n_I, plane.n_I));
        }
      }
    }
    previous = out.planes;
  }
  // The trunks' tangent planes turn as the vehicle passes them, by at most a few degrees per
  // 0.1 m step at these distances; nothing jumps.
  EXPECT_LT(max_step_deg, 6.0);
  // The wall kept one id and its normal.
  for (const PlaneTrack& track : state.tracks) {
    if (track.kind == SurfaceKind::kPlanar) {
      EXPECT_LT(AngleDeg(track.plane.n_I, -Vector3d::UnitY()), 3.0);
      EXPECT_EQ(track.hits, 50);
    }
  }
}

TEST(PlaneTracker, ACylindersNormalRotatesSmoothlyAsTheVehicleCirclesIt) {
  std::mt19937_64 rng(12);
  const Trunk trunk{Vector3d(1.0, -2.0, 0.0), 0.3};
  PlaneExtractor extractor({});
  PlaneTracker tracker({});
  PlaneTrackerState state;
  const int steps = 72;  // 5 deg per update at 3 m from the axis
  int id = -1;
  std::vector<double> steps_deg, errors_deg;
  Vector3d previous = Vector3d::Zero();
  for (int k = 0; k <= steps; ++k) {
    const double a = 2 * M_PI * k / steps;
    const Vector3d radial(std::cos(a), std::sin(a), 0.0);
    const Vector3d p = trunk.c + 3.0 * radial;
    const auto extraction = extractor.Extract(ScanVoxels(p, {trunk}, {}, rng), p);
    const PlaneTrackerOutput out = tracker.Update(state, extraction.planes, p);
    state = out.state;
    ASSERT_EQ(out.planes.size(), 1u) << "step " << k;
    if (k == 0) id = out.planes[0].id;
    EXPECT_EQ(out.planes[0].id, id) << "step " << k;
    errors_deg.push_back(AngleDeg(out.planes[0].n_I, radial));
    EXPECT_NEAR(out.planes[0].Distance(p), 2.7, 0.1);
    if (k > 0) steps_deg.push_back(AngleDeg(previous, out.planes[0].n_I));
    previous = out.planes[0].n_I;
  }
  std::sort(steps_deg.begin(), steps_deg.end());
  std::sort(errors_deg.begin(), errors_deg.end());
  std::printf("[circling] normal step min %.2f median %.2f max %.2f deg (geometry: 5); error max %.2f deg\n",
              steps_deg.front(), steps_deg[steps_deg.size() / 2], steps_deg.back(), errors_deg.back());
  EXPECT_GT(steps_deg.front(), 3.0);
  EXPECT_LT(steps_deg.back(), 7.0);
  EXPECT_LT(errors_deg.back(), 3.0);
  EXPECT_EQ(state.next_id, id + 1);  // never a second track
}

TEST(PlaneTracker, UnmatchedTracksCoastThenAreReportedLostOnce) {
  PlaneTrackerParams params;
  params.max_missed_updates = 2;
  PlaneTracker tracker(params);
  const Vector3d p = Vector3d::Zero();
  PlaneTrackerOutput out = tracker.Update({}, {Measured(-Vector3d::UnitX(), Vector3d(3, 0, 0), p)}, p);
  ASSERT_EQ(out.new_ids, std::vector<int>{1});
  const Plane first = out.planes[0];
  EXPECT_EQ(first.id, 1);
  EXPECT_NEAR(first.Distance(p), 3.0, 1e-12);
  for (int k = 1; k <= 2; ++k) {  // coasting: still reported, with its last plane
    out = tracker.Update(out.state, {}, p);
    ASSERT_EQ(out.planes.size(), 1u);
    EXPECT_EQ(out.planes[0].id, 1);
    EXPECT_EQ(out.planes[0].c, first.c);
    EXPECT_EQ(out.coasting, 1);
    EXPECT_TRUE(out.lost_ids.empty());
  }
  out = tracker.Update(out.state, {}, p);
  EXPECT_TRUE(out.planes.empty());
  EXPECT_EQ(out.lost_ids, std::vector<int>{1});
  out = tracker.Update(out.state, {}, p);
  EXPECT_TRUE(out.lost_ids.empty());  // once
  // A plane seen again after being lost is a new track with a new id: ids are never reused.
  out = tracker.Update(out.state, {Measured(-Vector3d::UnitX(), Vector3d(3, 0, 0), p)}, p);
  EXPECT_EQ(out.new_ids, std::vector<int>{2});
}

TEST(PlaneTracker, AssociatesByClosestPointAndNormal) {
  PlaneTracker tracker({});
  const Vector3d p = Vector3d::Zero();
  // Two trunks 1 m apart with parallel tangent planes, and a wall.
  const std::vector<ExtractedPlane> first = {
      Measured(-Vector3d::UnitX(), Vector3d(4, 0, 0), p), Measured(-Vector3d::UnitX(), Vector3d(4, 1, 0), p),
      Measured(-Vector3d::UnitY(), Vector3d(0, 5, 0), p, SurfaceKind::kPlanar)};
  PlaneTrackerOutput out = tracker.Update({}, first, p);
  ASSERT_EQ(out.planes.size(), 3u);
  // Next update, listed in another order, slightly moved: each keeps its id.
  const Vector3d p2(0.2, 0.0, 0.0);
  const std::vector<ExtractedPlane> second = {
      Measured(Vector3d(-1, 0.05, 0), Vector3d(4, 1.02, 0), p2),
      Measured(-Vector3d::UnitY(), Vector3d(0.2, 5, 0), p2, SurfaceKind::kPlanar),
      Measured(Vector3d(-1, -0.05, 0), Vector3d(4, 0.02, 0), p2)};
  out = tracker.Update(out.state, second, p2);
  EXPECT_TRUE(out.new_ids.empty());
  ASSERT_EQ(out.state.tracks.size(), 3u);
  EXPECT_NEAR(out.state.tracks[0].contact_I.y(), 0.02, 1e-12);  // id 1: the trunk at y = 0
  EXPECT_NEAR(out.state.tracks[1].contact_I.y(), 1.02, 1e-12);  // id 2: the trunk at y = 1
  EXPECT_EQ(out.state.tracks[2].kind, SurfaceKind::kPlanar);    // id 3: the wall
  // The measured distance is kept exactly at the update position.
  EXPECT_NEAR(out.planes[0].Distance(p2), second[2].distance, 1e-12);
  // A normal turned beyond the gate is another plane: new id, the old one coasts.
  const std::vector<ExtractedPlane> turned = {Measured(Vector3d(-1, 1, 0), Vector3d(4, 0, 0), p2)};
  out = tracker.Update(out.state, turned, p2);
  EXPECT_EQ(out.new_ids, std::vector<int>{4});
  EXPECT_EQ(out.coasting, 3);
}

TEST(PlaneTracker, NormalSmoothingBlendsTheNormalAndKeepsTheDistance) {
  PlaneTrackerParams params;
  params.normal_smoothing = 0.5;
  PlaneTracker tracker(params);
  const Vector3d p = Vector3d::Zero();
  PlaneTrackerOutput out = tracker.Update({}, {Measured(-Vector3d::UnitX(), Vector3d(3, 0, 0), p)}, p);
  const ExtractedPlane m = Measured(Vector3d(-1, 0.2, 0), Vector3d(3, 0, 0), p);
  out = tracker.Update(out.state, {m}, p);
  ASSERT_EQ(out.planes.size(), 1u);
  EXPECT_NEAR(AngleDeg(out.planes[0].n_I, -Vector3d::UnitX()), 0.5 * AngleDeg(m.plane.n_I, -Vector3d::UnitX()), 0.1);
  EXPECT_NEAR(out.planes[0].Distance(p), m.distance, 1e-12);
}

TEST(PlaneTracker, BadParametersAreRefusedWithFieldAndValue) {
  const auto message = [](const PlaneTrackerParams& p) {
    try {
      p.Validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  PlaneTrackerParams p;
  EXPECT_EQ(message(p), "accepted");
  p.gate_offset = -0.4;
  EXPECT_EQ(message(p), "plane_tracker.gate_offset = -0.4: must be finite and > 0");
  p = {};
  p.gate_angle_deg = 200.0;
  EXPECT_EQ(message(p), "plane_tracker.gate_angle_deg = 200: must be in [1e-09, 180]");
  p = {};
  p.normal_smoothing = 1.0;
  EXPECT_EQ(message(p), "plane_tracker.normal_smoothing = 1: must be in [0, 0.999]");
  p = {};
  p.max_missed_updates = -1;
  EXPECT_EQ(message(p), "plane_tracker.max_missed_updates = -1: must be >= 0");
  p = {};
  p.gate_distance = NAN;
  EXPECT_THROW(PlaneTracker{p}, std::invalid_argument);
}

}  // namespace
}  // namespace hoverguard
