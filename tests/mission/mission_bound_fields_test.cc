// The avoidance's merge and reference-bound fields and the oracle's fields of a mission file
// (worlds/README.md), and the bound derived from the vehicle (ResolveReferenceBound).
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "src/mission/mission_loader.h"

namespace hoverguard {
namespace {

const std::string kData = std::string(HOVERGUARD_SOURCE_DIR) + "/tests/mission/data";

MissionConfig Parse(const std::string& yaml) { return LoadMissionFromString(yaml, "inline.yaml", kData); }

std::string ParseError(const std::string& yaml) {
  try {
    Parse(yaml);
  } catch (const MissionLoadError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(MissionBoundFields, DefaultsDeriveTheBoundFromTheThrustLimitAndTheSensingRange) {
  const MissionConfig m = Parse("world: world.yaml\n");
  EXPECT_TRUE(m.avoidance.merge.enabled);
  EXPECT_EQ(m.avoidance.merge.angle_deg, 5.0);
  EXPECT_EQ(m.avoidance.merge.offset, 0.1);
  EXPECT_TRUE(m.avoidance.bound_reference);
  const ReferenceBoundParams bound = ResolveReferenceBound(m);
  // T_max = 2 m g: sqrt(4 g^2 - g^2) = sqrt(3) g; R = d* + range_margin = 2.5 + 4 (lidar 40 m, map 9 m).
  const double g = m.stack.vehicle.gravity;
  EXPECT_NEAR(bound.max_accel, std::sqrt(3.0) * g, 1e-12);
  EXPECT_NEAR(bound.max_speed, std::sqrt(2.0 * std::sqrt(3.0) * g * 6.5), 1e-12);
  EXPECT_EQ(bound.knee, 0.7);
  const OracleParams oracle;
  EXPECT_EQ(m.perception.oracle.patch_angle_deg, oracle.patch_angle_deg);
  EXPECT_EQ(m.perception.oracle.visible_only, oracle.visible_only);
}

TEST(MissionBoundFields, FieldsAreReadAndGivenBoundsReplaceTheDerivedOnes) {
  const MissionConfig m = Parse(
      "world: world.yaml\n"
      "avoidance:\n"
      "  merge: {enabled: false, angle_deg: 3, offset: 0.2}\n"
      "  max_reference_speed_mps: 7\n"
      "  max_reference_accel_mps2: 9\n"
      "  reference_bound_knee: 0.5\n"
      "perception:\n"
      "  mode: oracle\n"
      "  oracle: {patch_angle_deg: 8, patch_offset: 0.02, cell_size: 10, neighbourhood: 0.05,\n"
      "           visible_only: false, merge_angle_deg: 2, merge_offset: 0.03,\n"
      "           track_angle_deg: 20, track_offset: 0.4}\n");
  EXPECT_FALSE(m.avoidance.merge.enabled);
  EXPECT_EQ(m.avoidance.merge.angle_deg, 3.0);
  EXPECT_EQ(m.avoidance.merge.offset, 0.2);
  const ReferenceBoundParams bound = ResolveReferenceBound(m);
  EXPECT_EQ(bound.max_speed, 7.0);
  EXPECT_EQ(bound.max_accel, 9.0);
  EXPECT_EQ(bound.knee, 0.5);
  const OracleParams& o = m.perception.oracle;
  EXPECT_EQ(o.patch_angle_deg, 8.0);
  EXPECT_EQ(o.patch_offset, 0.02);
  EXPECT_EQ(o.cell_size, 10.0);
  EXPECT_EQ(o.neighbourhood, 0.05);
  EXPECT_FALSE(o.visible_only);
  EXPECT_EQ(o.merge_angle_deg, 2.0);
  EXPECT_EQ(o.merge_offset, 0.03);
  EXPECT_EQ(o.track_angle_deg, 20.0);
  EXPECT_EQ(o.track_offset, 0.4);
  // No bound at all.
  const MissionConfig off = Parse("world: world.yaml\navoidance: {bound_reference: false}\n");
  EXPECT_TRUE(std::isinf(ResolveReferenceBound(off).max_speed));
  EXPECT_TRUE(std::isinf(ResolveReferenceBound(off).max_accel));
}

TEST(MissionBoundFields, BadValuesAreRefusedNamingTheField) {
  EXPECT_NE(ParseError("world: world.yaml\navoidance: {max_reference_speed_mps: 0}\n")
                .find("avoidance.max_reference_speed_mps = 0: must be > 0"),
            std::string::npos);
  EXPECT_NE(ParseError("world: world.yaml\navoidance: {reference_bound_knee: 1.5}\n")
                .find("avoidance.reference_bound_knee = 1.5: must be in (0, 1)"),
            std::string::npos);
  EXPECT_NE(ParseError("world: world.yaml\navoidance: {merge: {angle_deg: 120}}\n")
                .find("avoidance.merge.angle_deg = 120: must be in [0, 90]"),
            std::string::npos);
  EXPECT_NE(ParseError("world: world.yaml\nperception: {oracle: {neighbourhood: -1}}\n")
                .find("perception.oracle.neighbourhood = -1"),
            std::string::npos);
  EXPECT_NE(ParseError("world: world.yaml\nperception: {oracle: {spread: 1}}\n").find("spread"),
            std::string::npos);
}

}  // namespace
}  // namespace hoverguard
