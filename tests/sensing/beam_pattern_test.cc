#include "sensing/beam_pattern.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace hoverguard {
namespace {

constexpr double kDeg = M_PI / 180.0;

TEST(BeamPattern, Spinning16HasSixteenBeamsTwoDegreesApartOver1800Columns) {
  const BeamPattern p = Spinning16Pattern();
  ASSERT_EQ(p.beams(), 16);
  EXPECT_EQ(p.column_count(), 1800);
  EXPECT_EQ(p.ray_count(), 28800u);
  EXPECT_DOUBLE_EQ(p.elevations_deg.front(), -15.0);
  EXPECT_DOUBLE_EQ(p.elevations_deg.back(), 15.0);
  EXPECT_NEAR(p.elevations_deg[1] - p.elevations_deg[0], 2.0, 1e-12);
  const std::vector<Eigen::Vector3f> d = p.Directions();
  ASSERT_EQ(d.size(), 28800u);
  // Ray (column 450, beam 15) is a quarter turn from x toward y (east), 15 deg up (-z).
  const Eigen::Vector3f& up_east = d[450 * 16 + 15];
  EXPECT_NEAR(up_east.x(), 0.0, 1e-6);
  EXPECT_NEAR(up_east.y(), std::cos(15 * kDeg), 1e-6);
  EXPECT_NEAR(up_east.z(), -std::sin(15 * kDeg), 1e-6);
  for (const Eigen::Vector3f& v : d) ASSERT_NEAR(v.norm(), 1.0f, 1e-6f);
}

TEST(BeamPattern, Spinning64SpansPlusMinus16Point6Degrees) {
  for (int columns : {1024, 2048}) {
    const BeamPattern p = Spinning64Pattern(columns);
    EXPECT_EQ(p.beams(), 64);
    EXPECT_EQ(p.column_count(), columns);
    EXPECT_NEAR(p.elevations_deg.front(), -16.6, 1e-12);
    EXPECT_NEAR(p.elevations_deg.back(), 16.6, 1e-12);
    EXPECT_NEAR(p.elevations_deg[1] - p.elevations_deg[0], 33.2 / 63, 1e-12);
    const std::vector<Eigen::Vector3f> d = p.Directions();
    // Column c's first beam is at azimuth 360 c / columns.
    const Eigen::Vector3f& v = d[static_cast<std::size_t>(columns / 8) * 64];
    EXPECT_NEAR(std::atan2(v.y(), v.x()), M_PI / 4.0, 1e-6);
  }
}

TEST(BeamPattern, UserPatterns) {
  BeamPattern p;
  p.elevations_deg = {-30.0, 0.0, 45.0};
  p.columns = 4;
  const std::vector<Eigen::Vector3f> d = p.Directions();
  ASSERT_EQ(d.size(), 12u);
  EXPECT_TRUE(d[1].isApprox(Eigen::Vector3f(1, 0, 0), 1e-6f));  // column 0, beam 1: ahead
  EXPECT_TRUE(d[2 * 3 + 1].isApprox(Eigen::Vector3f(-1, 0, 0), 1e-6f));  // column 2: behind
  EXPECT_NEAR(d[2].z(), -std::sin(45 * kDeg), 1e-6);

  const BeamPattern e = ExplicitPattern({{2, 0, 0}, {0, 0, 5}, {1, 1, 0}});
  EXPECT_EQ(e.beams(), 3);
  EXPECT_EQ(e.column_count(), 1);
  const std::vector<Eigen::Vector3f> de = e.Directions();
  EXPECT_TRUE(de[1].isApprox(Eigen::Vector3f(0, 0, 1), 1e-7f));
  EXPECT_TRUE(de[2].isApprox(Eigen::Vector3f(1, 1, 0).normalized(), 1e-7f));
}

std::string ErrorOf(const BeamPattern& p) {
  try {
    p.Validate("lidar.pattern");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(BeamPattern, ValidateNamesTheField) {
  BeamPattern p = Spinning16Pattern();
  EXPECT_EQ(ErrorOf(p), "");
  p.elevations_deg[3] = 95.0;
  EXPECT_EQ(ErrorOf(p), "lidar.pattern.elevations_deg[3] = 95: must be in [-90, 90]");
  p = Spinning16Pattern();
  p.columns = 0;
  EXPECT_EQ(ErrorOf(p), "lidar.pattern.columns = 0: must be >= 1");
  p.elevations_deg.clear();
  EXPECT_EQ(ErrorOf(p), "lidar.pattern.elevations_deg: must not be empty (or set directions_S)");
  p.directions_S = {{1, 0, 0}, {0, 0, 0}};
  EXPECT_EQ(ErrorOf(p), "lidar.pattern.directions_S[1]: must be finite and non-zero (norm = 0)");
  EXPECT_THROW(UniformSpinningPattern(4, 10.0, -10.0, 100), std::invalid_argument);
}

}  // namespace
}  // namespace hoverguard
