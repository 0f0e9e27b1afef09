// The sensing stack end to end, against FCL's ground truth: bundled world -> Embree lidar with
// 2 cm range noise -> local map -> per-obstacle planes, compared with the true closest point,
// distance and normal of each obstacle. The accuracy target, at the 95th percentile over
// many poses: normal error <= 3 deg, distance error <= max(0.1 m, 2% of d).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sensing/embree_scene.h"
#include "sensing/lidar.h"
#include "sensing/local_map.h"
#include "sensing/plane_extraction.h"
#include "src/validation/ground_truth.h"
#include "src/world/world_loader.h"

namespace hoverguard {
namespace {

struct Errors {
  std::vector<double> normal_deg, distance_excess;  // excess = error - allowed (<= 0 passes)
  int missing = 0, compared = 0;
};

double Percentile95(std::vector<double> v);

// Prints the figures a reader of the test log wants (and records them for the XML report).
void Report(const char* name, const Errors& e) {
  const double normal = Percentile95(e.normal_deg), excess = Percentile95(e.distance_excess);
  std::printf("%s: %d obstacles compared, %d without a plane, p95 normal error %.2f deg, "
              "p95 distance error minus allowance %.3f m\n",
              name, e.compared, e.missing, normal, excess);
  ::testing::Test::RecordProperty("normal_p95_deg", std::to_string(normal));
}

double Percentile95(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[static_cast<std::size_t>(std::ceil(0.95 * v.size())) - 1];
}

class SensingPipeline {
 public:
  explicit SensingPipeline(const std::string& world_file)
      : world_(LoadWorld(std::string(HOVERGUARD_SOURCE_DIR) + "/worlds/" + world_file)),
        scene_(world_),
        truth_(world_),
        lidar_(Config()) {}

  static LidarConfig Config() {
    LidarConfig config = Spinning16Lidar();
    config.noise.range_sigma = 0.02;
    config.mount.mode = MountMode::kGyroStabilised;
    return config;
  }

  // Three scans from one pose into a fresh map, then planes.
  std::vector<ExtractedPlane> PlanesAt(const Eigen::Vector3d& p, double yaw, std::mt19937_64& rng) {
    LocalMap map({});
    PlaneExtractor extractor({});
    const Eigen::Quaterniond q(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
    std::vector<Eigen::Vector3f> points, misses;
    for (int k = 0; k < 3; ++k) {
      lidar_.Scan(scene_, p, q, 0.1 * k, rng, &scan_);
      scan_.CopyReturnPoints(true, &points);
      misses.clear();
      for (std::size_t i = 0; i < scan_.size(); ++i) {
        if (scan_.status[i] == ReturnStatus::kMiss) misses.push_back(lidar_.directions_S()[i]);
      }
      map.InsertScan(scan_.T_IS, points, misses, lidar_.config().max_range);
    }
    return extractor.Extract(map.OccupiedVoxels(p, extractor.CropRadius()), p).planes;
  }

  // Compares the planes with every visible obstacle of `kind` within `range` of p.
  void Compare(const Eigen::Vector3d& p, const std::vector<ExtractedPlane>& planes, ObjectKind kind,
               double range, Errors* errors) const {
    const ClearanceResult truth = truth_.Clearance(p, range);
    for (const ObstacleClearance& o : truth.obstacles) {
      if (world_.objects[o.object_id].kind != kind || o.distance < 0.6) continue;
      // Visible: a ray toward the true closest point reaches that obstacle.
      const Eigen::Vector3d to = o.closest_point_I - p;
      const RayHit hit = scene_.CastRay(p.cast<float>(), to.normalized().cast<float>());
      if (!hit.hit || hit.object_id != o.object_id || hit.range < to.norm() - 0.05) continue;
      ++errors->compared;
      const ExtractedPlane* best = nullptr;
      for (const ExtractedPlane& plane : planes) {
        if ((plane.contact_I - o.closest_point_I).norm() < 0.5 &&
            (best == nullptr || plane.distance < best->distance)) {
          best = &plane;
        }
      }
      if (best == nullptr) {
        ++errors->missing;
        continue;
      }
      // FCL's normal is the facet's; a trunk's is radial. The 32 facets alone tilt it by up to
      // 5.6 deg, which no sensor at 0.1 m resolves: compare trunks with the true cylinder.
      Eigen::Vector3d normal = o.normal_I;
      const WorldObject& object = world_.objects[o.object_id];
      if (object.kind == ObjectKind::kCylinder) {
        const Eigen::Vector3d axis = object.pose_IO.linear().col(2);
        const Eigen::Vector3d offset = p - object.pose_IO.translation();
        normal = (offset - offset.dot(axis) * axis).normalized();
      }
      const double angle = std::acos(std::clamp(best->plane.n_I.dot(normal), -1.0, 1.0));
      errors->normal_deg.push_back(angle * 180.0 / M_PI);
      const double allowed = std::max(0.1, 0.02 * o.distance);
      errors->distance_excess.push_back(std::abs(best->plane.Distance(p) - o.distance) - allowed);
    }
  }

  const WorldModel& world() const { return world_; }

 private:
  WorldModel world_;
  EmbreeScene scene_;
  GroundTruth truth_;
  Lidar lidar_;
  LidarScan scan_;
};

TEST(SensingPipeline, WallPlaneMatchesGroundTruth) {
  SensingPipeline pipeline("wall.yaml");
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> distance(1.5, 9.0), lateral(-20, 20), height(-5, 5),
      yaw(-M_PI, M_PI);
  Errors errors;
  for (int pose = 0; pose < 40; ++pose) {
    const Eigen::Vector3d p(-distance(rng), lateral(rng), height(rng));
    pipeline.Compare(p, pipeline.PlanesAt(p, yaw(rng), rng), ObjectKind::kBox, 10.0, &errors);
  }
  Report("wall", errors);
  EXPECT_EQ(errors.compared, 40);
  EXPECT_EQ(errors.missing, 0);
  EXPECT_LE(Percentile95(errors.normal_deg), 3.0);
  EXPECT_LE(Percentile95(errors.distance_excess), 0.0);
}

TEST(SensingPipeline, TreeTrunkPlanesMatchGroundTruthInTheForest) {
  SensingPipeline pipeline("forest.yaml");
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> coordinate(-40, 40), yaw(-M_PI, M_PI);
  Errors errors;
  int poses = 0;
  while (poses < 25) {
    const Eigen::Vector3d p(coordinate(rng), coordinate(rng), -1.5);
    pipeline.Compare(p, pipeline.PlanesAt(p, yaw(rng), rng), ObjectKind::kCylinder, 8.0, &errors);
    ++poses;
  }
  Report("forest", errors);
  ASSERT_GT(errors.compared, 30);
  EXPECT_LE(errors.missing, errors.compared / 20) << errors.missing << " of " << errors.compared;
  EXPECT_LE(Percentile95(errors.normal_deg), 3.0);
  EXPECT_LE(Percentile95(errors.distance_excess), 0.0);
}

}  // namespace
}  // namespace hoverguard
