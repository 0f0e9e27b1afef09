// The composite (log-sum-exp, relative degree 2) CBF filter ("cbf_composite"): its barrier and
// Lie derivatives against finite differences along the double integrator, the source's point
// formula, the smooth-minimum bounds, the closed-form QP, and the canonical scenes.
#include "control/cbf_composite_law.h"

#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "tests/control/law_scenes.h"

namespace hoverguard {
namespace {

using law_scenes::Constant;
using law_scenes::Flight;
using law_scenes::Fly;

LawPlatform Platform() {
  LawPlatform platform;
  platform.vehicle_radius = 0.5;
  platform.sensing_range = 6.5;
  platform.max_horizontal_accel = 10.0;
  return platform;
}

const CbfCompositeLaw& Law() {
  static const CbfCompositeLaw law(Platform(), CbfCompositeLawParams{});
  return law;
}

TEST(CbfCompositeLaw, FactoryTakesTheSourceDefaults) {
  const auto law = MakeCbfCompositeLaw(Platform(), LawParameters("avoidance.cbf_composite", {}));
  EXPECT_EQ(law->name(), "cbf_composite");
  EXPECT_TRUE(law->needs().planes);
  const CbfCompositeLawParams& p = static_cast<const CbfCompositeLaw&>(*law).params();
  // ntnu-arl composite_cbf config/sim.yaml.
  EXPECT_EQ(p.epsilon, 0.7);
  EXPECT_EQ(p.pole_0, -2.5);
  EXPECT_EQ(p.kappa, 70.0);
  EXPECT_EQ(p.gamma, 40.0);
  EXPECT_EQ(p.alpha, 2.0);
  EXPECT_EQ(p.clamp_xy, 3.0);
  EXPECT_EQ(p.clamp_z, 3.0);
  EXPECT_EQ(p.lp_gain_out, 0.6);
  EXPECT_EQ(p.ctrl_freq, 100.0);
  EXPECT_EQ(p.obs_to, 1.0);
  EXPECT_EQ(p.k_v, 1.8);
  // 0.4^(100 t) = exp(-t / tau): tau = 1 / (100 ln 2.5) = 10.91 ms.
  EXPECT_NEAR(p.OutputTimeConstant(), 0.0109136, 1e-6);
  const auto set = MakeCbfCompositeLaw(
      Platform(), LawParameters("avoidance.cbf_composite", {{"epsilon", "1.2"}, {"kappa", "30"}}));
  EXPECT_EQ(static_cast<const CbfCompositeLaw&>(*set).params().epsilon, 1.2);
  EXPECT_EQ(static_cast<const CbfCompositeLaw&>(*set).params().kappa, 30.0);
  try {
    MakeCbfCompositeLaw(Platform(), LawParameters("avoidance.cbf_composite", {{"d_s", "1"}}));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "avoidance.cbf_composite.d_s = '1': not a parameter of this law");
  }
  try {
    MakeCbfCompositeLaw(Platform(), LawParameters("avoidance.cbf_composite", {{"pole_0", "2.5"}}));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "avoidance.cbf_composite.pole_0 = 2.5: must be < 0");
  }
}

std::vector<Plane> RandomPlanes(std::mt19937_64& rng, int count) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Plane> planes;
  for (int i = 0; i < count; ++i) {
    const Eigen::Vector3d n = Eigen::Vector3d(u(rng), u(rng), 0.2 * u(rng)).normalized();
    // 0.8..4 m from the origin, the vehicle near it.
    planes.push_back({i, n, -(2.4 + 1.6 * u(rng))});
  }
  return planes;
}

// dh/dt along p_dot = v, v_dot = a equals L_f h + L_g h^T a (central differences).
TEST(CbfCompositeLaw, LieDerivativesMatchFiniteDifferences) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const std::vector<Plane> planes = RandomPlanes(rng, 1 + trial % 6);
    const Eigen::Vector3d p(0.3 * u(rng), 0.3 * u(rng), 0.1 * u(rng));
    const Eigen::Vector3d v(2.0 * u(rng), 2.0 * u(rng), 0.5 * u(rng)), a(u(rng), u(rng), u(rng));
    const CompositeCbfTerms at = Law().Filter(planes, p, v, Eigen::Vector3d::Zero());
    const double dt = 1e-5;
    const double h_plus = Law().Filter(planes, p + v * dt + 0.5 * a * dt * dt, v + a * dt, {0, 0, 0}).h;
    const double h_minus = Law().Filter(planes, p - v * dt + 0.5 * a * dt * dt, v - a * dt, {0, 0, 0}).h;
    const double rate = (h_plus - h_minus) / (2.0 * dt);
    EXPECT_NEAR(at.Lf_h + at.Lg_h.dot(a), rate, 1e-5 * (1.0 + std::abs(rate)));
  }
}

// One plane approached head-on (v along n): the plane's derivatives equal the source's for the
// fixed point r = -d n, and h = gamma tanh(nu1 / gamma) with nu1 = -2 r^T v - p0 (|r|^2 - eps^2).
TEST(CbfCompositeLaw, OnePlaneHeadOnIsTheSourcesPointFormula) {
  const CbfCompositeLawParams& p = Law().params();
  const Plane plane{3, -Eigen::Vector3d::UnitX(), -5.0};  // x = 5
  const Eigen::Vector3d pos(1.2, 0.0, -2.0), v(1.5, 0.0, 0.0);
  const Eigen::Vector3d r = Eigen::Vector3d(5.0, 0.0, -2.0) - pos;  // obstacle minus vehicle
  const double nu1 = -2.0 * r.dot(v) - p.pole_0 * (r.squaredNorm() - p.epsilon * p.epsilon);
  const double th = std::tanh(nu1 / p.gamma);
  const CompositeCbfTerms t = Law().Filter({plane}, pos, v, Eigen::Vector3d::Zero());
  EXPECT_NEAR(t.h, p.gamma * th, 1e-12);
  EXPECT_NEAR(t.Lf_h, (1.0 - th * th) * 2.0 * (v + p.pole_0 * r).dot(v), 1e-12);
  EXPECT_LT((t.Lg_h - (1.0 - th * th) * (-2.0 * r)).norm(), 1e-12);
  EXPECT_EQ(t.heaviest_plane, 3);
}

// The smooth minimum: min_i g_i - (gamma / kappa) ln N <= h <= min_i g_i, g_i = gamma tanh(nu1_i / gamma).
TEST(CbfCompositeLaw, LogSumExpIsAConservativeMinimum) {
  std::mt19937_64 rng(6);
  const CbfCompositeLawParams& p = Law().params();
  for (int count : {1, 2, 5, 50}) {
    const std::vector<Plane> planes = RandomPlanes(rng, count);
    const Eigen::Vector3d pos = Eigen::Vector3d::Zero(), v(1.0, -0.5, 0.0);
    double g_min = 1e300;
    for (const Plane& plane : planes) {
      const double d = plane.Distance(pos);
      const double nu1 = 2.0 * d * plane.n_I.dot(v) - p.pole_0 * (d * d - p.epsilon * p.epsilon);
      g_min = std::min(g_min, p.gamma * std::tanh(nu1 / p.gamma));
    }
    const double h = Law().Filter(planes, pos, v, Eigen::Vector3d::Zero()).h;
    EXPECT_LE(h, g_min + 1e-12);
    EXPECT_GE(h, g_min - p.gamma / p.kappa * std::log(count) - 1e-12);
  }
}

// When the filter acts (and the clamp does not), the barrier condition holds with equality:
// L_f h + L_g h^T a + alpha h = 0; otherwise a = a_nom.
TEST(CbfCompositeLaw, ClosedFormQpMeetsTheBarrierConditionWithEquality) {
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int active = 0, clamped = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const std::vector<Plane> planes = RandomPlanes(rng, 1 + trial % 4);
    const Eigen::Vector3d v(3.0 * u(rng), 3.0 * u(rng), 0.0), a_nom(2.0 * u(rng), 2.0 * u(rng), 0.0);
    const CompositeCbfTerms t = Law().Filter(planes, Eigen::Vector3d::Zero(), v, a_nom);
    const double condition = t.Lf_h + t.Lg_h.dot(t.a_unclamped) + Law().params().alpha * t.h;
    if (t.eta > 0.0) {
      ++active;
      EXPECT_NEAR(condition, 0.0, 1e-9 * (1.0 + std::abs(t.Lf_h)));
    } else {
      EXPECT_EQ(t.a_unclamped, a_nom);
      EXPECT_GE(condition, -1e-9);
    }
    const bool within = t.a_unclamped.cwiseAbs().maxCoeff() <= 3.0;
    clamped += !within;
    if (within) { EXPECT_EQ(t.a, t.a_unclamped); }
    EXPECT_LE(t.a.cwiseAbs().maxCoeff(), 3.0);
  }
  EXPECT_GT(active, 40);
  EXPECT_GT(clamped, 10);
}

TEST(CbfCompositeLaw, NoPlanesOrStalePlanesPassTheStickThrough) {
  const Flight f = Fly(Law(), Platform(), law_scenes::NoData(), Constant({2.0, 0.0, 0.0}));
  for (const LawOutput& out : f.outputs) {
    EXPECT_EQ(out.correction_I, Eigen::Vector3d::Zero());
    EXPECT_FALSE(out.intervening);
  }
  EXPECT_NEAR(f.v.back().x(), 2.0, 1e-6);
  // Planes delivered at t = 0 and never again are dropped after obs_to = 1 s.
  LawVehicleState vehicle;
  auto state = Law().Initial(vehicle);
  PerceivedObstacles obstacles;
  obstacles.planes = {{0, -Eigen::Vector3d::UnitX(), -1.0}};
  Law().Deliver(*state, obstacles, vehicle);
  EXPECT_EQ(Law().Evaluate(*state, {1, 0, 0}, vehicle).planes, 1);
  vehicle.t = 1.01;
  EXPECT_EQ(Law().Evaluate(*state, {1, 0, 0}, vehicle).planes, 0);
}

// Behaviour on the canonical scenes (kinematic flight). Equilibria are analytic: at rest
// nu1_i = -p0 (d_i^2 - eps^2), and the filter settles where h = 0.
TEST(CbfCompositeLaw, WallHeadOnStopsAtEpsilon) {
  for (double speed : {1.0, 2.0, 4.0}) {
    SCOPED_TRACE(speed);
    const Flight f = Fly(Law(), Platform(), law_scenes::WallHeadOn(), Constant({speed, 0.0, 0.0}));
    // One plane: h = 0 at d = eps = 0.7 m (x = 9.3), whatever the vehicle's radius (0.5 m here:
    // 0.2 m of clearance). Measured minimum 0.700-0.704 m; at 1 m/s still creeping after 12 s.
    EXPECT_GT(f.min_distance, 0.7 - 2e-3);
    EXPECT_NEAR(f.p_end.x(), 9.3, speed == 1.0 ? 0.01 : 2e-3);
    EXPECT_LT(f.v.back().norm(), 0.01);
    EXPECT_TRUE(f.outputs.back().intervening);
    EXPECT_EQ(f.outputs.back().sigma_max_plane, 0);
  }
}

TEST(CbfCompositeLaw, WallAt45SlidesAlong) {
  const Flight f = Fly(Law(), Platform(), law_scenes::WallAt45(), Constant({2.0, 0.0, 0.0}));
  const Eigen::Vector3d n = Eigen::Vector3d(-1.0, -1.0, 0.0).normalized();
  EXPECT_GT(f.min_distance, 0.7 - 2e-3);
  EXPECT_NEAR(f.p_end.dot(n) - n.dot(Eigen::Vector3d(10.0, 0.0, 0.0)), 0.7, 2e-3);
  EXPECT_NEAR(f.v.back().x(), 1.0, 1e-3);  // the tangential part of the stick, kept
  EXPECT_NEAR(f.v.back().y(), -1.0, 1e-3);
}

TEST(CbfCompositeLaw, InsideCornerStuckWhereTheSmoothMinimumVanishes) {
  // Two equal planes lower h by (gamma / kappa) ln 2: rest where gamma tanh(-p0 (d^2 - eps^2) /
  // gamma) = (gamma / kappa) ln 2, d = 0.805 m from both walls (x = y = 9.195), stick pushing.
  const double g = 40.0, k = 70.0;
  const double nu = g * std::atanh(std::log(2.0) / k);
  const double d = std::sqrt(nu / 2.5 + 0.49);
  for (double speed : {2.0, 4.0}) {
    SCOPED_TRACE(speed);
    const double c = speed / std::sqrt(2.0);
    const Flight f = Fly(Law(), Platform(), law_scenes::InsideCorner(), Constant({c, c, 0.0}));
    EXPECT_NEAR(f.p_end.x(), 10.0 - d, 2e-3);
    EXPECT_NEAR(f.p_end.y(), 10.0 - d, 2e-3);
    EXPECT_GT(f.min_distance, d - 2e-3);
    EXPECT_LT(f.v.back().norm(), 0.01);
  }
}

TEST(CbfCompositeLaw, CorridorPassesButTheClampSlowsTheStart) {
  for (double speed : {2.0, 4.0}) {
    SCOPED_TRACE(speed);
    const Flight f = Fly(Law(), Platform(), law_scenes::Corridor3m(), Constant({speed, 0.0, 0.0}));
    EXPECT_NEAR(f.min_distance, 1.5, 1e-9);
    EXPECT_NEAR(f.v.back().x(), speed, 1e-3);
    // The source clamps |a_x| <= 3 m/s^2 whenever a plane is known: the prefiltered stick's
    // 0.271 w U peak (5.4 m/s^2 at 2 m/s) is cut, the reference lags: 0.35 m (2 m/s) and
    // 1.8 m (4 m/s) behind the same flight without planes.
    const Flight free = Fly(Law(), Platform(), law_scenes::NoData(), Constant({speed, 0.0, 0.0}));
    const double lag = free.p_end.x() - f.p_end.x();
    EXPECT_NEAR(lag, speed == 2.0 ? 0.35 : 1.81, 0.05);
  }
}

TEST(CbfCompositeLaw, TwoTrunksBlockTheGap) {
  // eps = 0.7 m > the 0.6 m half gap: the vehicle stops where both trunks give h = 0, 0.805 m
  // from each (as the corner: two equal obstacles), sqrt((10 - x)^2 + 0.81) - 0.3 = 0.805.
  const double d = 0.805;
  const double x = 10.0 - std::sqrt((d + 0.3) * (d + 0.3) - 0.81);
  for (double speed : {1.0, 2.0}) {
    SCOPED_TRACE(speed);
    const Flight f = Fly(Law(), Platform(), law_scenes::TwoTrunks(), Constant({speed, 0.0, 0.0}));
    EXPECT_NEAR(f.p_end.x(), x, speed == 1.0 ? 0.01 : 3e-3);
    EXPECT_GT(f.min_distance, d - 0.01);
  }
}

TEST(CbfCompositeLaw, ReferenceDerivativesAreConsistent) {
  const Flight f = Fly(Law(), Platform(), law_scenes::InsideCorner(), Constant({2.0, 1.0, 0.0}));
  const double dt = Platform().dt_control;
  double worst_a = 0.0, worst_j = 0.0, max_j = 0.0;
  for (std::size_t k = 0; k + 1 < f.outputs.size(); ++k) {
    const VelocityReference& r0 = f.outputs[k].reference;
    const VelocityReference& r1 = f.outputs[k + 1].reference;
    worst_a = std::max(worst_a, ((r1.xdot - r0.xdot) / dt - 0.5 * (r0.xddot + r1.xddot)).norm());
    worst_j = std::max(worst_j, ((r1.xddot - r0.xddot) / dt - 0.5 * (r0.x3 + r1.x3)).norm());
    max_j = std::max(max_j, r0.x3.norm());
  }
  EXPECT_LT(worst_a, 1e-3);
  EXPECT_LT(worst_j, 0.02 * max_j);
  EXPECT_LT(max_j, 60.0);  // bounded: the prefilter's jerk plus the low-passed correction
}

}  // namespace
}  // namespace hoverguard
