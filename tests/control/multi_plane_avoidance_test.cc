#include "control/multi_plane_avoidance.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace hoverguard {
namespace {

// An indoor chi, eq. (18) with kappa* = 8 1/s, d* = 4 m: 8 (4 - d) on (2, 4], 32 / d on (0, 2].
// With kappa = 8 the first-order equilibrium chi(d_e) = kappa eta (Lemma 1) is d_e = 4 - eta for
// eta <= 2 m/s and d_e = 4 / eta beyond.
std::shared_ptr<const ChiFunction> IndoorChi() {
  return std::make_shared<PiecewiseChi>(PiecewiseChi::Params{8.0, 4.0});
}

SigmaFilterParams Mode(SigmaMode mode) {
  SigmaFilterParams params;
  params.mode = mode;
  return params;
}

// The equilibrium distance of one wall pushed at eta: chi(d_e) = eta (Theorem 1), kappa eta
// (Lemma 1), omega0^2 eta (the second-order filter).
double EquilibriumDistance(const MultiPlaneAvoidance& avoidance, double eta) {
  const SigmaFilterParams& p = avoidance.filter().params();
  const double gain = p.mode == SigmaMode::kStatic        ? 1.0
                      : p.mode == SigmaMode::kSecondOrder ? p.omega0 * p.omega0
                                                          : p.kappa;
  return avoidance.filter().chi().Inverse(gain * eta);
}

Plane Wall(int id, const Eigen::Vector3d& n, double c) {
  Plane plane;
  plane.id = id;
  plane.n_I = n.normalized();
  plane.c = c;
  return plane;
}

VelocityReference Joystick(const Eigen::Vector3d& stick) {
  VelocityReference joystick;
  joystick.xdot = stick;
  return joystick;
}

// The vehicle of the closed-loop tests: its velocity follows x_dot_r through a first-order lag,
// v_dot = (x_dot_r - v) / lag, and the planes are exact geometry given by a "tracker" callback.
class ClosedLoop {
 public:
  explicit ClosedLoop(const MultiPlaneAvoidance& avoidance, double lag = 0.2)
      : avoidance_(avoidance), lag_(lag) {}

  // One control step of dt: evaluate eq. (10) at the current state, move, advance the filters.
  MultiPlaneAvoidanceOutput Advance(const Eigen::Vector3d& stick, double dt) {
    const MultiPlaneAvoidanceOutput out = avoidance_.Evaluate(state, Joystick(stick), p, v, a);
    a = (out.reference.xdot - v) / lag_;
    state = avoidance_.Step(state, p, v, a, dt);
    p += dt * v;
    v += dt * a;
    return out;
  }
  void See(const std::vector<Plane>& planes) { state = avoidance_.UpdatePlanes(state, planes, p); }

  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  MultiPlaneAvoidanceState state;

 private:
  const MultiPlaneAvoidance& avoidance_;
  double lag_;
};

constexpr double kDt = 1e-3;
const std::vector<SigmaMode> kClosedLoopModes = {SigmaMode::kFirstOrder, SigmaMode::kStatic,
                                                 SigmaMode::kSecondOrder};

// ---------------------------------------------------------------------------------------------
// Bookkeeping of plane ids.

TEST(MultiPlaneAvoidance, NewPlaneStartsAtZeroSigmaSoTheReferenceDoesNotJump) {
  for (SigmaMode mode : {SigmaMode::kFirstOrder, SigmaMode::kSecondOrder, SigmaMode::kOpticalFlow,
                         SigmaMode::kTelemetryOpticalFlow}) {
    const MultiPlaneAvoidance avoidance(Mode(mode), IndoorChi());
    MultiPlaneAvoidanceState state = avoidance.UpdatePlanes({}, {Wall(3, Eigen::Vector3d::UnitX(), 0)}, Eigen::Vector3d(2.5, 1.5, 0));
    const Eigen::Vector3d p(2.5, 1.5, 0), v(-1, 0, 0);
    for (int k = 0; k < 500; ++k) state = avoidance.Step(state, p, v, Eigen::Vector3d::Zero(), kDt);
    const VelocityReference stick = Joystick(Eigen::Vector3d(-1, -1, 0));
    const auto before = avoidance.Evaluate(state, stick, p, v, Eigen::Vector3d::Zero());
    ASSERT_GT(before.sigma_max, 0.2) << SigmaModeName(mode);
    // Plane 7 (the floor of a corner, d = 1.5 m, deep inside d*) appears.
    state = avoidance.UpdatePlanes(state, {Wall(3, Eigen::Vector3d::UnitX(), 0),
                                           Wall(7, Eigen::Vector3d::UnitY(), 0)}, p);
    ASSERT_EQ(state.planes.size(), 2u);
    EXPECT_EQ(state.planes[1].plane.id, 7);
    EXPECT_EQ(state.planes[1].sigma.sigma, 0.0);
    const auto after = avoidance.Evaluate(state, stick, p, v, Eigen::Vector3d::Zero());
    EXPECT_EQ(after.reference.xdot, before.reference.xdot) << SigmaModeName(mode);
    EXPECT_EQ(after.active, 2);
    // Only the derivatives change: sigma_dot = chi(d) - 0 (first order) starts pushing at once.
    if (mode == SigmaMode::kFirstOrder) {
      EXPECT_NEAR((after.reference.xddot - before.reference.xddot).y(), 32.0 / 1.5, 1e-12);
    }
  }
  // The static mode has no state: sigma = chi(d) appears with the plane (Theorem 1's choice).
  const MultiPlaneAvoidance fixed(Mode(SigmaMode::kStatic), IndoorChi());
  const auto state = fixed.UpdatePlanes({}, {Wall(7, Eigen::Vector3d::UnitY(), 0)}, Eigen::Vector3d(0, 1.5, 0));
  const auto out = fixed.Evaluate(state, {}, Eigen::Vector3d(0, 1.5, 0), Eigen::Vector3d::Zero(),
                                  Eigen::Vector3d::Zero());
  EXPECT_NEAR(out.reference.xdot.y(), 32.0 / 1.5, 1e-12);
}

TEST(MultiPlaneAvoidance, KnownPlaneTakesTheNewGeometryAndKeepsItsFilterState) {
  const MultiPlaneAvoidance avoidance(Mode(SigmaMode::kFirstOrder), IndoorChi());
  MultiPlaneAvoidanceState state =
      avoidance.UpdatePlanes({}, {Wall(5, Eigen::Vector3d::UnitX(), 0), Wall(2, -Eigen::Vector3d::UnitX(), -5)}, Eigen::Vector3d(2, 0, 0));
  ASSERT_EQ(state.planes.size(), 2u);
  EXPECT_EQ(state.planes[0].plane.id, 2);  // by increasing id
  EXPECT_EQ(state.planes[1].plane.id, 5);
  const Eigen::Vector3d p(2.0, 0, 0);
  for (int k = 0; k < 200; ++k) state = avoidance.Step(state, p, {}, {}, kDt);
  const double sigma5 = state.planes[1].sigma.sigma;
  ASSERT_GT(sigma5, 0.0);
  // A refit of plane 5 (slightly tilted, shifted), and plane 2 lost.
  const Plane refit = Wall(5, Eigen::Vector3d(1, 0.05, 0), 0.1);
  state = avoidance.UpdatePlanes(state, {refit}, p);
  ASSERT_EQ(state.planes.size(), 2u);
  EXPECT_FALSE(state.planes[0].present);
  EXPECT_EQ(state.planes[0].plane.c, -5.0);  // its last plane
  EXPECT_TRUE(state.planes[1].present);
  EXPECT_EQ(state.planes[1].plane.n_I, refit.n_I);
  EXPECT_EQ(state.planes[1].plane.c, 0.1);
  EXPECT_EQ(state.planes[1].sigma.sigma, sigma5);
  // Plane 2 seen again: it resumes with its decayed state, not from zero.
  const double sigma2 = state.planes[0].sigma.sigma;
  ASSERT_GT(sigma2, 0.0);
  state = avoidance.UpdatePlanes(state, {refit, Wall(2, -Eigen::Vector3d::UnitX(), -5)}, p);
  EXPECT_TRUE(state.planes[0].present);
  EXPECT_EQ(state.planes[0].sigma.sigma, sigma2);
}

TEST(MultiPlaneAvoidance, LostPlaneDecaysContinuouslyAndIsThenDropped) {
  const MultiPlaneAvoidance avoidance(Mode(SigmaMode::kFirstOrder), IndoorChi(), 1e-4);
  ClosedLoop loop(avoidance);
  loop.p = Eigen::Vector3d(0, 6, 0);
  const Plane wall = Wall(1, Eigen::Vector3d::UnitY(), 0);
  const Eigen::Vector3d stick(1, -1.5, 0);
  loop.See({wall});
  for (int k = 0; k < 15000; ++k) loop.Advance(stick, kDt);  // settled at d_e = 2.5 m
  const double sigma0 = loop.state.planes[0].sigma.sigma;
  EXPECT_NEAR(sigma0, 1.5, 1e-6);  // sigma = eta at the equilibrium
  // The tracker loses the wall (e.g. a dropout): x_dot_r is the same just before and after.
  const auto before = avoidance.Evaluate(loop.state, Joystick(stick), loop.p, loop.v, loop.a);
  loop.See({});
  ASSERT_EQ(loop.state.planes.size(), 1u);
  EXPECT_FALSE(loop.state.planes[0].present);
  const auto after = avoidance.Evaluate(loop.state, Joystick(stick), loop.p, loop.v, loop.a);
  EXPECT_EQ(after.reference.xdot, before.reference.xdot);
  EXPECT_EQ(after.active, 1);  // sigma > 0 still acts
  // Then sigma = sigma0 e^{-kappa t}, x_dot_r moves by at most kappa sigma dt per step, the entry
  // is dropped once sigma and sigma_dot = -kappa sigma are below 1e-4, and x_dot_r -> stick.
  Eigen::Vector3d previous = after.reference.xdot;
  double max_step = 0.0;
  int dropped_at = -1;
  for (int k = 1; k <= 3000 && dropped_at < 0; ++k) {
    const auto out = loop.Advance(stick, kDt);
    max_step = std::max(max_step, (out.reference.xdot - previous).norm());
    previous = out.reference.xdot;
    if (!loop.state.planes.empty()) {
      EXPECT_NEAR(loop.state.planes[0].sigma.sigma, sigma0 * std::pow(1 - 8 * kDt, k), 1e-12);
    } else {
      dropped_at = k;
    }
  }
  EXPECT_LE(max_step, 8.0 * sigma0 * kDt * (1 + 1e-9));
  // sigma (1 - kappa dt)^k < 1e-4 / kappa: k = ln(1.5 * 8 / 1e-4) / -ln(0.992) = 1456
  const int expected = static_cast<int>(std::ceil(std::log(1e-4 / 8 / sigma0) / std::log(1 - 8 * kDt)));
  EXPECT_EQ(dropped_at, expected);
  const auto gone = avoidance.Evaluate(loop.state, Joystick(stick), loop.p, loop.v, loop.a);
  EXPECT_EQ(gone.reference.xdot, stick);
  EXPECT_EQ(gone.active, 0);
  EXPECT_EQ(gone.sigma_max, 0.0);
  std::printf("lost plane: sigma0 = %.4f, dropped after %d steps, max |dx_dot_r| per step %.2e\n",
              sigma0, dropped_at, max_step);
}

TEST(MultiPlaneAvoidance, SumOverTwoPlanesEqualsTwoSingleFilters) {
  for (SigmaMode mode : {SigmaMode::kStatic, SigmaMode::kFirstOrder, SigmaMode::kSecondOrder,
                         SigmaMode::kOpticalFlow, SigmaMode::kTelemetryOpticalFlow}) {
    for (bool has_rates : {true, false}) {
      const MultiPlaneAvoidance avoidance(Mode(mode), IndoorChi());
      const SigmaFilter single(Mode(mode), IndoorChi());
      const Plane a = Wall(1, Eigen::Vector3d(1, 0.3, 0), -0.5);
      const Plane b = Wall(2, Eigen::Vector3d(0.2, 1, -0.1), 0.4);
      MultiPlaneMeasurementOptions options;
      options.has_d_dot = options.has_d_ddot = has_rates;
      MultiPlaneAvoidanceState state = avoidance.UpdatePlanes({}, {b, a}, Eigen::Vector3d(4, 3, 0));
      SigmaState sa, sb;
      const auto measure = [&](const Plane& plane, const Eigen::Vector3d& p, const Eigen::Vector3d& v,
                               const Eigen::Vector3d& acc) {
        SigmaMeasurement m;
        m.detected = true;
        m.d = plane.Distance(p);
        m.has_d_dot = has_rates;
        m.d_dot = v.dot(plane.n_I);
        m.has_d_ddot = has_rates;
        m.d_ddot = acc.dot(plane.n_I);
        m.phi_perp = -m.d_dot / m.d;
        return m;
      };
      const VelocityReference joystick{Eigen::Vector3d(-1, -1, 0.2), Eigen::Vector3d(0.1, 0, 0),
                                       Eigen::Vector3d(0, 0.3, 0)};
      Eigen::Vector3d p_end;
      for (int k = 0; k < 2000; ++k) {  // a curved path into the corner of a and b, d > 0.6 m
        const double t = k * kDt;
        const Eigen::Vector3d p(4 - 1.2 * t, 3 - 0.5 * t * t, 0.1 * t);
        const Eigen::Vector3d v(-1.2, -t, 0.1), acc(0, -1, 0);
        ASSERT_GT(std::min(a.Distance(p), b.Distance(p)), 0.6);
        p_end = p;
        const SigmaMeasurement ma = measure(a, p, v, acc), mb = measure(b, p, v, acc);
        const SigmaOutput oa = single.Evaluate(sa, ma), ob = single.Evaluate(sb, mb);
        const auto out = avoidance.Evaluate(state, joystick, p, v, acc, options);
        const Eigen::Vector3d sum = oa.sigma * a.n_I + ob.sigma * b.n_I;
        ASSERT_LE((out.sigma_sum_I - sum).norm(), 1e-12 * (1 + sum.norm())) << SigmaModeName(mode);
        ASSERT_LE((out.reference.xdot - joystick.xdot - sum).norm(), 1e-12 * (1 + sum.norm()));
        const Eigen::Vector3d dsum = oa.sigma_dot * a.n_I + ob.sigma_dot * b.n_I;
        ASSERT_LE((out.reference.xddot - joystick.xddot - dsum).norm(), 1e-12 * (1 + dsum.norm()));
        const Eigen::Vector3d ddsum = oa.sigma_ddot * a.n_I + ob.sigma_ddot * b.n_I;
        ASSERT_LE((out.reference.x3 - joystick.x3 - ddsum).norm(), 1e-12 * (1 + ddsum.norm()));
        EXPECT_EQ(out.sigma_max, std::max(oa.sigma, ob.sigma));
        state = avoidance.Step(state, p, v, acc, kDt, options);
        sa = single.Step(sa, ma, kDt);
        sb = single.Step(sb, mb, kDt);
      }
      EXPECT_GT(avoidance.Evaluate(state, joystick, p_end, {}, {}).sigma_max, 1.0)
          << SigmaModeName(mode);
    }
  }
}

TEST(MultiPlaneAvoidance, UnmeasuredRatesAreSuppliedAsZero) {
  // Simulation 2, case 1: eq. (15) without d_dot gives sigma_ddot = 0, so x_r^(3) = x_xi^(3).
  const MultiPlaneAvoidance avoidance(Mode(SigmaMode::kFirstOrder), IndoorChi());
  MultiPlaneAvoidanceState state = avoidance.UpdatePlanes({}, {Wall(1, Eigen::Vector3d::UnitX(), 0)}, Eigen::Vector3d(3, 0, 0));
  state.planes[0].sigma.sigma = 2.0;
  const Eigen::Vector3d p(3, 0, 0), v(-1, 0, 0);
  MultiPlaneMeasurementOptions none{false, false};
  const auto blind = avoidance.Evaluate(state, {}, p, v, {}, none);
  const auto full = avoidance.Evaluate(state, {}, p, v, {});
  EXPECT_EQ(blind.reference.x3, Eigen::Vector3d::Zero());
  EXPECT_NEAR(full.reference.x3.x(), -8 * (-16 + 8) + (-8) * (-1), 1e-12);  // -k sigma_dot + chi' d_dot
  EXPECT_EQ(blind.reference.xddot, full.reference.xddot);  // sigma_dot = -k sigma + chi(d)
}

// ---------------------------------------------------------------------------------------------
// Closed loop with the lagged vehicle.

// (a) Stick along and into a wall: the vehicle slides along it at the stick's along-wall speed and
// settles at d_e = chi^{-1}(gain eta). eta = 1 and 3 m/s: chi's linear and 1/d branches at d_e. The
// second-order filter (default xi = 2, omega0 = 2 sqrt 2) is flown at eta = 1 only: with the 0.2 s
// lag in the loop its linearisation s (0.2 s + 1)(s^2 + 2 xi w0 s + w0^2) + |chi'(d_e)| has its
// dominant poles at -0.26 +- 0.81i (|chi'| = 8, eta = 1) and -0.13 +- 1.23i (|chi'| = 18, eta = 3),
// and at eta = 3 the vehicle falls into a limit cycle between d* and 0.02 m.
TEST(MultiPlaneAvoidance, SlidesAlongAWallAtTheSticksAlongWallSpeed) {
  for (SigmaMode mode : kClosedLoopModes) {
    for (double eta : {1.0, 3.0}) {
      if (mode == SigmaMode::kSecondOrder && eta > 1.0) continue;
      const MultiPlaneAvoidance avoidance(Mode(mode), IndoorChi());
      ClosedLoop loop(avoidance);
      loop.p = Eigen::Vector3d(0, 6, -1);
      const Plane wall = Wall(1, Eigen::Vector3d::UnitY(), 0);  // y = 0, vehicle on y > 0
      loop.See({wall});
      const Eigen::Vector3d stick(2, -eta, 0);
      double d_min = std::numeric_limits<double>::infinity();
      for (int k = 0; k < 60000; ++k) {
        loop.Advance(stick, kDt);
        d_min = std::min(d_min, wall.Distance(loop.p));
      }
      const double d_e = EquilibriumDistance(avoidance, eta);
      const double d = wall.Distance(loop.p);
      EXPECT_GT(d_min, 0.5 * d_e) << SigmaModeName(mode) << " eta " << eta;
      EXPECT_NEAR(d, d_e, 1e-3) << SigmaModeName(mode) << " eta " << eta;
      EXPECT_NEAR(loop.v.x(), 2.0, 1e-6);  // along the wall: exactly the stick (n has no x)
      EXPECT_NEAR(loop.v.y(), 0.0, 1e-4);  // normal velocity -> 0
      EXPECT_NEAR(loop.v.z(), 0.0, 1e-12);
      std::printf("wall %-12s eta %.0f: d_e %.4f, d(60 s) %.4f, min d %.4f\n", SigmaModeName(mode),
                  eta, d_e, d, d_min);
    }
  }
}

// (b) Inside corner, two perpendicular walls, stick into the corner: each wall settles at its own
// equilibrium without oscillating, and steering out leaves at once. The first-order mode (15) is
// overdamped enough to reverse at most once per axis; the static mode's loop 0.2 s^2 + s + |chi'|
// is underdamped (zeta = 0.40 at |chi'| = 8) and rings, decaying. The second-order mode is left out
// for the reason given above (at eta = 2.5 m/s it does not settle).
TEST(MultiPlaneAvoidance, InsideCornerSettlesWithoutOscillationAndLetsGo) {
  for (SigmaMode mode : {SigmaMode::kFirstOrder, SigmaMode::kStatic}) {
    const MultiPlaneAvoidance avoidance(Mode(mode), IndoorChi());
    ClosedLoop loop(avoidance);
    loop.p = Eigen::Vector3d(6, 6, -1);
    const Plane wall_x = Wall(1, Eigen::Vector3d::UnitX(), 0), wall_y = Wall(2, Eigen::Vector3d::UnitY(), 0);
    loop.See({wall_x, wall_y});
    const Eigen::Vector3d into(-1.5, -2.5, 0);
    const double de_x = EquilibriumDistance(avoidance, 1.5), de_y = EquilibriumDistance(avoidance, 2.5);
    double min_x = 1e9, min_y = 1e9;
    int reversals = 0;  // sign changes of the velocity (beyond 1 mm/s) of either axis
    Eigen::Vector3d last_sign = Eigen::Vector3d::Zero();
    double late_amplitude = 0.0;  // peak |d - d_e| over the last 10 s
    for (int k = 0; k < 20000; ++k) {
      loop.Advance(into, kDt);
      min_x = std::min(min_x, wall_x.Distance(loop.p));
      min_y = std::min(min_y, wall_y.Distance(loop.p));
      for (int j = 0; j < 2; ++j) {
        if (std::abs(loop.v[j]) < 1e-3) continue;
        const double s = loop.v[j] > 0 ? 1 : -1;
        if (last_sign[j] != 0 && s != last_sign[j]) ++reversals;
        last_sign[j] = s;
      }
      if (k >= 10000) {
        late_amplitude = std::max({late_amplitude, std::abs(wall_x.Distance(loop.p) - de_x),
                                   std::abs(wall_y.Distance(loop.p) - de_y)});
      }
    }
    EXPECT_NEAR(wall_x.Distance(loop.p), de_x, 1e-3) << SigmaModeName(mode);
    EXPECT_NEAR(wall_y.Distance(loop.p), de_y, 1e-3) << SigmaModeName(mode);
    if (mode == SigmaMode::kFirstOrder) {
      EXPECT_LE(reversals, 2);  // at most one overshoot per axis
    }
    EXPECT_LT(late_amplitude, 1e-3) << SigmaModeName(mode);
    EXPECT_GT(min_x, 0.8 * de_x) << SigmaModeName(mode);
    EXPECT_GT(min_y, 0.8 * de_y) << SigmaModeName(mode);
    // Steering out: both distances grow from the first instant and gain 1 m within a second.
    const Eigen::Vector3d out(2, 2, 0);
    const double x0 = wall_x.Distance(loop.p), y0 = wall_y.Distance(loop.p);
    double prev_x = x0, prev_y = y0, t_leave = -1;
    for (int k = 1; k <= 3000; ++k) {
      loop.Advance(out, kDt);
      const double x = wall_x.Distance(loop.p), y = wall_y.Distance(loop.p);
      EXPECT_GE(x, prev_x - 1e-12);
      EXPECT_GE(y, prev_y - 1e-12);
      prev_x = x;
      prev_y = y;
      if (t_leave < 0 && x > x0 + 1 && y > y0 + 1) t_leave = k * kDt;
    }
    EXPECT_GT(t_leave, 0.0) << SigmaModeName(mode);
    EXPECT_LT(t_leave, 1.0) << SigmaModeName(mode);
    std::printf("corner %-12s: settled (%.4f, %.4f) vs d_e (%.4f, %.4f), min (%.4f, %.4f), "
                "reversals %d, late amplitude %.1e m, +1 m after %.3f s\n",
                SigmaModeName(mode), x0, y0, de_x, de_y, min_x, min_y, reversals, late_amplitude,
                t_leave);
  }
}

// An acute wedge (walls 60 deg apart) couples the planes: pushed along its bisector at s, the two
// terms cancel the stick when 2 sigma sin(30 deg) = s, i.e. sigma = s, so d_e = chi^{-1}(kappa s) and
// the vehicle rests on the bisector at x = d_e / sin(30 deg).
TEST(MultiPlaneAvoidance, AcuteWedgeSettlesWhereTheTermsCancelTheStick) {
  const MultiPlaneAvoidance avoidance(Mode(SigmaMode::kFirstOrder), IndoorChi());
  ClosedLoop loop(avoidance);
  const double beta = M_PI / 6;
  const Plane left = Wall(1, Eigen::Vector3d(std::sin(beta), -std::cos(beta), 0), 0);
  const Plane right = Wall(2, Eigen::Vector3d(std::sin(beta), std::cos(beta), 0), 0);
  loop.p = Eigen::Vector3d(12, 0.8, -1);  // off the bisector
  loop.See({left, right});
  double d_min = 1e9;
  for (int k = 0; k < 30000; ++k) {
    loop.Advance(Eigen::Vector3d(-1.5, 0, 0), kDt);
    d_min = std::min({d_min, left.Distance(loop.p), right.Distance(loop.p)});
  }
  const double d_e = avoidance.filter().chi().Inverse(8.0 * 1.5);  // 2.5 m
  EXPECT_NEAR(left.Distance(loop.p), d_e, 1e-3);
  EXPECT_NEAR(right.Distance(loop.p), d_e, 1e-3);
  EXPECT_NEAR(loop.p.x(), d_e / std::sin(beta), 2e-3);
  EXPECT_NEAR(loop.p.y(), 0.0, 1e-3);
  EXPECT_LT(loop.v.norm(), 1e-4);
  EXPECT_GT(d_min, 0.8 * d_e);
  std::printf("wedge: d_e %.4f, final (%.4f, %.4f), min d %.4f\n", d_e, loop.p.x(), loop.p.y(), d_min);
}

// (c) A 3 m corridor, both walls within d* = 4 m: flown along at 2 m/s the vehicle passes at the
// stick speed, centres, its lateral oscillation decays, and nothing sticks after the exit. Not the
// second-order mode: centred, the lateral loop gain is 2 |chi'(1.5)| = 28.4, and with the 0.2 s lag
// s (0.2 s + 1)(s^2 + 2 xi w0 s + w0^2) + 28.4 has a pole pair at -0.02 +- 1.52i (damping ratio
// 0.013; without the lag -0.25 +- 1.60i), and entering 0.9 m off centre the vehicle diverges
// through a wall.
TEST(MultiPlaneAvoidance, NarrowCorridorIsFlownThroughCentredAtTheStickSpeed) {
  for (SigmaMode mode : {SigmaMode::kFirstOrder, SigmaMode::kStatic}) {
    const MultiPlaneAvoidance avoidance(Mode(mode), IndoorChi());
    ClosedLoop loop(avoidance);
    const Plane south = Wall(1, Eigen::Vector3d::UnitY(), 0);    // y = 0
    const Plane north = Wall(2, -Eigen::Vector3d::UnitY(), -3);  // y = 3
    const double length = 40.0;                                  // walls for x in [0, 40]
    loop.p = Eigen::Vector3d(-4, 0.6, -1);                       // enters 0.9 m off centre
    loop.v = Eigen::Vector3d(2, 0, 0);
    const Eigen::Vector3d stick(2, 0, 0);
    double d_min = 1e9, peak_early = 0, peak_late = 0;
    int last_seen = -1, exit_step = -1;
    for (int k = 0; k < 30000; ++k) {
      if (k % 100 == 0) {  // a 10 Hz tracker that sees the walls from 1 m before to 1 m after
        const bool visible = loop.p.x() > -1 && loop.p.x() < length + 1;
        loop.See(visible ? std::vector<Plane>{south, north} : std::vector<Plane>{});
        if (visible) last_seen = k;
      }
      const auto out = loop.Advance(stick, kDt);
      ASSERT_NEAR(loop.p.x(), -4 + 2 * (k + 1) * kDt, 1e-9) << SigmaModeName(mode);
      ASSERT_EQ(out.reference.xdot.x(), 2.0);
      const double x = loop.p.x(), off = std::abs(loop.p.y() - 1.5);
      if (x >= 0 && x <= length) {
        d_min = std::min({d_min, south.Distance(loop.p), north.Distance(loop.p)});
        if (x > 2 && x < 12) peak_early = std::max(peak_early, off);
        if (x > 30 && x < length) peak_late = std::max(peak_late, off);
      }
      if (exit_step < 0 && last_seen >= 0 && k > last_seen && loop.state.planes.empty()) exit_step = k;
    }
    EXPECT_GT(d_min, 0.3) << SigmaModeName(mode);
    EXPECT_LT(peak_late, 1e-3) << SigmaModeName(mode);  // centred: y -> 1.5
    EXPECT_LT(peak_late, 0.1 * peak_early + 1e-9);      // the lateral motion decays
    // After the exit both entries are released within 2.5 s and x_dot_r is the stick again.
    EXPECT_GT(exit_step, 0) << SigmaModeName(mode);
    EXPECT_LT((exit_step - last_seen) * kDt, 2.5) << SigmaModeName(mode);
    EXPECT_TRUE(loop.state.planes.empty());
    EXPECT_EQ(avoidance.Evaluate(loop.state, Joystick(stick), loop.p, loop.v, loop.a).reference.xdot,
              stick);
    EXPECT_NEAR(loop.v.y(), 0.0, 1e-3);
    std::printf("corridor %-12s: min d %.4f, |y - 1.5| peak %.3e (x 2-12 m) -> %.3e (x 30-40 m), "
                "released %.2f s after the last sighting, final y %.4f\n",
                SigmaModeName(mode), d_min, peak_early, peak_late, (exit_step - last_seen) * kDt,
                loop.p.y());
  }
}

// (d) Pulling away is never resisted: with the stick away from a near wall, sigma >= 0, so
// <x_dot_r - x_dot_xi, n> >= 0 at every instant and the vehicle leaves at least as fast as a vehicle
// that follows the stick alone.
TEST(MultiPlaneAvoidance, PullingAwayFromAWallIsNeverResisted) {
  for (SigmaMode mode : kClosedLoopModes) {
    const MultiPlaneAvoidance avoidance(Mode(mode), IndoorChi());
    ClosedLoop loop(avoidance);
    const Plane wall = Wall(1, Eigen::Vector3d::UnitY(), 0);
    loop.p = Eigen::Vector3d(0, 5, -1);
    loop.See({wall});
    double min_push = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 15000; ++k) {  // pushed in first, settles near d_e(2.5 m/s)
      const auto out = loop.Advance(Eigen::Vector3d(1, -2.5, 0), kDt);
      min_push = std::min(min_push, out.sigma_sum_I.dot(wall.n_I));
    }
    EXPECT_GE(min_push, 0.0) << SigmaModeName(mode);
    // The free vehicle follows the stick alone from the same state.
    Eigen::Vector3d p_free = loop.p, v_free = loop.v;
    const Eigen::Vector3d away(1, 1.5, 0);
    const double d0 = wall.Distance(loop.p);
    double min_term = std::numeric_limits<double>::infinity(), min_lead = 0;
    for (int k = 0; k < 10000; ++k) {
      const auto out = loop.Advance(away, kDt);
      min_term = std::min(min_term, (out.reference.xdot - away).dot(wall.n_I));
      const Eigen::Vector3d a_free = (away - v_free) / 0.2;
      p_free += kDt * v_free;
      v_free += kDt * a_free;
      min_lead = std::min(min_lead, wall.Distance(loop.p) - wall.Distance(p_free));
      ASSERT_GE(loop.v.dot(wall.n_I), v_free.dot(wall.n_I) - 1e-12) << SigmaModeName(mode) << " " << k;
    }
    EXPECT_GE(min_term, 0.0) << SigmaModeName(mode);
    EXPECT_GE(min_lead, 0.0) << SigmaModeName(mode);
    // Out of range: the stick plus what is left of sigma (the second-order filter's slow pole,
    // -0.76 1/s, leaves 2.5e-3 m/s after 10 s).
    EXPECT_GE(loop.v.y(), 1.5 - 1e-12);
    EXPECT_NEAR(loop.v.y(), 1.5, mode == SigmaMode::kSecondOrder ? 5e-3 : 1e-6);
    std::printf("pull away %-12s: from d %.4f, min <x_dot_r - stick, n> %.3e, lead over free %.4f m\n",
                SigmaModeName(mode), d0, min_term, wall.Distance(loop.p) - wall.Distance(p_free));
  }
}

// ---------------------------------------------------------------------------------------------
// Bad input.

// ---------------------------------------------------------------------------------------------
// One surface counts once (control/plane_merge.h).

TEST(MultiPlaneAvoidance, OneWallGivenAsOneOrFortyCoplanarPlanesFliesTheSameTrajectory) {
  for (SigmaMode mode : kClosedLoopModes) {
    const MultiPlaneAvoidance avoidance(Mode(mode), IndoorChi());
    PlaneMergeParams no_merge;
    no_merge.enabled = false;
    const MultiPlaneAvoidance counting(Mode(mode), IndoorChi(), 1e-4, no_merge);
    ClosedLoop one(avoidance), forty(avoidance), naive(counting);
    for (ClosedLoop* loop : {&one, &forty, &naive}) loop->p = Eigen::Vector3d(6, 0.5, 0);
    const Eigen::Vector3d stick(-2, 0.3, 0);
    double max_diff = 0.0, max_naive_diff = 0.0;
    for (int k = 0; k < 4000; ++k) {
      if (k % 100 == 0) {  // a perception update every 0.1 s
        std::vector<Plane> pieces;
        for (int i = 0; i < 40; ++i) pieces.push_back(Wall(100 + (i + k / 100) % 40, Eigen::Vector3d::UnitX(), 0));
        one.See({Wall(1, Eigen::Vector3d::UnitX(), 0)});
        forty.See(pieces);
        naive.See(pieces);
        ASSERT_EQ(forty.state.planes.size(), 1u);
      }
      const auto a = one.Advance(stick, kDt), b = forty.Advance(stick, kDt), c = naive.Advance(stick, kDt);
      max_diff = std::max(max_diff, (a.reference.xdot - b.reference.xdot).norm());
      max_naive_diff = std::max(max_naive_diff, (a.reference.xdot - c.reference.xdot).norm());
    }
    EXPECT_LE(max_diff, 1e-9) << SigmaModeName(mode);
    EXPECT_GT(max_naive_diff, 1.0) << SigmaModeName(mode);  // counted 40 times, it pushes far harder
    EXPECT_GT(one.p.x(), 1.0);
    std::printf("one wall, 1 vs 40 planes, %-12s: max |dx_dot_r| %.1e (counted 40 times: %.2f m/s)\n",
                SigmaModeName(mode), max_diff, max_naive_diff);
  }
}

TEST(MultiPlaneAvoidance, SurfaceThatSplitsAndMergesAgainNeverJumpsTheReference) {
  const Eigen::Vector3d tilted = Eigen::Vector3d(std::cos(0.14), std::sin(0.14), 0);  // 8 deg
  // The updates: one plane; split into the wall and a tilted piece (beyond the 5 deg merge);
  // merged again under the piece's id 2 with the wall's geometry; given as two pieces 5 cm apart
  // (within merge.offset); then the tilted piece alone, under a new id.
  const std::vector<std::vector<Plane>> updates = {
      {Wall(1, Eigen::Vector3d::UnitX(), 0)},
      {Wall(1, Eigen::Vector3d::UnitX(), 0), Wall(2, tilted, 0)},
      {Wall(2, Eigen::Vector3d::UnitX(), 0)},
      {Wall(4, Eigen::Vector3d::UnitX(), 0.05), Wall(5, Eigen::Vector3d::UnitX(), 0)},
      {Wall(9, tilted, 0)}};
  for (SigmaMode mode : {SigmaMode::kFirstOrder, SigmaMode::kSecondOrder}) {
    const MultiPlaneAvoidance avoidance(Mode(mode), IndoorChi());
    ClosedLoop loop(avoidance);
    loop.p = Eigen::Vector3d(4.5, 0, 0);
    const Eigen::Vector3d stick(-1.5, 0.2, 0);
    double max_jump = 0.0;
    for (std::size_t u = 0; u < updates.size(); ++u) {
      const auto before = avoidance.Evaluate(loop.state, Joystick(stick), loop.p, loop.v, loop.a);
      loop.See(updates[u]);
      const auto after = avoidance.Evaluate(loop.state, Joystick(stick), loop.p, loop.v, loop.a);
      max_jump = std::max(max_jump, (after.reference.xdot - before.reference.xdot).norm());
      if (u == 2) {  // merged again: the wall's entry (id 1, the larger sigma) goes on
        ASSERT_EQ(loop.state.planes.size(), 2u);
        EXPECT_TRUE(loop.state.planes[0].present);
        EXPECT_EQ(loop.state.planes[0].plane.id, 1);
        EXPECT_FALSE(loop.state.planes[1].present);
        EXPECT_GT(after.sigma_max, 0.1);
        EXPECT_EQ(after.sigma_max_plane_id, 1);
      }
      for (int k = 0; k < 700; ++k) loop.Advance(stick, kDt);
    }
    EXPECT_LE(max_jump, 1e-12) << SigmaModeName(mode);
  }
}

// ---------------------------------------------------------------------------------------------
// The bound on the reference (control/reference_bound.h).

TEST(MultiPlaneAvoidance, BoundKeepsTheReferenceWithinLimitsOnAPlaneOneCentimetreAway) {
  ReferenceBoundParams bound;
  bound.max_speed = 10;
  bound.max_accel = 17;
  const Eigen::Vector3d p(0.01, 0, 0), v(-1, 0, 0);  // 1 cm from the wall x = 0, closing
  const VelocityReference stick = Joystick(Eigen::Vector3d(-1, 0.5, 0));
  for (SigmaMode mode : {SigmaMode::kStatic, SigmaMode::kFirstOrder}) {
    const MultiPlaneAvoidance avoidance(Mode(mode), IndoorChi(), 1e-4, PlaneMergeParams{}, bound);
    const MultiPlaneAvoidance unbounded(Mode(mode), IndoorChi());
    MultiPlaneAvoidanceState state = avoidance.UpdatePlanes({}, {Wall(3, Eigen::Vector3d::UnitX(), 0)}, p);
    state.planes[0].sigma.sigma = 3850.0;  // first order: a sigma that chi = 32/d let grow
    const auto out = avoidance.Evaluate(state, stick, p, v, Eigen::Vector3d::Zero());
    const auto raw = unbounded.Evaluate(state, stick, p, v, Eigen::Vector3d::Zero());
    EXPECT_GT(raw.reference.xdot.norm(), 3000.0) << SigmaModeName(mode);  // chi(0.01) = 3200
    EXPECT_NEAR(out.unbounded_speed, raw.reference.xdot.norm(), 1e-9);
    EXPECT_LE(out.reference_speed, 10.0 * (1 + 1e-15));
    EXPECT_EQ(out.reference_speed, out.reference.xdot.norm());
    EXPECT_LE(out.reference.xddot.norm(), 17.0 * (1 + 1e-15));
    EXPECT_TRUE(out.speed_bounded);
    EXPECT_TRUE(out.reference.xdot.x() > 9.0);  // still away from the wall
    EXPECT_EQ(out.sigma_max_plane_id, 3);
    EXPECT_EQ(out.sigma_max, raw.sigma_max);  // sigma itself is the paper's, only x_dot_r is bounded
  }
}

TEST(MultiPlaneAvoidance, RefusesBadParametersAndPlanesNamingThem) {
  const auto error = [](const std::function<void()>& f) -> std::string {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  SigmaFilterParams bad;
  bad.kappa = -1;
  EXPECT_EQ(error([&] { MultiPlaneAvoidance(bad, IndoorChi()); }),
            "avoidance.sigma.kappa = -1: must be finite and > 0");
  EXPECT_EQ(error([&] { MultiPlaneAvoidance(SigmaFilterParams{}, nullptr); }),
            "avoidance.chi: a chi function is required");
  EXPECT_EQ(error([&] { MultiPlaneAvoidance(SigmaFilterParams{}, IndoorChi(), 0.0); }),
            "avoidance.release_sigma = 0: must be finite and > 0");
  const MultiPlaneAvoidance avoidance(SigmaFilterParams{}, IndoorChi());
  EXPECT_EQ(error([&] {
              avoidance.UpdatePlanes({}, {Wall(4, Eigen::Vector3d::UnitX(), 0),
                                          Wall(4, Eigen::Vector3d::UnitY(), 0)}, Eigen::Vector3d::Zero());
            }),
            "avoidance.planes: id 4 is given twice");
  Plane unnormalised;
  unnormalised.id = 9;
  unnormalised.n_I = Eigen::Vector3d(0, 2, 0);
  EXPECT_EQ(error([&] { avoidance.UpdatePlanes({}, {unnormalised}, Eigen::Vector3d::Zero()); }),
            "avoidance.planes[id 9].|n_I| = 2: must be in [0.9999, 1.0001]");
  Plane broken = Wall(3, Eigen::Vector3d::UnitZ(), 0);
  broken.c = std::nan("");
  EXPECT_EQ(error([&] { avoidance.UpdatePlanes({}, {broken}, Eigen::Vector3d::Zero()); }),
            "avoidance.planes[id 3].c = nan: must be finite");
}

}  // namespace
}  // namespace hoverguard
