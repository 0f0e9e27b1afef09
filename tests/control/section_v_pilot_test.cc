// Tests of control/section_v_pilot.h: the Section V joystick profile and its constant phases.

#include "control/section_v_pilot.h"

#include <cmath>

#include <gtest/gtest.h>

namespace hoverguard {
namespace {

double U(double t) { return SectionVStick(t).x(); }

TEST(SectionVPilot, ProfileValuesInsideEachPhase) {
  EXPECT_EQ(U(10.0), 5.0);
  EXPECT_EQ(U(25.0), 10.0);
  EXPECT_EQ(U(50.0), 15.0);
  EXPECT_EQ(U(70.0), 20.0);
  EXPECT_EQ(U(90.0), -1.0);
  EXPECT_EQ(U(1000.0), -1.0);
}

TEST(SectionVPilot, OnlyFirstComponentIsNonZero) {
  for (double t : {0.0, 15.0, 30.5, 45.0, 85.0}) {
    const Eigen::Vector3d u = SectionVStick(t);
    EXPECT_EQ(u.y(), 0.0) << t;
    EXPECT_EQ(u.z(), 0.0) << t;
  }
}

TEST(SectionVPilot, RightContinuousAtZero) { EXPECT_EQ(U(0.0), 5.0); }

TEST(SectionVPilot, IntervalsAreClosedOnTheRight) {
  EXPECT_EQ(U(20.0), 5.0);
  EXPECT_EQ(U(20.0001), 10.0);
  EXPECT_EQ(U(30.0), 10.0);
  EXPECT_NEAR(U(40.0), 10.0 + 3.0 * std::sin(M_PI * 40.0), 1e-12);  // = 10 (sin(40 pi) = 0)
  EXPECT_NEAR(U(40.0), 10.0, 1e-12);
  EXPECT_EQ(U(40.0001), 15.0);
  EXPECT_EQ(U(60.0), 15.0);
  EXPECT_EQ(U(60.0001), 20.0);
  EXPECT_EQ(U(80.0), 20.0);
  EXPECT_EQ(U(80.0001), -1.0);
}

TEST(SectionVPilot, SinusoidalPhaseIsTenPlusThreeSinPiT) {
  EXPECT_NEAR(U(30.5), 10.0 + 3.0 * std::sin(M_PI * 30.5), 1e-12);
  EXPECT_NEAR(U(30.5), 13.0, 1e-12);  // sin(30.5 pi) = sin(pi/2)
  EXPECT_NEAR(U(31.5), 7.0, 1e-12);
  EXPECT_NEAR(U(30.25), 10.0 + 3.0 * std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(U(35.0), 10.0, 1e-12);
  // Continuous at 30: the sinusoid starts at 10 + 3 sin(30 pi) = 10.
  EXPECT_NEAR(U(30.000001), 10.0 + 3.0 * std::sin(M_PI * 30.000001), 1e-12);
  EXPECT_NEAR(U(30.000001), 10.0, 1e-4);
  // Period 2 s.
  for (double t = 30.1; t < 38.0; t += 0.7) EXPECT_NEAR(U(t), U(t + 2.0), 1e-9) << t;
}

TEST(SectionVPilot, ConstantPhasesOverFullProfile) {
  const std::vector<StickPhase> phases = SectionVConstantPhases(100.0);
  ASSERT_EQ(phases.size(), 5u);
  const double expected[5][3] = {
      {0.0, 20.0, 5.0}, {20.0, 30.0, 10.0}, {40.0, 60.0, 15.0}, {60.0, 80.0, 20.0},
      {80.0, 100.0, -1.0}};
  for (size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(phases[i].t_begin, expected[i][0]) << i;
    EXPECT_EQ(phases[i].t_end, expected[i][1]) << i;
    EXPECT_EQ(phases[i].stick, expected[i][2]) << i;
  }
}

TEST(SectionVPilot, ConstantPhasesAgreeWithTheProfile) {
  for (const StickPhase& phase : SectionVConstantPhases(100.0)) {
    for (double f : {0.001, 0.25, 0.5, 0.75, 1.0}) {
      const double t = phase.t_begin + f * (phase.t_end - phase.t_begin);
      EXPECT_EQ(U(t), phase.stick) << "t = " << t;
    }
  }
}

TEST(SectionVPilot, ConstantPhasesTruncatedToShorterDuration) {
  const std::vector<StickPhase> p25 = SectionVConstantPhases(25.0);
  ASSERT_EQ(p25.size(), 2u);
  EXPECT_EQ(p25[0].t_end, 20.0);
  EXPECT_EQ(p25[1].t_begin, 20.0);
  EXPECT_EQ(p25[1].t_end, 25.0);
  EXPECT_EQ(p25[1].stick, 10.0);

  // The sinusoidal phase (30, 40] is not constant and is skipped.
  const std::vector<StickPhase> p35 = SectionVConstantPhases(35.0);
  ASSERT_EQ(p35.size(), 2u);
  EXPECT_EQ(p35[1].t_end, 30.0);

  const std::vector<StickPhase> p45 = SectionVConstantPhases(45.0);
  ASSERT_EQ(p45.size(), 3u);
  EXPECT_EQ(p45[2].t_begin, 40.0);
  EXPECT_EQ(p45[2].t_end, 45.0);
  EXPECT_EQ(p45[2].stick, 15.0);

  const std::vector<StickPhase> p80 = SectionVConstantPhases(80.0);
  ASSERT_EQ(p80.size(), 4u);  // the -1 phase begins at 80, not before the end
  EXPECT_EQ(p80[3].t_end, 80.0);
}

TEST(SectionVPilot, ConstantPhasesAtBoundaryDurations) {
  const std::vector<StickPhase> p20 = SectionVConstantPhases(20.0);
  ASSERT_EQ(p20.size(), 1u);
  EXPECT_EQ(p20[0].t_begin, 0.0);
  EXPECT_EQ(p20[0].t_end, 20.0);
  EXPECT_EQ(p20[0].stick, 5.0);
  EXPECT_TRUE(SectionVConstantPhases(0.0).empty());
  const std::vector<StickPhase> p5 = SectionVConstantPhases(5.0);
  ASSERT_EQ(p5.size(), 1u);
  EXPECT_EQ(p5[0].t_end, 5.0);
}

}  // namespace
}  // namespace hoverguard
