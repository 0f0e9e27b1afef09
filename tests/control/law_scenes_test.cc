// The canonical scenes' geometry (exact hits and distances) and the kinematic flight harness.
#include "tests/control/law_scenes.h"

#include <gtest/gtest.h>

namespace hoverguard::law_scenes {
namespace {

// The stick straight through, unfiltered: what the harness does without any avoidance.
class PassThroughLaw : public AvoidanceLaw {
  struct State : AvoidanceLawState {
    std::unique_ptr<AvoidanceLawState> Clone() const override { return std::make_unique<State>(*this); }
  };
 public:
  std::string name() const override { return "pass_through"; }
  LawNeeds needs() const override { return {}; }
  std::unique_ptr<AvoidanceLawState> Initial(const LawVehicleState&) const override {
    return std::make_unique<State>();
  }
  void Deliver(AvoidanceLawState&, const PerceivedObstacles&, const LawVehicleState&) const override {}
  LawOutput Evaluate(const AvoidanceLawState&, const Eigen::Vector3d& stick,
                     const LawVehicleState&) const override {
    LawOutput out;
    out.reference.xdot = stick;
    out.limited_I = stick;
    return out;
  }
  void Step(AvoidanceLawState&, const Eigen::Vector3d&, const LawVehicleState&, const LawOutput&,
            double) const override {}
};

TEST(LawScenes, CastHitsWallsAndTrunksWhereGeometrySays) {
  const Eigen::Vector3d o(0.0, 0.0, -2.0);
  EXPECT_NEAR(WallHeadOn().Cast(o, Eigen::Vector3d::UnitX(), 40.0), 10.0, 1e-12);
  // At 45 deg the wall x + y = 10 is 10 m away along x and 5 sqrt 2 along (1, 1).
  EXPECT_NEAR(WallAt45().Cast(o, Eigen::Vector3d::UnitX(), 40.0), 10.0, 1e-12);
  EXPECT_NEAR(WallAt45().Distance(o), 10.0 / std::sqrt(2.0), 1e-12);
  // Trunk at (10, 0.9), r 0.3: the ray along x passes 0.6 m from its axis: no hit; along its
  // centre it hits at 10 - 0.3 (from the ray's origin at the trunk's latitude).
  EXPECT_FALSE(std::isfinite(TwoTrunks().Cast(o, Eigen::Vector3d::UnitX(), 40.0)));
  EXPECT_NEAR(TwoTrunks().Cast(Eigen::Vector3d(0.0, 0.9, -2.0), Eigen::Vector3d::UnitX(), 40.0),
              9.7, 1e-12);
  EXPECT_FALSE(std::isfinite(WallHeadOn().Cast(o, -Eigen::Vector3d::UnitX(), 40.0)));
  EXPECT_FALSE(std::isfinite(WallHeadOn().Cast(o, Eigen::Vector3d::UnitX(), 9.0)));  // beyond range
}

TEST(LawScenes, ScanReturnsLieOnTheSurfaces) {
  const Scene scene = InsideCorner();
  const Eigen::Vector3d o(5.0, 6.0, -2.0);
  const RangeReturns r = scene.Scan(o, 0.5, 40.0);
  ASSERT_GT(r.points_L.size(), 1000u);
  for (const Eigen::Vector3f& q : r.points_L) {
    EXPECT_NEAR(scene.Distance(o + q.cast<double>()), 0.0, 1e-5);
  }
  EXPECT_TRUE(NoData().Scan(o, 0.5, 40.0).points_L.empty());
}

TEST(LawScenes, TangentPlanesGiveTheTrueDistance) {
  const Scene scene = TwoTrunks();
  const Eigen::Vector3d p(7.0, 2.0, -2.0);
  const std::vector<Plane> planes = scene.PlanesNear(p, 5.0);
  ASSERT_EQ(planes.size(), 2u);
  for (const Plane& plane : planes) {
    const Trunk& t = scene.trunks[static_cast<std::size_t>(plane.id - 100)];
    EXPECT_NEAR(plane.Distance(p), (p.head<2>() - t.centre).norm() - t.radius, 1e-12);
  }
  EXPECT_TRUE(scene.PlanesNear(p, 0.5).empty());
}

TEST(LawScenes, WithoutAvoidanceTheHarnessFliesIntoTheWall) {
  LawPlatform platform;
  platform.sensing_range = 6.5;
  const Flight f = Fly(PassThroughLaw(), platform, WallHeadOn(), Constant({2.0, 0.0, 0.0}));
  // 12 s at 2 m/s after a 0.3 s lag: x ~ 23.4 m, through the wall at 10 m.
  EXPECT_LT(f.min_distance, -10.0);
  EXPECT_NEAR(f.v.back().x(), 2.0, 1e-6);
  EXPECT_NEAR(f.p_end.x(), 2.0 * (12.0 - 0.3), 0.05);
}

}  // namespace
}  // namespace hoverguard::law_scenes
