#include "src/world/generators.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

#include "tests/world/test_geometry.h"

namespace hoverguard {
namespace {

using testing::RayWorld;

WorldModel AsWorld(std::vector<WorldObject> objects) {
  WorldModel world;
  world.objects = std::move(objects);
  return world;
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Seeds, SplitMix64MatchesTheReferenceAndSeedsDeriveByIndex) {
  // The first output of the reference splitmix64.c seeded with 0.
  EXPECT_EQ(SplitMix64(0), 0xE220A8397B1DCDAFull);
  EXPECT_EQ(DeriveSeed(7, 3), SplitMix64(SplitMix64(7) + 3));
  EXPECT_NE(DeriveSeed(7, 3), DeriveSeed(7, 4));
  EXPECT_NE(DeriveSeed(7, 3), DeriveSeed(8, 3));
}

TEST(Seeds, UniformStaysInItsRangeAndPoissonHasItsMeanAndVariance) {
  std::mt19937_64 rng(1);
  double lo = 1, hi = 0;
  for (int i = 0; i < 100000; ++i) {
    const double u = UniformUnit(rng);
    lo = std::min(lo, u);
    hi = std::max(hi, u);
  }
  EXPECT_GE(lo, 0.0);
  EXPECT_LT(hi, 1.0);
  EXPECT_LT(lo, 1e-3);
  EXPECT_GT(hi, 1 - 1e-3);
  // Poisson(12.5): mean and variance both 12.5; with 20000 draws the mean's sd is 0.025.
  const int n = 20000;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    const double k = static_cast<double>(PoissonCount(rng, 12.5));
    sum += k;
    sum2 += k * k;
  }
  const double mean = sum / n, variance = sum2 / n - mean * mean;
  EXPECT_NEAR(mean, 12.5, 4 * 0.025);
  EXPECT_NEAR(variance, 12.5, 0.5);
  EXPECT_EQ(PoissonCount(rng, 0.0), 0u);
}

TEST(PoissonForest, SameSeedGivesIdenticalTrunksAndAnotherSeedDifferentOnes) {
  PoissonForestConfig config;
  config.area.min = {0, 0};
  config.area.max = {40, 30};
  config.density = 0.05;
  std::mt19937_64 a(42), b(42), c(43);
  const std::vector<WorldObject> first = GeneratePoissonForest(config, "f", a);
  const std::vector<WorldObject> second = GeneratePoissonForest(config, "f", b);
  const std::vector<WorldObject> other = GeneratePoissonForest(config, "f", c);
  ASSERT_GT(first.size(), 20u);
  ASSERT_EQ(first.size(), second.size());
  for (std::size_t k = 0; k < first.size(); ++k) {
    EXPECT_EQ(first[k].mesh.vertices_I, second[k].mesh.vertices_I);
    EXPECT_EQ(first[k].name, "f/" + std::to_string(k));
  }
  EXPECT_NE(first[0].pose_IO.translation(), other[0].pose_IO.translation());
}

TEST(PoissonForest, CountMatchesDensityTimesAreaWithinThreeSigma) {
  PoissonForestConfig config;
  config.area.min = {-50, -20};
  config.area.max = {50, 20};  // 4000 m^2
  config.density = 0.03;        // mean 120, sigma sqrt(120) = 11
  const double mean = config.density * config.area.Size();
  double total = 0;
  const int seeds = 8;
  for (int s = 0; s < seeds; ++s) {
    std::mt19937_64 rng(DeriveSeed(2024, s));
    const std::vector<WorldObject> trunks = GeneratePoissonForest(config, "f", rng);
    EXPECT_NEAR(static_cast<double>(trunks.size()), mean, 3 * std::sqrt(mean)) << "seed " << s;
    total += static_cast<double>(trunks.size());
    for (const WorldObject& t : trunks) {
      const Eigen::Vector3d p = t.pose_IO.translation();
      EXPECT_TRUE(p.x() >= -50 && p.x() <= 50 && p.y() >= -20 && p.y() <= 20);
    }
  }
  // The pooled count over the seeds: Poisson(8 * 120), sigma 31.
  EXPECT_NEAR(total, seeds * mean, 3 * std::sqrt(seeds * mean));
}

TEST(PoissonForest, TrunksStandOnTheGroundWithRadiiInRange) {
  PoissonForestConfig config;
  config.ground_z = 1.5;
  config.height = 8;
  config.radius_min = 0.2;
  config.radius_max = 0.3;
  std::mt19937_64 rng(5);
  for (const WorldObject& t : GeneratePoissonForest(config, "f", rng)) {
    EXPECT_EQ(t.kind, ObjectKind::kCylinder);
    EXPECT_GE(t.size.x(), 0.2);
    EXPECT_LE(t.size.x(), 0.3);
    const Eigen::AlignedBox3d b = t.mesh.Bounds();
    EXPECT_NEAR(b.max().z(), 1.5, 1e-12);   // feet on the ground
    EXPECT_NEAR(b.min().z(), -6.5, 1e-12);  // 8 m up in NED
  }
}

TEST(PoissonForest, KeepOutDiscHoldsNoTrunkSurface) {
  PoissonForestConfig config;
  config.area.min = {-20, -20};
  config.area.max = {20, 20};
  config.density = 0.5;  // 800 trunks: the disc would hold ~ 0.5 pi 36 = 57 of them
  config.keep_out.center = {3, -2};
  config.keep_out.radius = 6;
  std::mt19937_64 rng(11);
  const std::vector<WorldObject> trunks = GeneratePoissonForest(config, "f", rng);
  ASSERT_GT(trunks.size(), 600u);
  double closest = std::numeric_limits<double>::infinity();
  for (const WorldObject& t : trunks) {
    for (const Eigen::Vector3d& v : t.mesh.vertices_I) {
      closest = std::min(closest, (v.head<2>() - config.keep_out.center).norm());
    }
  }
  EXPECT_GE(closest, 6.0);
  EXPECT_LT(closest, 6.5);  // and the forest does reach the disc
}

TEST(PoissonForest, RefusesBadConfigWithThePath) {
  PoissonForestConfig config;
  config.radius_min = 0.5;
  config.radius_max = 0.4;
  EXPECT_NE(ErrorOf([&] { config.Validate("forest"); }).find("forest.radius[0] = 0.5"), std::string::npos);
  config = PoissonForestConfig();
  config.density = 100;  // 10^6 trunks
  EXPECT_NE(ErrorOf([&] { config.Validate("f"); }).find("f.density = 100"), std::string::npos);
  config = PoissonForestConfig();
  config.area.max.x() = config.area.min.x();
  EXPECT_NE(ErrorOf([&] { config.Validate("f"); }).find("f.area.min[0]"), std::string::npos);
}

TEST(RandomBoxes, DeterministicSittingOnTheGroundOutsideTheKeepOut) {
  RandomBoxesConfig config;
  config.count = 200;
  config.area.min = {-30, -30};
  config.area.max = {30, 30};
  config.keep_out.radius = 8;
  config.yaw_deg = {0, 90};
  std::mt19937_64 a(3), b(3), c(4);
  const std::vector<WorldObject> boxes = GenerateRandomBoxes(config, "b", a);
  const std::vector<WorldObject> again = GenerateRandomBoxes(config, "b", b);
  const std::vector<WorldObject> other = GenerateRandomBoxes(config, "b", c);
  ASSERT_EQ(boxes.size(), 200u);
  for (std::size_t k = 0; k < boxes.size(); ++k) {
    EXPECT_EQ(boxes[k].mesh.vertices_I, again[k].mesh.vertices_I);
    const WorldObject& box = boxes[k];
    EXPECT_NEAR(box.mesh.Bounds().max().z(), 0.0, 1e-12);
    for (int i = 0; i < 3; ++i) {
      EXPECT_GE(box.size[i], config.size_min[i]);
      EXPECT_LE(box.size[i], config.size_max[i]);
    }
    for (const Eigen::Vector3d& v : box.mesh.vertices_I) EXPECT_GE(v.head<2>().norm(), 8.0);
  }
  EXPECT_NE(boxes[0].mesh.vertices_I, other[0].mesh.vertices_I);
}

TEST(RandomBoxes, KeepOutCoveringTheAreaIsRefusedNotLoopedOn) {
  RandomBoxesConfig config;
  config.area.min = {-5, -5};
  config.area.max = {5, 5};
  config.keep_out.radius = 100;
  std::mt19937_64 rng(1);
  EXPECT_NE(ErrorOf([&] { GenerateRandomBoxes(config, "crates", rng); })
                .find("crates.keep_out.radius = 100"),
            std::string::npos);
}

// A straight corridor north from the origin: the passage is clear, walls on both sides.
TEST(Corridor, StraightCorridorHasWallsAtHalfWidthAndAClearPassage) {
  CorridorConfig config;
  config.legs = {20};
  config.turns = {};
  const WorldModel world = AsWorld(GenerateCorridor(config, "c"));
  EXPECT_EQ(world.objects.size(), 2u);
  // Along the centreline, nothing for 20 m.
  EXPECT_TRUE(std::isinf(RayWorld({-1, 0, -1.5}, {1, 0, 0}, world)));
  // Sideways from the centreline: the walls' inner faces at y = +-1.5.
  EXPECT_NEAR(RayWorld({10, 0, -1.5}, {0, 1, 0}, world), 1.5, 1e-12);
  EXPECT_NEAR(RayWorld({10, 0, -1.5}, {0, -1, 0}, world), 1.5, 1e-12);
  // 3 m high: above the walls nothing.
  EXPECT_TRUE(std::isinf(RayWorld({10, 0, -3.1}, {0, 1, 0}, world)));
}

TEST(Corridor, RightTurnIsWalledAtTheCornerAndLeadsEast) {
  CorridorConfig config;  // legs 20, 15, right turn, width 3, thickness 0.2
  const WorldModel world = AsWorld(GenerateCorridor(config, "c"));
  // Down the first leg the outer wall's inner face ends the view at x = 20 + 1.5.
  EXPECT_NEAR(RayWorld({0, 0, -1.5}, {1, 0, 0}, world), 21.5, 1e-12);
  // From the corner east along the second leg: clear.
  EXPECT_TRUE(std::isinf(RayWorld({20, 0, -1.5}, {0, 1, 0}, world)));
  // No gap at the outer corner: rays from the corner's centre toward north-west (headings
  // 271..359 degrees) hit the outer walls' inner faces (x = 21.5 or y = -1.5).
  for (int deg = 271; deg < 360; deg += 2) {
    const double a = deg * M_PI / 180;
    const Eigen::Vector3d dir(std::cos(a), std::sin(a), 0);
    const double expected = std::min(1.5 / dir.x(), 1.5 / -dir.y());
    EXPECT_NEAR(RayWorld({20, 0, -1.5}, dir, world), expected, 1e-9) << deg;
  }
  // The inner corner: from inside the first leg toward south-east, the inner walls meet.
  EXPECT_LT(RayWorld({17, 0, -1.5}, Eigen::Vector3d(1, 1, 0), world), 3.0);
}

TEST(Corridor, DoorAndWindowOpeningsAreOpenAndTheWallAroundThemIsNot) {
  CorridorConfig config;
  CorridorOpening door;
  door.leg = 0;
  door.side = Side::kLeft;  // west on the first leg
  door.at = 8;
  door.width = 1.2;
  door.bottom = 0;
  door.height = 2.2;
  CorridorOpening window;
  window.leg = 1;
  window.side = Side::kRight;  // south on the east-going leg
  window.at = 7;
  window.width = 2;
  window.bottom = 1;
  window.height = 1;
  config.openings = {door, window};
  const WorldModel world = AsWorld(GenerateCorridor(config, "c"));
  const Eigen::Vector3d west(0, -1, 0), south(-1, 0, 0);
  // Door: x in [7.4, 8.6], height [0, 2.2] (z in [-2.2, 0]). A grid of rays through it, inset
  // 1 cm from its edges, passes; just outside its edges they hit the wall at y = -1.5.
  for (double x = 7.41; x <= 8.59; x += 0.118) {
    for (double z = -2.19; z <= -0.01; z += 0.218) {
      EXPECT_TRUE(std::isinf(RayWorld({x, 0, z}, west, world))) << x << " " << z;
    }
  }
  EXPECT_NEAR(RayWorld({7.39, 0, -1}, west, world), 1.5, 1e-12);
  EXPECT_NEAR(RayWorld({8.61, 0, -1}, west, world), 1.5, 1e-12);
  EXPECT_NEAR(RayWorld({8, 0, -2.21}, west, world), 1.5, 1e-12);  // lintel
  // Window on leg 1: the leg starts at (20, 0) heading east, so `at` = 7 is y = 7; the right
  // (south) wall's inner face is at x = 18.5; the opening spans y in [6, 8], height [1, 2].
  for (double y = 6.01; y <= 7.99; y += 0.198) {
    for (double z = -1.99; z <= -1.01; z += 0.098) {
      EXPECT_TRUE(std::isinf(RayWorld({20, y, z}, south, world))) << y << " " << z;
    }
  }
  EXPECT_NEAR(RayWorld({20, 7, -0.99}, south, world), 1.5, 1e-12);  // sill
  EXPECT_NEAR(RayWorld({20, 7, -2.01}, south, world), 1.5, 1e-12);  // lintel
  EXPECT_NEAR(RayWorld({20, 5.99, -1.5}, south, world), 1.5, 1e-12);
}

TEST(Corridor, FloorAndCeilingCloseItAndOpeningsOffTheWallAreRefused) {
  CorridorConfig config;
  config.floor = config.ceiling = true;
  const WorldModel world = AsWorld(GenerateCorridor(config, "c"));
  EXPECT_NEAR(RayWorld({5, 0, -1}, {0, 0, 1}, world), 1.0, 1e-12);   // floor top at z = 0
  EXPECT_NEAR(RayWorld({5, 0, -1}, {0, 0, -1}, world), 2.0, 1e-12);  // ceiling at 3 m
  EXPECT_NEAR(RayWorld({20, 10, -1}, {0, 0, -1}, world), 2.0, 1e-12);  // on the second leg too
  CorridorOpening bad;
  bad.leg = 0;
  bad.side = Side::kRight;  // the inner wall of the corner: clear up to 20 - 1.5 - 0.2 = 18.3 m
  bad.at = 18;
  config.openings = {bad};
  EXPECT_NE(ErrorOf([&] { config.Validate("objects[4]"); }).find("objects[4].openings[0].at = 18"),
            std::string::npos);
  config.openings[0].at = 5;
  config.openings[0].height = 3.5;
  EXPECT_NE(ErrorOf([&] { config.Validate("c"); }).find("c.openings[0].height = 3.5"),
            std::string::npos);
  config.openings = {};
  config.turns = {Turn::kLeft, Turn::kLeft};
  EXPECT_NE(ErrorOf([&] { config.Validate("c"); }).find("c.turns"), std::string::npos);
}

TEST(Corridor, OverlappingOpeningsAreRefused) {
  CorridorConfig config;
  CorridorOpening a, b;
  a.at = 5;
  b.at = 5.5;
  config.openings = {a, b};
  EXPECT_NE(ErrorOf([&] { config.Validate("c"); }).find("overlaps"), std::string::npos);
}

TEST(Room, WallsEncloseTheRoomAndItsOpeningsAreOpen) {
  RoomConfig config;
  config.center = {10, -4};
  config.yaw_deg = 90;  // the room's x (north wall) points east
  config.size = {6, 4, 3};
  RoomOpening door;
  door.wall = RoomWall::kSouth;
  door.at = 1;
  door.width = 1;
  door.height = 2;
  RoomOpening window;
  window.wall = RoomWall::kEast;
  window.at = -1;
  window.width = 1.5;
  window.bottom = 1;
  window.height = 1;
  config.openings = {door, window};
  const WorldModel world = AsWorld(GenerateRoom(config, "r"));
  const Eigen::Vector3d c(10, -4, -1.5);
  // Yawed 90 degrees: room +x = east, room +y = south. Inner faces at 3 m east/west, 2 m n/s.
  EXPECT_NEAR(RayWorld(c, {0, 1, 0}, world), 3.0, 1e-12);  // north wall (room +x)
  EXPECT_NEAR(RayWorld(c, {1, 0, 0}, world), 2.0, 1e-12);  // west wall (room -y) is north
  EXPECT_NEAR(RayWorld(c, {0, 0, 1}, world), 1.5, 1e-12);  // floor
  EXPECT_NEAR(RayWorld(c, {0, 0, -1}, world), 1.5, 1e-12); // ceiling
  // The south wall (room -x, i.e. west) has the door at room y = +1 (1 m south): rays west
  // through it escape, beside it hit.
  EXPECT_TRUE(std::isinf(RayWorld({9, -4, -1}, {0, -1, 0}, world)));
  EXPECT_NEAR(RayWorld({10, -4, -1}, {0, -1, 0}, world), 3.0, 1e-12);
  EXPECT_NEAR(RayWorld({9, -4, -2.1}, {0, -1, 0}, world), 3.0, 1e-12);  // above the door
  // The east wall (room +y, i.e. south) has the window at room x = -1 (1 m west), 1-2 m up.
  EXPECT_TRUE(std::isinf(RayWorld({10, -5, -1.5}, {-1, 0, 0}, world)));
  EXPECT_NEAR(RayWorld({10, -5, -0.5}, {-1, 0, 0}, world), 2.0, 1e-12);
}

TEST(Room, OpeningsMustFitTheirWall) {
  RoomConfig config;  // 6 x 5 x 3
  RoomOpening o;
  o.wall = RoomWall::kEast;  // along the room's x: inner span [-3, 3]
  o.at = 2.8;
  o.width = 1;
  config.openings = {o};
  EXPECT_NE(ErrorOf([&] { config.Validate("room"); }).find("room.openings[0].at = 2.8"),
            std::string::npos);
  config.openings[0].at = 2.5;
  EXPECT_EQ(ErrorOf([&] { config.Validate("room"); }), "(no error)");
}

}  // namespace
}  // namespace hoverguard
