#include "src/world/world_limits.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "src/world/primitives.h"

namespace hoverguard {
namespace {

TEST(FloatStep, IsTheSpacingOfFloatsAtThatMagnitude) {
  for (double x : {1.0, 3.0, 1e3, 5e4, 1e7, -2e5}) {
    const float f = static_cast<float>(std::abs(x));
    // The step below the next power of two holds for every float in [2^e, 2^(e+1)).
    EXPECT_EQ(FloatStep(x), static_cast<double>(std::nextafter(f, 2 * f) - f)) << x;
  }
  EXPECT_EQ(FloatStep(5e4), 1.0 / 256);  // a 1e5 m world: 3.9 mm at its edges
  EXPECT_GT(FloatStep(0), 0.0);
}

WorldObject Box(const std::string& name, const Eigen::Vector3d& center, double side) {
  return MakeBox(name, Eigen::Isometry3d(Eigen::Translation3d(center)), Eigen::Vector3d::Constant(side));
}

TEST(CheckObjectLimits, FarNonFiniteHugeAndTinyObjects) {
  EXPECT_TRUE(CheckObjectLimits(Box("geo", {4e6, 5e5, -100}, 10).mesh).ok());  // georeferenced
  const LimitCheck far = CheckObjectLimits(Box("far", {2e8, 0, 0}, 10).mesh);
  EXPECT_EQ(far.breach, LimitBreach::kTooFar);
  EXPECT_EQ(far.reason, "has a vertex at (199999995, -5, -5) m, beyond |coordinate| <= 1e+08 m");
  WorldObject nan = Box("nan", {0, 0, 0}, 1);
  nan.mesh.vertices_I[3].y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(CheckObjectLimits(nan.mesh).breach, LimitBreach::kNonFinite);
  EXPECT_EQ(CheckObjectLimits(Box("huge", {0, 0, 0}, 2e5).mesh).breach, LimitBreach::kTooLarge);
  EXPECT_EQ(CheckObjectLimits(Box("tiny", {0, 0, 0}, 5e-4).mesh).breach, LimitBreach::kTooSmall);
}

TEST(CheckWorldLimits, TheWorldsExtentAndItsSmallestObjectAgainstFloatResolution) {
  WorldModel world;
  world.objects = {Box("a", {5e6, 5e6, 0}, 10), Box("b", {5e6 + 900, 5e6, 0}, 10), Box("c", {5e6, 5e6 + 500, 0}, 0.01)};
  EXPECT_TRUE(CheckWorldLimits(world).ok());  // 1 km across, far from the origin: fine
  world.objects.push_back(Box("stray", {5e6, 5e6 + 2e5, 0}, 10));
  const LimitCheck stray = CheckWorldLimits(world);
  EXPECT_EQ(stray.breach, LimitBreach::kTooFar);
  EXPECT_EQ(stray.object, 3);
  EXPECT_NE(stray.reason.find("the world spans 200010 m, more than the limit of 1e+05 m: object 'stray' lies 199505 m along y beyond all the others"),
            std::string::npos) << stray.reason;
  // 90 km across, float steps of 3.9 mm at 45 km: a 1 cm box is under 8 of them.
  world.objects.pop_back();
  world.objects.push_back(Box("edge", {5e6 + 9e4, 5e6, 0}, 10));
  const LimitCheck tiny = CheckWorldLimits(world);
  EXPECT_EQ(tiny.breach, LimitBreach::kTooSmall);
  EXPECT_EQ(tiny.object, 2);
  EXPECT_NE(tiny.reason.find("object 'c' spans 0.01 m, less than 8 float steps of 0.00390625 m"),
            std::string::npos) << tiny.reason;
}

}  // namespace
}  // namespace hoverguard
