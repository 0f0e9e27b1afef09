// "ac_avoid" (control/ac_avoid_law.h): parameters, output and what it does on the canonical scenes
// of tests/control/law_scenes.h with an ideal 16 x 1800 scan every 0.1 s, ArduPilot's defaults.
// The numbers asserted are measured; each comment says where they come from.
#include "control/ac_avoid_law.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "tests/control/law_scenes.h"

namespace hoverguard {
namespace {
using namespace law_scenes;

LawPlatform Platform() {
  LawPlatform p;  // 2 ms control, prefilter 10 rad/s, perception every 0.1 s
  p.sensing_range = 40.0;
  return p;
}

std::unique_ptr<AvoidanceLaw> Law(const std::map<std::string, std::string>& values = {}) {
  return MakeAcAvoidLaw(Platform(), LawParameters("avoidance.ac_avoid", values));
}

FlightOptions Options(double duration = 20.0) {
  FlightOptions o;
  o.returns = true;
  o.duration = duration;
  return o;
}

std::size_t At(double t) { return static_cast<std::size_t>(std::lround(t / Platform().dt_control)); }

std::string ErrorOf(const std::map<std::string, std::string>& values) {
  try {
    Law(values);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(AcAvoidLaw, FactoryReadsArduPilotNamesWithTheirDefaults) {
  const std::unique_ptr<AvoidanceLaw> law = Law();
  EXPECT_EQ(law->name(), "ac_avoid");
  EXPECT_TRUE(law->needs().returns);
  EXPECT_FALSE(law->needs().planes);
  const auto& s = static_cast<const AcAvoidLaw&>(*law).settings();
  EXPECT_DOUBLE_EQ(s.margin_cm, 200.0);
  EXPECT_DOUBLE_EQ(s.accel_cmss, 100.0);  // min(LOIT_ACC_MAX 500, AC_AVOID_ACCEL_CMSS_MAX 100)
  EXPECT_DOUBLE_EQ(s.accel_z_cmss, 250.0);
  EXPECT_DOUBLE_EQ(s.kP, 1.0);
  EXPECT_DOUBLE_EQ(s.kP_z, 1.0);
  EXPECT_DOUBLE_EQ(s.backup_deadzone_cm, 10.0);
  EXPECT_DOUBLE_EQ(s.backup_speed_xy_cms, 75.0);
  EXPECT_DOUBLE_EQ(s.backup_speed_z_cms, 75.0);
  EXPECT_DOUBLE_EQ(s.accel_max_cmss, 300.0);
  EXPECT_DOUBLE_EQ(s.dt, 2e-3);
  const auto custom = Law({{"avoid_margin", "1.5"}, {"loit_acc_max", "50"}, {"psc_ne_pos_p", "0"},
                           {"avoid_behave", "0"}, {"prx_filt", "0"}});
  const auto& c = static_cast<const AcAvoidLaw&>(*custom).settings();
  EXPECT_DOUBLE_EQ(c.margin_cm, 150.0);
  EXPECT_DOUBLE_EQ(c.accel_cmss, 50.0);
  EXPECT_DOUBLE_EQ(c.kP, 0.0);
}

TEST(AcAvoidLaw, FactoryRefusesBadValuesAndOtherLawsKeys) {
  EXPECT_EQ(ErrorOf({{"avoid_margin", "-1"}}), "avoidance.ac_avoid.avoid_margin = -1: must be finite and > 0");
  EXPECT_EQ(ErrorOf({{"cp_dist", "2"}}), "avoidance.ac_avoid.cp_dist = '2': not a parameter of this law");
  EXPECT_EQ(ErrorOf({{"avoid_behave", "1"}}),
            "avoidance.ac_avoid.avoid_behave = 1: only 0 (slide, Copter's default) is implemented");
  EXPECT_EQ(ErrorOf({{"prx_filt", "fast"}}), "avoidance.ac_avoid.prx_filt = 'fast': must be a finite number");
  EXPECT_EQ(ErrorOf({{"avoid_accel_max", "-3"}}),
            "avoidance.ac_avoid.avoid_accel_max = -3: must be finite and >= 0");
}

TEST(AcAvoidLaw, WithoutDataTheStickPassesThroughThePrefilter) {
  // Unseen space is free: no face, no obstacle, the stick's own prefiltered path.
  const Flight f = Fly(*Law(), Platform(), NoData(), Constant({2.0, 0.0, 0.0}), Options(12.0));
  for (const LawOutput& out : f.outputs) {
    EXPECT_FALSE(out.intervening);
    EXPECT_EQ(out.planes, 0);
    EXPECT_EQ(out.limited_I, Eigen::Vector3d(2.0, 0.0, 0.0));
    EXPECT_EQ(out.correction_I, Eigen::Vector3d::Zero());
  }
  EXPECT_NEAR(f.v.back().x(), 2.0, 1e-6);
  EXPECT_NEAR(f.p_end.x(), 2.0 * (12.0 - 0.3), 0.01);  // the prefilter's lag 3 / w
}

TEST(AcAvoidLaw, HeadOnWallStopsShortOfTheMarginAndCreepsSideways) {
  // Complaint "slide stops short of the margin" (ArduPilot #11525): the vehicle rests 2.41 m from
  // the wall, 0.41 m outside AVOID_MARGIN = 2 m. The 30 deg lidar's +-15 deg beams fall in layers
  // 1 and 3, whose edge points sit at +-30 deg pitch: the wall appears 10.35 cos 30 cos 22.5 =
  // 0.828 of its distance away horizontally, and 2 / 0.828 = 2.415 m.
  // Pushed straight at it, the 40 sequential slides do not cancel: it creeps to the right.
  const Flight slow = Fly(*Law(), Platform(), WallHeadOn(), Constant({1.0, 0.0, 0.0}), Options());
  EXPECT_NEAR(slow.min_distance, 1.971, 0.01);  // 3 cm inside the margin at most
  EXPECT_NEAR(WallHeadOn().Distance(slow.p_end), 2.410, 0.01);
  EXPECT_NEAR(slow.v.back().x(), 0.0, 0.005);
  EXPECT_NEAR(slow.v.back().y(), 0.051, 0.005);  // east, 5 % of the stick
  EXPECT_NEAR(slow.p_end.y(), 0.75, 0.05);
  EXPECT_NEAR(slow.p_end.z(), -2.0, 1e-6);  // layers 1 and 3 back away up and down alike
  EXPECT_TRUE(slow.outputs.back().intervening);
  EXPECT_EQ(slow.outputs.back().planes, 21);  // obstacles of layers 1-3 next to faces with data

  const Flight fast = Fly(*Law(), Platform(), WallHeadOn(), Constant({2.0, 0.0, 0.0}), Options());
  EXPECT_NEAR(fast.min_distance, 1.617, 0.01);  // 0.38 m inside the margin (PRX_FILT's lag)
  EXPECT_NEAR(WallHeadOn().Distance(fast.p_end), 2.461, 0.01);
  EXPECT_NEAR(fast.v.back().y(), 0.186, 0.01);
  EXPECT_NEAR(fast.p_end.y(), 2.52, 0.05);
}

TEST(AcAvoidLaw, TheMarginBreachAtSpeedIsTheProximityFiltersLag) {
  // PRX_FILT = 0.25 Hz at 10 Hz scans lags a closing distance by v (1 - a) dt / a = 0.64 v s; the
  // same flights unfiltered keep the margin.
  for (const double speed : {1.0, 2.0, 3.0}) {
    const Flight filtered = Fly(*Law(), Platform(), WallHeadOn(), Constant({speed, 0.0, 0.0}), Options());
    const Flight raw = Fly(*Law({{"prx_filt", "0"}}), Platform(), WallHeadOn(),
                           Constant({speed, 0.0, 0.0}), Options());
    EXPECT_GT(raw.min_distance, 2.40) << speed;
    EXPECT_LT(filtered.min_distance, raw.min_distance - 0.4) << speed;
  }
  const Flight f3 = Fly(*Law(), Platform(), WallHeadOn(), Constant({3.0, 0.0, 0.0}), Options());
  EXPECT_NEAR(f3.min_distance, 1.446, 0.01);
}

TEST(AcAvoidLaw, OutputMovesAtMostAvoidAccelMaxAndItsDerivativesAreConsistent) {
  const LawPlatform platform = Platform();
  const Flight f = Fly(*Law(), platform, WallHeadOn(), Constant({2.0, 0.0, 0.0}), Options());
  double max_rate = 0.0, max_accel = 0.0, max_mismatch = 0.0;
  for (std::size_t k = 1; k < f.outputs.size(); ++k) {
    const LawOutput &a = f.outputs[k - 1], &b = f.outputs[k];
    max_rate = std::max(max_rate, (b.limited_I - a.limited_I).norm() / platform.dt_control);
    max_accel = std::max(max_accel, b.reference.xddot.norm());
    // x_ddot_r is the derivative of x_dot_r (trapezoid over one tick).
    max_mismatch = std::max(max_mismatch, ((b.reference.xdot - a.reference.xdot) / platform.dt_control -
                                           0.5 * (a.reference.xddot + b.reference.xddot)).norm());
  }
  EXPECT_LE(max_rate, 3.0 + 1e-9);  // AVOID_ACCEL_MAX = 3 m/s^2
  EXPECT_GT(max_rate, 2.99);        // and it is what limits the output
  EXPECT_NEAR(max_accel, 0.271 * 10.0 * 2.0, 0.01);  // the prefilter's step peak 2 e^-2 w U
  EXPECT_LT(max_mismatch, 1e-3);
}

TEST(AcAvoidLaw, WallAt45DegreesSlidesAlongAtAFractionOfTheTangentialStick) {
  // Stick north into a wall at 45 deg: the tangential part is 0.71 (1.41) m/s; the slides keep
  // 0.46 (0.72) m/s of it, 2.66 (2.83) m from the wall.
  const Flight slow = Fly(*Law(), Platform(), WallAt45(), Constant({1.0, 0.0, 0.0}), Options());
  EXPECT_NEAR(slow.v.back().norm(), 0.463, 0.01);
  EXPECT_NEAR(slow.v.back().x() + slow.v.back().y(), 0.0, 0.01);  // along the wall
  EXPECT_NEAR(WallAt45().Distance(slow.p_end), 2.656, 0.02);
  EXPECT_NEAR(slow.min_distance, 2.344, 0.01);
  const Flight fast = Fly(*Law(), Platform(), WallAt45(), Constant({2.0, 0.0, 0.0}), Options());
  EXPECT_NEAR(fast.v.back().norm(), 0.717, 0.01);
  EXPECT_NEAR(fast.v.back().x() + fast.v.back().y(), 0.0, 0.01);
  EXPECT_NEAR(WallAt45().Distance(fast.p_end), 2.835, 0.02);
  EXPECT_NEAR(fast.min_distance, 2.320, 0.01);
}

TEST(AcAvoidLaw, InsideCornerIsADeadEnd) {
  const double r = std::sqrt(0.5);
  const Flight slow = Fly(*Law(), Platform(), InsideCorner(), Constant({r, r, 0.0}), Options());
  EXPECT_NEAR(slow.p_end.x(), slow.p_end.y(), 1e-3);  // symmetric: no creep along either wall
  EXPECT_NEAR(InsideCorner().Distance(slow.p_end), 2.239, 0.01);
  EXPECT_LT(slow.v.back().norm(), 1e-3);
  const Flight fast = Fly(*Law(), Platform(), InsideCorner(), Constant({2 * r, 2 * r, 0.0}), Options());
  EXPECT_NEAR(InsideCorner().Distance(fast.p_end), 2.097, 0.01);
  EXPECT_NEAR(fast.min_distance, 2.097, 0.01);
  EXPECT_LT(fast.v.back().norm(), 1e-3);
}

TEST(AcAvoidLaw, ThreeMetreCorridorBlocksAtTheEntrance) {
  // Both walls are 1.5 m away, inside the 2 m margin from the first scan: the diagonal obstacles
  // allow nothing forward; it moves 0.17 (0.66) m while the first scans' faces settle, then stays.
  const Flight slow = Fly(*Law(), Platform(), Corridor3m(), Constant({1.0, 0.0, 0.0}), Options());
  EXPECT_NEAR(slow.p_end.x(), 0.165, 0.01);
  EXPECT_LT(slow.v.back().norm(), 0.005);
  const Flight fast = Fly(*Law(), Platform(), Corridor3m(), Constant({2.0, 0.0, 0.0}), Options());
  EXPECT_NEAR(fast.p_end.x(), 0.663, 0.01);
  EXPECT_LT(fast.v.back().norm(), 0.005);
  EXPECT_GT(fast.min_distance, 1.46);  // between the walls it stays centred (back-away cancels)
}

TEST(AcAvoidLaw, TwoTrunksWithAGapNarrowerThanTheMarginStopIt) {
  const Flight slow = Fly(*Law(), Platform(), TwoTrunks(), Constant({1.0, 0.0, 0.0}), Options());
  EXPECT_NEAR(slow.p_end.x(), 7.317, 0.02);  // never reaches the trunks at x = 10
  EXPECT_NEAR(TwoTrunks().Distance(slow.p_end), 2.420, 0.01);
  EXPECT_NEAR(slow.min_distance, 2.202, 0.01);
  const Flight fast = Fly(*Law(), Platform(), TwoTrunks(), Constant({2.0, 0.0, 0.0}), Options());
  EXPECT_NEAR(fast.p_end.x(), 7.285, 0.02);
  EXPECT_NEAR(fast.min_distance, 2.040, 0.01);
  EXPECT_LT(fast.v.back().norm(), 0.01);
}

// Forwards to a law, but perception stops delivering returns at `t_drop`.
class DropoutLaw : public AvoidanceLaw {
 public:
  DropoutLaw(std::unique_ptr<AvoidanceLaw> law, double t_drop) : law_(std::move(law)), t_drop_(t_drop) {}
  std::string name() const override { return law_->name(); }
  LawNeeds needs() const override { return law_->needs(); }
  std::unique_ptr<AvoidanceLawState> Initial(const LawVehicleState& v) const override { return law_->Initial(v); }
  void Deliver(AvoidanceLawState& s, const PerceivedObstacles& o, const LawVehicleState& v) const override {
    PerceivedObstacles none;
    none.time = o.time;
    law_->Deliver(s, v.t < t_drop_ ? o : none, v);
  }
  LawOutput Evaluate(const AvoidanceLawState& s, const Eigen::Vector3d& stick, const LawVehicleState& v) const override {
    return law_->Evaluate(s, stick, v);
  }
  void Step(AvoidanceLawState& s, const Eigen::Vector3d& stick, const LawVehicleState& v, const LawOutput& out,
            double dt) const override {
    law_->Step(s, stick, v, out, dt);
  }

 private:
  std::unique_ptr<AvoidanceLaw> law_;
  double t_drop_;
};

TEST(AcAvoidLaw, WhenReturnsStopTheFacesExpireAndTheStickFliesIntoTheWall) {
  // Stopped before the wall at t = 12 s, the scans stop (last one at 11.9 s). Faces expire > 1 s
  // after their last update, at the next of the timeout checks (every 0.75 s since t = 0): at
  // 13.5 s the boundary empties and the stick flies on into the wall.
  const DropoutLaw law(Law(), 12.0);
  const Flight f = Fly(law, Platform(), WallHeadOn(), Constant({1.0, 0.0, 0.0}), Options());
  double released = -1.0;
  for (std::size_t k = At(12.0); k < f.outputs.size(); ++k) {
    if (f.outputs[k].planes == 0) {
      released = f.t[k];
      break;
    }
  }
  EXPECT_GT(released, 11.9 + 1.0);
  EXPECT_LE(released, 11.9 + 1.0 + 0.75 + 1e-9);
  EXPECT_NEAR(released, 13.5, 1e-9);
  EXPECT_NEAR(WallHeadOn().Distance(f.p[At(12.0)]), 2.29, 0.02);
  EXPECT_LT(f.min_distance, -1.0);  // through the wall by the end
}

TEST(AcAvoidLaw, EvaluateLeavesTheStateAloneAndCloneReplays) {
  const std::unique_ptr<AvoidanceLaw> law = Law();
  const LawPlatform platform = Platform();
  LawVehicleState vehicle;
  vehicle.p_I = {6.5, 0.0, -2.0};
  std::unique_ptr<AvoidanceLawState> state = law->Initial(vehicle);
  PerceivedObstacles obstacles;
  obstacles.returns = WallHeadOn().Scan(vehicle.p_I, 0.5, 40.0);
  law->Deliver(*state, obstacles, vehicle);
  const Eigen::Vector3d stick(2.0, 0.0, 0.0);
  const LawOutput first = law->Evaluate(*state, stick, vehicle);
  const LawOutput again = law->Evaluate(*state, stick, vehicle);
  EXPECT_EQ(first.limited_I, again.limited_I);
  // 3.5 m from the wall at 2 m/s the slide wants much less, but limit_accel starts from the stick
  // and moves AVOID_ACCEL_MAX dt = 6 mm/s per tick.
  EXPECT_NEAR((first.limited_I - stick).norm(), 3.0 * platform.dt_control, 1e-12);
  EXPECT_LT(first.limited_I.x(), 2.0);
  EXPECT_FALSE(first.intervening);
  std::unique_ptr<AvoidanceLawState> copy = state->Clone();
  for (int k = 0; k < 50; ++k) {
    const LawOutput a = law->Evaluate(*state, stick, vehicle);
    law->Step(*state, stick, vehicle, a, platform.dt_control);
    const LawOutput b = law->Evaluate(*copy, stick, vehicle);
    law->Step(*copy, stick, vehicle, b, platform.dt_control);
    ASSERT_EQ(a.reference.xdot, b.reference.xdot);
    ASSERT_EQ(a.limited_I, b.limited_I);
    vehicle.t += platform.dt_control;
  }
  const LawOutput later = law->Evaluate(*state, stick, vehicle);  // 50 ticks on: 0.3 m/s off
  EXPECT_LE((later.limited_I - stick).norm(), 51 * 3.0 * platform.dt_control + 1e-12);
  EXPECT_GT((later.limited_I - stick).norm(), 0.29);
  EXPECT_TRUE(later.intervening);
}

}  // namespace
}  // namespace hoverguard
