// The velocity CBF-QP filter ("cbf"): its formulas against closed forms and the QP's KKT
// conditions, and its behaviour on the canonical scenes (tests/control/law_scenes.h).
#include "control/cbf_law.h"

#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "control/reference_modification.h"
#include "tests/control/law_scenes.h"

namespace hoverguard {
namespace {

using law_scenes::Constant;
using law_scenes::Flight;
using law_scenes::Fly;

LawPlatform Platform(double radius = 0.5) {
  LawPlatform platform;
  platform.vehicle_radius = radius;
  platform.sensing_range = 6.5;
  platform.max_horizontal_accel = 10.0;
  return platform;
}

CbfLaw DefaultLaw(double radius = 0.5) {
  const auto law = MakeCbfLaw(Platform(radius), LawParameters("avoidance.cbf", {}));
  return CbfLaw(Platform(radius), static_cast<const CbfLaw&>(*law).params());
}

Plane PlaneThrough(const Eigen::Vector3d& n, const Eigen::Vector3d& q, int id = 0) {
  return {id, n.normalized(), q.dot(n.normalized())};
}

TEST(CbfLaw, FactoryDefaultsAndKeys) {
  const auto law = MakeCbfLaw(Platform(0.4), LawParameters("avoidance.cbf", {}));
  EXPECT_EQ(law->name(), "cbf");
  EXPECT_TRUE(law->needs().planes);
  EXPECT_FALSE(law->needs().returns);
  const CbfLawParams& p = static_cast<const CbfLaw&>(*law).params();
  EXPECT_DOUBLE_EQ(p.d_s, 0.9);  // vehicle radius 0.4 + 0.5 m margin
  EXPECT_DOUBLE_EQ(p.alpha, 1.0);
  EXPECT_DOUBLE_EQ(p.v_max, 10.0);
  const auto set = MakeCbfLaw(Platform(), LawParameters("avoidance.cbf",
                                                        {{"d_s", "2"}, {"alpha", "0.5"}, {"v_max", "4"}}));
  EXPECT_DOUBLE_EQ(static_cast<const CbfLaw&>(*set).params().d_s, 2.0);
  EXPECT_DOUBLE_EQ(static_cast<const CbfLaw&>(*set).params().alpha, 0.5);
  EXPECT_DOUBLE_EQ(static_cast<const CbfLaw&>(*set).params().v_max, 4.0);
  try {
    MakeCbfLaw(Platform(), LawParameters("avoidance.cbf", {{"cp_dist", "2"}}));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "avoidance.cbf.cp_dist = '2': not a parameter of this law");
  }
  try {
    MakeCbfLaw(Platform(), LawParameters("avoidance.cbf", {{"alpha", "-1"}}));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "avoidance.cbf.alpha = -1: must be finite and > 0");
  }
}

// One plane: the QP's solution is u_nom + max(0, -alpha h - n^T u_nom) n, i.e. the paper's
// sigma n0 with sigma = max(0, eta - alpha h), eta = -<x_dot_xi, n0> (eq. (9)).
TEST(CbfLaw, OnePlaneIsTheClosedFormSigmaN0) {
  const CbfLaw law = DefaultLaw();
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int active = 0;
  for (int trial = 0; trial < 500; ++trial) {
    const Eigen::Vector3d n = Eigen::Vector3d(u(rng), u(rng), 0.3 * u(rng)).normalized();
    const Plane plane = PlaneThrough(n, Eigen::Vector3d(u(rng), u(rng), u(rng)) * 4.0, 7);
    const Eigen::Vector3d p(u(rng), u(rng), u(rng)), stick = 3.0 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    const double h = plane.Distance(p) - law.params().d_s;
    const double sigma = std::max(0.0, Eta(stick, plane.n_I) - law.params().alpha * h);
    const CbfSolution s = law.Solve({plane}, p, stick);
    ASSERT_EQ(s.status, SmallQpStatus::kOptimal);
    EXPECT_LT((s.u - (stick + sigma * plane.n_I)).norm(), 1e-12);
    EXPECT_NEAR(s.sigma_max, sigma, 1e-12);
    EXPECT_EQ(s.sigma_max_plane, sigma > 0.0 ? 7 : -1);
    active += sigma > 0.0;
  }
  EXPECT_GT(active, 100);
  EXPECT_LT(active, 400);
}

// Two planes, each 2 m away (h = 1 m): summing the single-plane corrections is not the QP's
// solution. Normals 60 deg apart (an inside corner): the sum over-corrects (each plane's
// correction already helps the other); 120 deg apart (a wedge): the sum violates a constraint.
// The QP meets both with equality in both cases.
TEST(CbfLaw, TwoPlanesNeedTheQpNotTheSumOfCorrections) {
  const CbfLaw law = DefaultLaw();
  const double alpha = law.params().alpha, d_s = law.params().d_s, h = 2.0 - d_s;
  const Eigen::Vector3d p(0.0, 0.0, -2.0), n1(-1.0, 0.0, 0.0);
  struct Case { Eigen::Vector3d n2, stick; };
  const Case corner{{-0.5, -std::sqrt(3.0) / 2.0, 0.0}, {3.0, 1.0, 0.0}};
  const Case wedge{{0.5, -std::sqrt(3.0) / 2.0, 0.0}, {1.5, 2.0, 0.0}};
  for (int k = 0; k < 2; ++k) {
    const Case& c = k == 0 ? corner : wedge;
    const std::vector<Plane> planes = {PlaneThrough(n1, p - 2.0 * n1, 1),
                                       PlaneThrough(c.n2, p - 2.0 * c.n2, 2)};
    Eigen::Vector3d sum = c.stick;
    for (const Plane& plane : planes) {
      sum += std::max(0.0, -alpha * (plane.Distance(p) - d_s) - plane.n_I.dot(c.stick)) * plane.n_I;
    }
    const CbfSolution s = law.Solve(planes, p, c.stick);
    ASSERT_EQ(s.status, SmallQpStatus::kOptimal);
    EXPECT_EQ(s.active_planes, 2);
    EXPECT_NEAR(n1.dot(s.u), -alpha * h, 1e-12);
    EXPECT_NEAR(c.n2.dot(s.u), -alpha * h, 1e-12);
    EXPECT_NEAR(s.u.z(), 0.0, 1e-12);
    if (k == 0) {
      // Hand values: sum = (0.317, -0.183), u* = (1, 0.577): 0.89 m/s more intrusive.
      EXPECT_GE(std::min(n1.dot(sum), c.n2.dot(sum)), -alpha * h - 1e-12);
      EXPECT_NEAR((s.u - Eigen::Vector3d(1.0, 1.0 / std::sqrt(3.0), 0.0)).norm(), 0.0, 1e-12);
      EXPECT_NEAR((sum - c.stick).norm() - (s.u - c.stick).norm(), 0.888, 1e-3);
    } else {
      EXPECT_NEAR(c.n2.dot(sum), -alpha * h - 0.232, 1e-3);  // 0.23 m/s beyond the barrier
    }
  }
}

// A corridor narrower than 2 d_s at its centre: no velocity satisfies both walls. Reported as
// infeasible; the fallback relaxes both by the same slack alpha |h| and keeps the stick along it.
TEST(CbfLaw, InfeasibleCorridorFallsBackToLeastViolation) {
  LawPlatform platform = Platform();
  const CbfLaw law(platform, {1.6, 1.0, 10.0});  // d_s 1.6 m > the 1.5 m half width
  const std::vector<Plane> planes = {{0, -Eigen::Vector3d::UnitY(), -1.5},
                                     {1, Eigen::Vector3d::UnitY(), -1.5}};
  const Eigen::Vector3d p(0.0, 0.1, -2.0), stick(2.0, 0.5, 0.0);
  const CbfSolution s = law.Solve(planes, p, stick);
  EXPECT_EQ(s.status, SmallQpStatus::kInfeasible);
  // Rows: -u_y + t >= 0.2 (h = 1.4 - 1.6), u_y + t >= 0.0 (h = 1.6 - 1.6): t* = 0.1, u_y = -0.1.
  EXPECT_NEAR(s.slack, 0.1, 1e-5);
  EXPECT_NEAR(s.u.y(), -0.1, 1e-5);
  EXPECT_NEAR(s.u.x(), 2.0, 1e-12);
  EXPECT_NEAR(s.u.z(), 0.0, 1e-12);
  // Push-back beyond the box: 3 m inside d_s with alpha 5 asks 15 m/s > v_max 10 m/s.
  const CbfLaw strong(platform, {4.0, 5.0, 10.0});
  const CbfSolution b = strong.Solve({{0, -Eigen::Vector3d::UnitX(), -1.0}}, Eigen::Vector3d::Zero(),
                                     Eigen::Vector3d(1.0, 0.0, 0.0));
  EXPECT_EQ(b.status, SmallQpStatus::kInfeasible);
  EXPECT_NEAR(b.u.x(), -10.0, 1e-9);  // the box stays hard
  EXPECT_NEAR(b.slack, 5.0, 1e-5);
}

TEST(CbfLaw, NoObstacleLeavesThePrefilteredStick) {
  const CbfLaw law = DefaultLaw();
  const Flight f = Fly(law, Platform(), law_scenes::NoData(), Constant({2.0, 0.0, 0.0}));
  for (const LawOutput& out : f.outputs) {
    EXPECT_FALSE(out.intervening);
    EXPECT_EQ(out.correction_I, Eigen::Vector3d::Zero());
    EXPECT_EQ(out.planes, 0);
  }
  EXPECT_NEAR(f.v.back().x(), 2.0, 1e-6);
}

// Behaviour on the canonical scenes (vehicle radius 0.5 m: d_s = 1 m), kinematic flight.

TEST(CbfLaw, WallHeadOnStopsAtDsWithoutOvershoot) {
  const CbfLaw law = DefaultLaw();
  for (double speed : {1.0, 2.0, 4.0}) {
    SCOPED_TRACE(speed);
    const Flight f = Fly(law, Platform(), law_scenes::WallHeadOn(), Constant({speed, 0.0, 0.0}));
    // h decays as e^{-alpha t} once the constraint binds: the vehicle creeps to d_s = 1 m (x = 9)
    // and never crosses it (measured minimum 1.000-1.002 m: the prefilter's and the vehicle's lags
    // cost nothing at alpha = 1/s).
    EXPECT_GT(f.min_distance, 1.0 - 1e-3);
    EXPECT_NEAR(f.p_end.x(), 9.0, 0.01);
    EXPECT_LT(f.v.back().norm(), 0.01);
    EXPECT_TRUE(f.outputs.back().intervening);
    EXPECT_EQ(f.outputs.back().sigma_max_plane, 0);
    EXPECT_NEAR(f.outputs.back().sigma_max, speed, 0.01);  // lambda = the stick's normal part
  }
}

TEST(CbfLaw, WallAt45SlidesAlongAtTheTangentialStick) {
  const CbfLaw law = DefaultLaw();
  for (double speed : {2.0, 4.0}) {
    SCOPED_TRACE(speed);
    const Flight f = Fly(law, Platform(), law_scenes::WallAt45(), Constant({speed, 0.0, 0.0}));
    // The normal part is removed, the tangential part (speed / sqrt 2 along (1, -1) / sqrt 2) kept.
    EXPECT_GT(f.min_distance, 1.0 - 1e-3);
    EXPECT_NEAR(f.v.back().x(), speed / 2.0, 1e-3);
    EXPECT_NEAR(f.v.back().y(), -speed / 2.0, 1e-3);
    const Eigen::Vector3d n = Eigen::Vector3d(-1.0, -1.0, 0.0).normalized();
    EXPECT_NEAR(f.p_end.dot(n) - n.dot(Eigen::Vector3d(10.0, 0.0, 0.0)), 1.0, 0.01);
  }
}

TEST(CbfLaw, InsideCornerStopsStuckAtDsFromBothWalls) {
  const CbfLaw law = DefaultLaw();
  const Flight f = Fly(law, Platform(), law_scenes::InsideCorner(),
                       Constant({std::sqrt(2.0), std::sqrt(2.0), 0.0}));
  // Both rows active, u* = 0: stuck at (9, 9), the stick still pushing (no ping-pong: the
  // reference settles monotonically).
  EXPECT_GT(f.min_distance, 1.0 - 1e-3);
  EXPECT_NEAR(f.p_end.x(), 9.0, 0.01);
  EXPECT_NEAR(f.p_end.y(), 9.0, 0.01);
  EXPECT_LT(f.v.back().norm(), 0.01);
  EXPECT_LT(f.outputs.back().limited_I.norm(), 0.01);
  double x_max = 0.0;
  for (const Eigen::Vector3d& p : f.p) x_max = std::max(x_max, p.x());
  EXPECT_LT(x_max, 9.0 + 1e-3);
}

TEST(CbfLaw, CorridorOf3mPassesUntouchedAndNarrowDsIsInfeasible) {
  const CbfLaw law = DefaultLaw();
  const Flight f = Fly(law, Platform(), law_scenes::Corridor3m(), Constant({2.0, 0.0, 0.0}));
  // d_s = 1 m < 1.5 m: along the centre line n_i^T u = 0 >= -alpha h_i, never intervenes.
  EXPECT_NEAR(f.min_distance, 1.5, 1e-9);
  EXPECT_NEAR(f.v.back().x(), 2.0, 1e-6);
  for (const LawOutput& out : f.outputs) EXPECT_FALSE(out.intervening);
  // d_s = 1.6 m > 1.5 m: infeasible on the centre line; the fallback keeps the stick's x and
  // centres the vehicle (equal violations), so the flight goes on through.
  const CbfLaw wide(Platform(), {1.6, 1.0, 10.0});
  EXPECT_EQ(wide.Solve(law_scenes::Corridor3m().PlanesNear({0, 0, -2}, 6.5), {0, 0, -2}, {2, 0, 0}).status,
            SmallQpStatus::kInfeasible);
  const Flight g = Fly(wide, Platform(), law_scenes::Corridor3m(), Constant({2.0, 0.3, 0.0}));
  EXPECT_NEAR(g.v.back().x(), 2.0, 1e-6);
  EXPECT_NEAR(g.p_end.y(), 0.0, 1e-3);
}

TEST(CbfLaw, TwoTrunksBlockUnlessTheGapExceeds2Ds) {
  // The 1.2 m gap's half width is 0.6 m. With d_s = 1 m the vehicle stops where both trunks are
  // d_s away: sqrt((10 - x)^2 + 0.9^2) - 0.3 = 1, x = 10 - sqrt(0.88) = 9.062.
  const CbfLaw law = DefaultLaw();
  for (double speed : {1.0, 2.0}) {
    SCOPED_TRACE(speed);
    const Flight f = Fly(law, Platform(), law_scenes::TwoTrunks(), Constant({speed, 0.0, 0.0}));
    EXPECT_NEAR(f.p_end.x(), 10.0 - std::sqrt(0.88), 0.01);
    EXPECT_GT(f.min_distance, 1.0 - 1e-2);
  }
  // Vehicle radius 0.05 m (d_s = 0.55 m < 0.6 m): it passes, slowed in the gap.
  const CbfLaw small = DefaultLaw(0.05);
  const Flight f = Fly(small, Platform(0.05), law_scenes::TwoTrunks(), Constant({2.0, 0.0, 0.0}));
  EXPECT_GT(f.p_end.x(), 15.0);
  EXPECT_GT(f.min_distance, 0.55 - 1e-2);
  EXPECT_LE(f.min_distance, 0.6 + 1e-4);  // it flies the gap's centre line
}

}  // namespace
}  // namespace hoverguard
