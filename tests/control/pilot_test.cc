#include "control/pilot.h"

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "control/section_v_pilot.h"

namespace hoverguard {
namespace {

std::string ErrorOf(const PilotParams& params) {
  try {
    Pilot pilot(params);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Pilot, CarelessFliesStraightAtTheGoalAtItsSpeed) {
  PilotParams params;  // careless, goal (30, 0, -1.5), speed 3, goal_radius 1
  const Pilot pilot(params);
  const Eigen::Vector3d p(0.0, 4.0, -1.5);
  const Eigen::Vector3d stick = pilot.Stick({}, 0.0, p, 1.0);  // yaw does not matter
  EXPECT_NEAR(stick.norm(), 3.0, 1e-12);
  EXPECT_NEAR(stick.normalized().dot((params.goal_I - p).normalized()), 1.0, 1e-12);
  // Heading frame changes nothing: the goal is a world point.
  params.frame = StickFrame::kHeading;
  EXPECT_TRUE(Pilot(params).Stick({}, 0.0, p, 1.0).isApprox(stick, 1e-12));
}

TEST(Pilot, CarelessStopsWithinGoalRadius) {
  const Pilot pilot(PilotParams{});
  EXPECT_EQ(pilot.Stick({}, 0.0, Eigen::Vector3d(29.5, 0.5, -1.5), 0.0), Eigen::Vector3d::Zero());
  EXPECT_EQ(pilot.Stick({}, 0.0, Eigen::Vector3d(30, 0, -1.5), 0.0), Eigen::Vector3d::Zero());
  EXPECT_NEAR(pilot.Stick({}, 0.0, Eigen::Vector3d(28.9, 0, -1.5), 0.0).norm(), 3.0, 1e-12);
  // Flown with a perfect velocity loop, it ends within goal_radius and stays there.
  Eigen::Vector3d p(0, -5, -1.5);
  for (int k = 0; k < 20000; ++k) p += 1e-3 * pilot.Stick({}, k * 1e-3, p, 0.0);
  EXPECT_LE((p - PilotParams{}.goal_I).norm(), 1.0);
  EXPECT_GT((p - PilotParams{}.goal_I).norm(), 1.0 - 3.0 * 1e-3);
}

TEST(Pilot, HeadingFrameRotatesTheStickByYaw) {
  PilotParams params;
  params.kind = PilotKind::kProfile;
  params.frame = StickFrame::kHeading;
  params.profile_t = {0.0};
  params.profile_v = {Eigen::Vector3d(2.0, 0.0, -0.5)};  // forward 2, climb 0.5
  const Pilot forward(params);
  // NED: forward at yaw 90 deg is +y (East); the vertical axis is not rotated.
  EXPECT_TRUE(forward.Stick({}, 0, {}, M_PI / 2).isApprox(Eigen::Vector3d(0, 2, -0.5), 1e-12));
  EXPECT_TRUE(forward.Stick({}, 0, {}, 0.0).isApprox(Eigen::Vector3d(2, 0, -0.5), 1e-12));
  EXPECT_TRUE(forward.Stick({}, 0, {}, M_PI).isApprox(Eigen::Vector3d(-2, 0, -0.5), 1e-12));
  params.profile_v = {Eigen::Vector3d(0.0, 1.0, 0.0)};  // right 1
  EXPECT_TRUE(Pilot(params).Stick({}, 0, {}, M_PI / 2).isApprox(Eigen::Vector3d(-1, 0, 0), 1e-12));
  // Section V's stick is forward in the heading frame.
  params.kind = PilotKind::kSectionV;
  EXPECT_TRUE(Pilot(params).Stick({}, 25, {}, M_PI / 2).isApprox(Eigen::Vector3d(0, 10, 0), 1e-12));
  params.frame = StickFrame::kWorld;
  EXPECT_EQ(Pilot(params).Stick({}, 25, {}, M_PI / 2), SectionVStick(25));
}

TEST(Pilot, ProfileInterpolatesLinearlyAndHoldsItsEnds) {
  PilotParams params;
  params.kind = PilotKind::kProfile;
  params.profile_t = {1.0, 3.0, 4.0};
  params.profile_v = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(4, -2, 0), Eigen::Vector3d(4, 2, 1)};
  const Pilot pilot(params);
  const auto at = [&](double t) { return pilot.Stick({}, t, {}, 0.3); };
  EXPECT_EQ(at(-5.0), Eigen::Vector3d::Zero());  // before the first sample: held
  EXPECT_EQ(at(1.0), Eigen::Vector3d::Zero());
  EXPECT_TRUE(at(2.0).isApprox(Eigen::Vector3d(2, -1, 0), 1e-12));
  EXPECT_TRUE(at(2.5).isApprox(Eigen::Vector3d(3, -1.5, 0), 1e-12));
  EXPECT_EQ(at(3.0), Eigen::Vector3d(4, -2, 0));
  EXPECT_TRUE(at(3.25).isApprox(Eigen::Vector3d(4, -1, 0.25), 1e-12));
  EXPECT_EQ(at(4.0), Eigen::Vector3d(4, 2, 1));
  EXPECT_EQ(at(100.0), Eigen::Vector3d(4, 2, 1));  // after the last sample: held
}

PilotParams RandomParams() {
  PilotParams params;
  params.kind = PilotKind::kRandom;
  params.max_speed = 100.0;  // no clamping: the pure OU process
  return params;
}

TEST(Pilot, RandomIsReproducibleFromItsSeed) {
  const Pilot pilot(RandomParams());
  std::mt19937_64 a(42), b(42), c(43);
  PilotState sa, sb, sc;
  bool differs = false;
  for (int k = 0; k < 1000; ++k) {
    sa = pilot.Step(sa, 0.02, a);
    sb = pilot.Step(sb, 0.02, b);
    sc = pilot.Step(sc, 0.02, c);
    ASSERT_EQ(pilot.Stick(sa, k, {}, 0), pilot.Stick(sb, k, {}, 0));
    differs = differs || sa.random_v != sc.random_v;
  }
  EXPECT_TRUE(differs);
}

TEST(Pilot, RandomStartsAtTheMeanAndIsHorizontalByDefault) {
  const Pilot pilot(RandomParams());
  EXPECT_EQ(pilot.Stick({}, 0, {}, 0), Eigen::Vector3d(2, 0, 0));  // before the first step
  std::mt19937_64 rng(1);
  PilotState state;
  for (int k = 0; k < 100; ++k) {
    state = pilot.Step(state, 0.05, rng);
    EXPECT_EQ(pilot.Stick(state, 0, {}, 0).z(), 0.0);
  }
  EXPECT_TRUE(state.random_started);
}

// Over 20000 s (40000 correlation times) the sample mean of an OU process has std
// sigma sqrt(2 / (theta T)) = 0.021 m/s and the sample std about 0.7 %; the lag-dt
// autocorrelation of the exact discretisation is e^{-theta dt}.
TEST(Pilot, RandomHasTheStationaryMeanStdAndCorrelationOfItsOuProcess) {
  PilotParams params = RandomParams();
  params.random_vertical = true;
  params.random_mean = Eigen::Vector3d(2.0, -1.0, 0.5);
  const Pilot pilot(params);
  std::mt19937_64 rng(7);
  const double dt = 0.05;
  const int n = 400000;
  PilotState state;
  for (int k = 0; k < 200; ++k) state = pilot.Step(state, dt, rng);  // 10 s: forget the start
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sum2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d lag = Eigen::Vector3d::Zero();
  Eigen::Vector3d previous = state.random_v - params.random_mean;
  for (int k = 0; k < n; ++k) {
    state = pilot.Step(state, dt, rng);
    const Eigen::Vector3d v = pilot.Stick(state, 0, {}, 0);
    const Eigen::Vector3d e = v - params.random_mean;
    sum += v;
    sum2 += e.cwiseProduct(e);
    lag += e.cwiseProduct(previous);
    previous = e;
  }
  const Eigen::Vector3d mean = sum / n;
  for (int j = 0; j < 3; ++j) {
    const double var = sum2[j] / n - std::pow(mean[j] - params.random_mean[j], 2);
    EXPECT_NEAR(mean[j], params.random_mean[j], 0.1) << j;
    EXPECT_NEAR(std::sqrt(var), 1.5, 0.05 * 1.5) << j;
    EXPECT_NEAR(lag[j] / sum2[j], std::exp(-0.5 * dt), 0.005) << j;
  }
}

TEST(Pilot, RandomStickNeverExceedsMaxSpeed) {
  PilotParams params;
  params.kind = PilotKind::kRandom;
  params.random_vertical = true;
  params.random_sigma = 4.0;
  params.max_speed = 5.0;
  const Pilot pilot(params);
  std::mt19937_64 rng(3);
  PilotState state;
  int clamped = 0;
  for (int k = 0; k < 20000; ++k) {
    state = pilot.Step(state, 0.05, rng);
    const double speed = pilot.Stick(state, 0, {}, 0.7).norm();
    EXPECT_LE(speed, 5.0 + 1e-12);
    if (state.random_v.norm() > 5.0) {
      ++clamped;
      EXPECT_NEAR(speed, 5.0, 1e-12);
    }
  }
  EXPECT_GT(clamped, 1000);  // the bound was actually exercised
}

TEST(Pilot, StepLeavesDeterministicPilotsAlone) {
  std::mt19937_64 rng(5);
  const std::mt19937_64 before = rng;
  PilotState state;
  state.random_v = Eigen::Vector3d(1, 2, 3);
  const PilotState next = Pilot(PilotParams{}).Step(state, 0.1, rng);
  EXPECT_EQ(next.random_v, state.random_v);
  EXPECT_FALSE(next.random_started);
  EXPECT_TRUE(rng == before);  // no draws
}

TEST(Pilot, NamesRoundTripAndUnknownNamesAreRefused) {
  for (PilotKind kind :
       {PilotKind::kSectionV, PilotKind::kCareless, PilotKind::kRandom, PilotKind::kProfile}) {
    EXPECT_EQ(ParsePilotKind("pilot.kind", PilotKindName(kind)), kind);
  }
  EXPECT_STREQ(PilotKindName(PilotKind::kSectionV), "section_v");
  for (StickFrame frame : {StickFrame::kWorld, StickFrame::kHeading}) {
    EXPECT_EQ(ParseStickFrame("pilot.frame", StickFrameName(frame)), frame);
  }
  try {
    ParsePilotKind("mission.pilot.kind", "reckless");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("mission.pilot.kind = \"reckless\""), std::string::npos);
  }
  try {
    ParseStickFrame("mission.pilot.frame", "body");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("mission.pilot.frame = \"body\""), std::string::npos);
  }
}

TEST(Pilot, RefusesBadParametersNamingThem) {
  PilotParams params;
  params.speed = -1.0;
  EXPECT_EQ(ErrorOf(params), "pilot.speed = -1: must be finite and > 0");
  params = {};
  params.goal_I.y() = std::nan("");
  EXPECT_EQ(ErrorOf(params), "pilot.goal_I[1] = nan: must be finite");
  params = {};
  params.goal_radius = -0.5;
  EXPECT_EQ(ErrorOf(params), "pilot.goal_radius = -0.5: must be finite and >= 0");
  params = {};
  params.random_theta = 0.0;
  EXPECT_EQ(ErrorOf(params), "pilot.random_theta = 0: must be finite and > 0");
  params = {};
  params.random_sigma = -1.5;
  EXPECT_EQ(ErrorOf(params), "pilot.random_sigma = -1.5: must be finite and >= 0");
  params = {};
  params.max_speed = 0.0;
  EXPECT_EQ(ErrorOf(params), "pilot.max_speed = 0: must be finite and > 0");
  params = {};
  params.kind = PilotKind::kProfile;
  EXPECT_EQ(ErrorOf(params), "pilot.profile_t is empty: the profile pilot needs samples");
  params.profile_t = {0.0, 2.0, 2.0};
  params.profile_v.assign(3, Eigen::Vector3d::Zero());
  EXPECT_EQ(ErrorOf(params), "pilot.profile_t[1] = 2 must be < pilot.profile_t[2] = 2");
  params.profile_t = {0.0, 2.0};
  EXPECT_EQ(ErrorOf(params),
            "pilot.profile_v has 3 samples: must have one per pilot.profile_t (2)");
  params.profile_v.resize(2);
  params.profile_v[1].x() = INFINITY;
  EXPECT_EQ(ErrorOf(params), "pilot.profile_v[1][0] = inf: must be finite");
  params.profile_v[1].x() = 1.0;
  EXPECT_EQ(ErrorOf(params), "");
}

}  // namespace
}  // namespace hoverguard
