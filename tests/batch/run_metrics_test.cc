// The per-run measures of the paired comparison (src/batch/run_metrics.h): "stuck" against
// scenes with a known answer and against a brute force over every window, and the RMS jerk of
// velocities whose jerk is known in closed form.
#include "src/batch/run_metrics.h"

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace hoverguard {
namespace {

const Eigen::Vector3d kGoal(60.0, 0.0, -2.0);

// 50 Hz samples over [0, duration]: position p(t), stick s(t).
template <typename P, typename S>
std::vector<TelemetrySample> Telemetry(double duration, P position, S stick, double dt = 0.02) {
  std::vector<TelemetrySample> out;
  for (long k = 0; k * dt <= duration + 1e-9; ++k) {
    TelemetrySample s;
    s.t = k * dt;
    s.p_I = position(s.t);
    s.stick_I = stick(s.t);
    out.push_back(s);
  }
  return out;
}

Eigen::Vector3d TowardGoal(double speed) { return Eigen::Vector3d(speed, 0, 0); }

TEST(DetectStuck, AVehicleClosingFasterThanTheThresholdIsNotStuck) {
  // 0.2 m/s closing: 1 m per 5 s window, twice the 0.5 m threshold.
  const auto t = Telemetry(30, [](double t) { return Eigen::Vector3d(0.2 * t, 0, -2); },
                           [](double) { return TowardGoal(3.0); });
  EXPECT_FALSE(DetectStuck(t, kGoal, 2.0).stuck);
}

TEST(DetectStuck, AVehicleHeldStillWhileTheStickPushesIsStuckAfterFiveSeconds) {
  // Flies at 3 m/s until t = 10 s (x = 30 m), then held in place (a law blocking it).
  const auto t = Telemetry(30, [](double t) { return Eigen::Vector3d(3 * std::min(t, 10.0), 0, -2); },
                           [](double) { return TowardGoal(3.0); });
  const StuckResult r = DetectStuck(t, kGoal, 2.0);
  ASSERT_TRUE(r.stuck);
  // The first window that made less than 0.5 m of progress starts at t_i with
  // 3 (10 - t_i) < 0.5, i.e. t_i > 9.8333: t_i = 9.84 s, and ends 5 s later.
  EXPECT_NEAR(r.time_s, 14.84, 1e-9);
  EXPECT_EQ(t.at(r.sample).t, r.time_s);  // the row it names (goal_status.h's stuck_at)
}

TEST(DetectStuck, CreepingBelowTheThresholdIsStuckAndOscillatingInPlaceIsToo) {
  const auto creep = Telemetry(20, [](double t) { return Eigen::Vector3d(0.05 * t, 0, -2); },
                               [](double) { return TowardGoal(2.0); });
  const StuckResult a = DetectStuck(creep, kGoal, 2.0);
  ASSERT_TRUE(a.stuck);
  EXPECT_NEAR(a.time_s, 5.0, 1e-9);  // the first window, [0, 5]: 0.25 m of progress
  const auto oscillate = Telemetry(
      20, [](double t) { return Eigen::Vector3d(10 + 2 * std::sin(2 * M_PI * t / 5.0), 0, -2); },
      [](double) { return TowardGoal(2.0); });
  EXPECT_TRUE(DetectStuck(oscillate, kGoal, 2.0).stuck);
}

TEST(DetectStuck, NotStuckWithoutAStickTowardTheGoalOrAtTheGoal) {
  const auto still = [](double) { return Eigen::Vector3d(10, 0, -2); };
  // Stick released: hovering is what the pilot asked for.
  EXPECT_FALSE(DetectStuck(Telemetry(20, still, [](double) { return Eigen::Vector3d::Zero(); }),
                           kGoal, 2.0).stuck);
  // Stick pushing sideways (no component toward the goal) or away from it.
  EXPECT_FALSE(DetectStuck(Telemetry(20, still, [](double) { return Eigen::Vector3d(0, 3, 0); }),
                           kGoal, 2.0).stuck);
  EXPECT_FALSE(DetectStuck(Telemetry(20, still, [](double) { return TowardGoal(-3); }), kGoal, 2.0)
                   .stuck);
  // The stick released for one sample every 4.9 s: no 5 s window pushes throughout.
  EXPECT_FALSE(DetectStuck(Telemetry(20, still, [](double t) {
                             return std::fmod(t + 1e-6, 4.9) < 0.01 ? Eigen::Vector3d::Zero()
                                                                   : TowardGoal(3);
                           }),
                           kGoal, 2.0).stuck);
  // Inside the goal's radius: arrived.
  EXPECT_FALSE(DetectStuck(Telemetry(20, [](double) { return Eigen::Vector3d(59, 0, -2); },
                                     [](double) { return TowardGoal(3); }),
                           kGoal, 2.0).stuck);
  // Shorter than a window.
  EXPECT_FALSE(DetectStuck(Telemetry(4.9, still, [](double) { return TowardGoal(3); }), kGoal, 2.0)
                   .stuck);
  EXPECT_FALSE(DetectStuck({}, kGoal, 2.0).stuck);
}

// Brute force over every pair (i, j), straight from the definition in run_metrics.h.
StuckResult StuckByBruteForce(const std::vector<TelemetrySample>& t, const Eigen::Vector3d& goal,
                              double radius) {
  StuckResult best;
  best.time_s = INFINITY;
  const auto d = [&](std::size_t k) { return (goal - t[k].p_I).norm(); };
  const auto pushing = [&](std::size_t k) {
    return d(k) > radius && t[k].stick_I.dot((goal - t[k].p_I) / d(k)) > 0.1;
  };
  for (std::size_t i = 0; i < t.size(); ++i) {
    for (std::size_t j = i; j < t.size(); ++j) {
      const bool first_at_or_after = t[j].t >= t[i].t + 5.0 - 1e-9 &&
                                     (j == i || t[j - 1].t < t[i].t + 5.0 - 1e-9);
      if (!first_at_or_after) continue;
      bool all = true;
      for (std::size_t k = i; k <= j; ++k) all = all && pushing(k);
      if (all && d(i) - d(j) < 0.5 && t[j].t < best.time_s) best = {true, t[j].t};
    }
  }
  if (!best.stuck) best.time_s = 0;
  return best;
}

TEST(DetectStuck, AgreesWithABruteForceOverEveryWindowOnRandomWalks) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> step(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int stuck_cases = 0;
  for (int trial = 0; trial < 60; ++trial) {
    // A walk toward the goal with random pauses, reversals and stick releases, at random
    // (irregular) sample intervals.
    std::vector<TelemetrySample> t;
    Eigen::Vector3d p(0, 0, -2);
    double time = 0, speed = 0;
    for (int k = 0; k < 700; ++k) {
      TelemetrySample s;
      s.t = time;
      s.p_I = p;
      s.stick_I = unit(rng) < 0.003 ? Eigen::Vector3d::Zero() : TowardGoal(2.0);
      t.push_back(s);
      if (unit(rng) < 0.02) speed = unit(rng) < 0.5 ? 0.0 : 0.4 * step(rng);
      const double dt = 0.01 + 0.02 * unit(rng);
      p += Eigen::Vector3d(speed + 0.02 * step(rng), 0.02 * step(rng), 0) * dt;
      time += dt;
    }
    const StuckResult expected = StuckByBruteForce(t, kGoal, 2.0), actual = DetectStuck(t, kGoal, 2.0);
    ASSERT_EQ(actual.stuck, expected.stuck) << trial;
    if (expected.stuck) {
      ++stuck_cases;
      EXPECT_EQ(actual.time_s, expected.time_s) << trial;
    }
  }
  EXPECT_GT(stuck_cases, 5);   // both outcomes are exercised
  EXPECT_LT(stuck_cases, 55);
}

TEST(DetectStuck, RefusesTimesThatDoNotIncreaseAndBadParameters) {
  auto t = Telemetry(6, [](double) { return Eigen::Vector3d(10, 0, -2); },
                     [](double) { return TowardGoal(3); });
  StuckParams bad;
  bad.window_s = 0;
  EXPECT_THROW(DetectStuck(t, kGoal, 2.0, bad), std::invalid_argument);
  EXPECT_THROW(DetectStuck(t, kGoal, -1.0), std::invalid_argument);
  t[5].t = t[4].t;
  EXPECT_THROW(DetectStuck(t, kGoal, 2.0), std::invalid_argument);
}

std::vector<TelemetrySample> Velocities(const std::vector<double>& times,
                                        Eigen::Vector3d (*v)(double)) {
  std::vector<TelemetrySample> out;
  for (double t : times) {
    TelemetrySample s;
    s.t = t;
    s.v_I = v(t);
    out.push_back(s);
  }
  return out;
}

TEST(RmsJerk, IsExactForQuadraticVelocitiesOnAnySpacing) {
  // v = (0.5 t^2, -t^2, 3 t + 1): jerk (1, -2, 0), |j| = sqrt(5) at every sample.
  const auto v = [](double t) { return Eigen::Vector3d(0.5 * t * t, -t * t, 3 * t + 1); };
  std::vector<double> uniform, irregular;
  for (int k = 0; k <= 500; ++k) uniform.push_back(0.02 * k);
  double t = 0;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> dt(0.005, 0.05);
  for (int k = 0; k <= 300; ++k, t += dt(rng)) irregular.push_back(t);
  EXPECT_NEAR(RmsJerk(Velocities(uniform, v)), std::sqrt(5.0), 1e-8);
  EXPECT_NEAR(RmsJerk(Velocities(irregular, v)), std::sqrt(5.0), 1e-7);
  // Constant velocity: no jerk.
  EXPECT_EQ(RmsJerk(Velocities(uniform, [](double) { return Eigen::Vector3d(2, 0, 0); })), 0.0);
}

TEST(RmsJerk, OfACubicIsTheRmsOfItsLinearJerk) {
  // v = (t^3, 0, 0) on [0, 10] at 50 Hz: j_k = 6 t_k exactly (the second difference of a cubic
  // is exact at the middle sample), so RMS^2 = 36 mean(t_k^2) over k = 1 .. n-2.
  std::vector<double> times;
  for (int k = 0; k <= 500; ++k) times.push_back(0.02 * k);
  double sum = 0;
  for (int k = 1; k < 500; ++k) sum += 36 * times[k] * times[k];
  EXPECT_NEAR(RmsJerk(Velocities(times, [](double t) { return Eigen::Vector3d(t * t * t, 0, 0); })),
              std::sqrt(sum / 499), 1e-6);
}

TEST(RmsJerk, IsNaNWithFewerThanThreeSamplesAndRefusesTimesThatDoNotIncrease) {
  const auto v = [](double t) { return Eigen::Vector3d(t, 0, 0); };
  EXPECT_TRUE(std::isnan(RmsJerk(Velocities({0.0, 0.02}, v))));
  EXPECT_TRUE(std::isnan(RmsJerk({})));
  EXPECT_THROW(RmsJerk(Velocities({0.0, 0.02, 0.02, 0.04}, v)), std::invalid_argument);
}

}  // namespace
}  // namespace hoverguard
