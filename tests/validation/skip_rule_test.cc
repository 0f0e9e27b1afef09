// Tests of src/validation/skip_rule.h: the strict inequality c > v_max * elapsed, bad input, and
// that no motion within the speed bound can reach an obstacle while skipping is allowed.

#include "src/validation/skip_rule.h"

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "src/world/generators.h"

namespace hoverguard {
namespace {

std::string Message(double c, double v, double t) {
  try {
    CanSkipCollisionCheck(c, v, t);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(CanSkipCollisionCheck, SkipsOnlyWhileClearanceExceedsTheDistanceCoverable) {
  // c = 1 m at 10 m/s: contact becomes possible at t = 0.1 s, not before.
  EXPECT_TRUE(CanSkipCollisionCheck(1.0, 10.0, 0.0));
  EXPECT_TRUE(CanSkipCollisionCheck(1.0, 10.0, 0.099));
  EXPECT_FALSE(CanSkipCollisionCheck(1.0, 10.0, 0.1));  // equality: touching is possible
  EXPECT_FALSE(CanSkipCollisionCheck(1.0, 10.0, 0.101));
  EXPECT_TRUE(CanSkipCollisionCheck(0.25, 2.0, 0.124));
  EXPECT_FALSE(CanSkipCollisionCheck(0.25, 2.0, 0.125));
}

TEST(CanSkipCollisionCheck, NeverSkipsWithoutAPositiveClearance) {
  EXPECT_FALSE(CanSkipCollisionCheck(0.0, 10.0, 0.0));   // touching now
  EXPECT_FALSE(CanSkipCollisionCheck(-0.2, 0.0, 0.0));   // penetrating, even at rest
  EXPECT_FALSE(CanSkipCollisionCheck(NAN, 1.0, 0.0));    // no proof
}

TEST(CanSkipCollisionCheck, AtRestOrWithNothingAroundSkipsForAnyFiniteTime) {
  EXPECT_TRUE(CanSkipCollisionCheck(1e-6, 0.0, 1e9));
  EXPECT_TRUE(CanSkipCollisionCheck(std::numeric_limits<double>::infinity(), 50.0, 1e6));
}

TEST(CanSkipCollisionCheck, RefusesNegativeOrNonFiniteSpeedAndTimeNamingThem) {
  EXPECT_EQ(Message(1, -1, 0), "v_max = -1: must be finite and >= 0");
  EXPECT_EQ(Message(1, INFINITY, 0), "v_max = inf: must be finite and >= 0");
  EXPECT_EQ(Message(1, 1, -0.001), "elapsed = -0.001: must be finite and >= 0");
  EXPECT_EQ(Message(1, 1, NAN), "elapsed = nan: must be finite and >= 0");
}

TEST(SkippableTime, IsClearanceOverSpeed) {
  EXPECT_DOUBLE_EQ(SkippableTime(1.0, 10.0), 0.1);
  EXPECT_EQ(SkippableTime(0.0, 10.0), 0.0);
  EXPECT_EQ(SkippableTime(-1.0, 10.0), 0.0);
  EXPECT_EQ(SkippableTime(NAN, 10.0), 0.0);
  EXPECT_EQ(SkippableTime(0.5, 0.0), std::numeric_limits<double>::infinity());
  EXPECT_THROW(SkippableTime(1.0, -2.0), std::invalid_argument);
}

// The rule's soundness by brute force: a point leaves a wall-clearance c with any velocity of
// speed <= v_max (straight at the wall is the worst case); whenever the rule allows skipping,
// the true gap at that time is still positive. With a rule that were too generous (say
// c > v_max * elapsed / 2) the head-on runs would touch.
TEST(CanSkipCollisionCheck, NoMotionWithinTheSpeedBoundReachesTheWallWhileSkipping) {
  std::mt19937_64 rng(7);
  int skipped = 0;
  for (int run = 0; run < 2000; ++run) {
    const double c = Uniform(rng, 0.01, 5.0);
    const double v_max = Uniform(rng, 0.1, 30.0);
    const double speed = run % 4 == 0 ? v_max : Uniform(rng, 0.0, v_max);
    const double cos_to_wall = run % 4 == 0 ? 1.0 : Uniform(rng, -1.0, 1.0);
    for (double t = 0.0; t < 2.0 * c / v_max; t += c / v_max / 97.0) {
      if (!CanSkipCollisionCheck(c, v_max, t)) continue;
      ++skipped;
      const double gap = c - speed * cos_to_wall * t;  // the wall is the plane at distance c
      ASSERT_GT(gap, 0.0) << "run " << run << " t " << t;
    }
  }
  EXPECT_GT(skipped, 100000);  // the rule does allow skipping most of the way
}

}  // namespace
}  // namespace hoverguard
