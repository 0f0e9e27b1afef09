// The sensing stack end to end, against FCL's ground truth: bundled world -> Embree lidar with
// 2 cm range noise -> local map -> per-obstacle planes, compared with the true closest point,
// distance and normal of each obstacle. The issue's accuracy target, at the 95th percentile over
// many poses: normal error <= 3 deg, distance error <= max(0.1 m, 2% of d). With the environment
// variable HOVERGUARD_PIPELINE_DUMP set, every comparison that misses it is printed with the planes.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <utility>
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
  int not_scene_minimum = 0, outside_fov = 0;  // not compared (CompareOptions)
  int rims = 0, rims_uncovered = 0;            // closest points on an opening's rim
};

struct CompareOptions {
  bool surfaces = false;            // the world's boxes tile surfaces (a corridor): see Compare
  double max_elevation_deg = 90.0;  // closest points beyond this elevation are not compared
  // True for a closest point on the rim of an opening (a door's jamb, a window's sill). The
  // extractor represents it, by design, with the plane of the wall around the opening
  // (plane_extraction.h): such a point is only checked to be covered, i.e. a reported plane is
  // no farther from the vehicle than it (plus the allowance), so the law errs on the safe side.
  std::function<bool(const Eigen::Vector3d&)> on_opening_rim;
};

double Percentile95(std::vector<double> v);

constexpr int kBoxPoses = 150;
constexpr int kCorridorPoses = 150;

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
      : SensingPipeline(LoadWorld(std::string(HOVERGUARD_SOURCE_DIR) + "/worlds/" + world_file)) {}
  explicit SensingPipeline(WorldModel world, const LidarConfig& config = Config())
      : world_(std::move(world)), scene_(world_), truth_(world_), lidar_(config) {}

  static LidarConfig Config() {
    LidarConfig config = Spinning16Lidar();
    config.noise.range_sigma = 0.02;
    config.mount.mode = MountMode::kGyroStabilised;
    return config;
  }

  // Three scans from one pose into a fresh map, then planes; with core_only, also the planes of
  // the same map without the edge fit (PlaneExtractionParams::edge_fit = false).
  std::vector<ExtractedPlane> PlanesAt(const Eigen::Vector3d& p, double yaw, std::mt19937_64& rng,
                                       std::vector<ExtractedPlane>* core_only = nullptr) {
    return PlanesAt(p, Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ())), rng, core_only);
  }
  std::vector<ExtractedPlane> PlanesAt(const Eigen::Vector3d& p, const Eigen::Quaterniond& q,
                                       std::mt19937_64& rng, std::vector<ExtractedPlane>* core_only = nullptr) {
    LocalMap map({});
    PlaneExtractor extractor({});
    std::vector<Eigen::Vector3f> points, misses;
    for (int k = 0; k < 3; ++k) {
      lidar_.Scan(scene_, p, q, 0.1 * k, rng, &scan_);
      scan_.CopyReturnPoints(false, &points);  // points_L, as InsertScan takes them
      misses.clear();
      for (std::size_t i = 0; i < scan_.size(); ++i) {
        if (scan_.status[i] == ReturnStatus::kMiss) misses.push_back(lidar_.directions_S()[i]);
      }
      map.InsertScan(scan_.T_IS, points, misses, lidar_.config().max_range);
    }
    const auto voxels = map.OccupiedVoxels(p, extractor.CropRadius());
    if (core_only != nullptr) {
      PlaneExtractionParams params;
      params.edge_fit = false;
      *core_only = PlaneExtractor(params).Extract(voxels, p).planes;
    }
    return extractor.Extract(voxels, p).planes;
  }

  // Compares the planes with every visible obstacle of `kind` within `range` of p.
  void Compare(const Eigen::Vector3d& p, const std::vector<ExtractedPlane>& planes, ObjectKind kind,
               double range, Errors* errors, const CompareOptions& options = {}) const {
    const ClearanceResult truth = truth_.Clearance(p, range);
    for (const ObstacleClearance& o : truth.obstacles) {
      if (world_.objects[o.object_id].kind != kind || o.distance < 0.6) continue;
      const Eigen::Vector3d to = o.closest_point_I - p;
      if (options.surfaces) {
        // Boxes that tile one surface: an object's closest point counts only where it is a
        // closest point of the whole scene nearby (not a box's end hidden in its neighbour's face
        // or under a coplanar slab): from 0.1 m above it toward p, nothing is nearer than it.
        const Eigen::Vector3d above = o.closest_point_I - 0.1 * to.normalized();
        if (truth_.Clearance(above, 0.1).min_clearance < 0.1 - 1e-6) {
          ++errors->not_scene_minimum;
          continue;
        }
        // Visible: a ray toward the closest point reaches it (on any of the coincident faces).
        const RayHit hit = scene_.CastRay(p, to.normalized().cast<float>());
        if (!hit.hit || hit.range < to.norm() - 0.05) continue;
      } else {
        // Visible: a ray toward the true closest point reaches that obstacle.
        const RayHit hit = scene_.CastRay(p, to.normalized().cast<float>());
        if (!hit.hit || hit.object_id != o.object_id || hit.range < to.norm() - 0.05) continue;
      }
      // Outside the lidar's vertical field of view (the level sensor's elevations): never seen.
      if (std::abs(std::asin(std::clamp(-to.z() / to.norm(), -1.0, 1.0))) > options.max_elevation_deg * M_PI / 180.0) {
        ++errors->outside_fov;
        continue;
      }
      if (options.on_opening_rim && options.on_opening_rim(o.closest_point_I)) {
        ++errors->rims;
        bool covered = false;
        for (const ExtractedPlane& plane : planes) {
          covered = covered || (plane.plane.Distance(p) <= o.distance + std::max(0.1, 0.02 * o.distance) &&
                                plane.plane.Distance(o.closest_point_I) <= std::max(0.1, 0.02 * o.distance));
        }
        if (!covered) {
          ++errors->rims_uncovered;
          Dump("UNCOVERED rim", p, o, planes);
        }
        continue;
      }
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
        Dump("MISSING", p, o, planes);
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
      if (getenv("HOVERGUARD_PIPELINE_DUMP") && (angle * 180.0 / M_PI > 3.0 || errors->distance_excess.back() > 0.0)) {
        std::printf("  BAD obj %s at p (%.2f %.2f %.2f): q (%.2f %.2f %.2f) n (%.2f %.2f %.2f) d %.2f; "
                    "%s n (%.3f %.3f %.3f) d %.3f err %.2f deg\n",
                    world_.objects[o.object_id].name.c_str(), p.x(), p.y(), p.z(), o.closest_point_I.x(),
                    o.closest_point_I.y(), o.closest_point_I.z(), normal.x(), normal.y(), normal.z(),
                    o.distance, SurfaceKindName(best->kind), best->plane.n_I.x(), best->plane.n_I.y(),
                    best->plane.n_I.z(), best->plane.Distance(p), angle * 180.0 / M_PI);
      }
    }
  }

  // With HOVERGUARD_PIPELINE_DUMP set: the obstacle and every plane.
  void Dump(const char* what, const Eigen::Vector3d& p, const ObstacleClearance& o,
            const std::vector<ExtractedPlane>& planes) const {
    if (getenv("HOVERGUARD_PIPELINE_DUMP") == nullptr) return;
    std::printf("  %s %s at p (%.2f %.2f %.2f): q (%.2f %.2f %.2f) n (%.2f %.2f %.2f) d %.2f\n", what,
                world_.objects[o.object_id].name.c_str(), p.x(), p.y(), p.z(), o.closest_point_I.x(),
                o.closest_point_I.y(), o.closest_point_I.z(), o.normal_I.x(), o.normal_I.y(), o.normal_I.z(),
                o.distance);
    for (const ExtractedPlane& plane : planes) {
      std::printf("    %s n (%.3f %.3f %.3f) d %.3f contact (%.2f %.2f %.2f) support %d\n",
                  SurfaceKindName(plane.kind), plane.plane.n_I.x(), plane.plane.n_I.y(), plane.plane.n_I.z(),
                  plane.distance, plane.contact_I.x(), plane.contact_I.y(), plane.contact_I.z(),
                  plane.support_points);
    }
  }

  const WorldModel& world() const { return world_; }
  const EmbreeScene& scene() const { return scene_; }

 private:
  WorldModel world_;
  EmbreeScene scene_;
  GroundTruth truth_;
  Lidar lidar_;
  LidarScan scan_;
};

// The wall from `poses` random poses 1.5-9 m in front of it, taking the pipelines in turn.
Errors WallErrors(const std::vector<SensingPipeline*>& pipelines, int poses, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> distance(1.5, 9.0), lateral(-20, 20), height(-5, 5),
      yaw(-M_PI, M_PI);
  Errors errors;
  for (int pose = 0; pose < poses; ++pose) {
    // One draw per statement, in the order the bounds were measured with (any compiler).
    const double z = height(rng);
    const double y = lateral(rng);
    const double x = -distance(rng);
    const Eigen::Vector3d p(x, y, z);
    SensingPipeline& pipeline = *pipelines[pose % pipelines.size()];
    pipeline.Compare(p, pipeline.PlanesAt(p, yaw(rng), rng), ObjectKind::kBox, 10.0, &errors);
  }
  return errors;
}

TEST(SensingPipeline, WallPlaneMatchesGroundTruth) {
  SensingPipeline pipeline("wall.yaml");
  const Errors errors = WallErrors({&pipeline}, 40, 2026);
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
  int poses = 0, taken_for_edges = 0;
  while (poses < 25) {
    // One draw per statement, in the order the bounds were measured with (any compiler).
    const double y = coordinate(rng);
    const double x = coordinate(rng);
    const Eigen::Vector3d p(x, y, -1.5);
    std::vector<ExtractedPlane> core_only;
    const std::vector<ExtractedPlane> planes = pipeline.PlanesAt(p, yaw(rng), rng, &core_only);
    pipeline.Compare(p, planes, ObjectKind::kCylinder, 8.0, &errors);
    // No trunk (nor the ground beside it) is taken for a box's edge: the same planes without it.
    bool same = planes.size() == core_only.size();
    for (std::size_t i = 0; same && i < planes.size(); ++i) {
      same = planes[i].plane.n_I == core_only[i].plane.n_I && planes[i].distance == core_only[i].distance;
    }
    if (!same) ++taken_for_edges;
    ++poses;
  }
  Report("forest", errors);
  std::printf("forest: %d of %d poses with a plane taken for a box's edge\n", taken_for_edges, poses);
  EXPECT_EQ(taken_for_edges, 0);
  ASSERT_GT(errors.compared, 30);
  EXPECT_LE(errors.missing, errors.compared / 20) << errors.missing << " of " << errors.compared;
  EXPECT_LE(Percentile95(errors.normal_deg), 3.0);
  EXPECT_LE(Percentile95(errors.distance_excess), 0.0);
}

// A box corner: the vehicle around one vertical edge of a 4 x 4 x 12 m block (yawed 30 deg, no
// ground), in the edge region (tangent plane through the edge) and in front of either face, with
// the level lidar (pitch_deg = 0) or a body-fixed one pitched up and down by pitch_deg (R_BS a
// pitch, the sign alternating from pose to pose). Each run is computed once for its tests.
struct BoxCornerRun {
  Errors errors, core_only;  // core_only: without the edge fit, from the same maps
  int poses = 0, edge_region = 0;
};
BoxCornerRun RunBoxCorner(double pitch_deg) {
  const WorldModel world = LoadWorldFromString(R"(name: box_corner
objects:
  - type: box
    name: block
    size: [4.0, 4.0, 12.0]
    position: [0.0, 0.0, -3.0]
    rpy: [0.0, 0.0, 30.0]
)",
                                               "box_corner (sensing_pipeline_test.cc)", ".");
  std::vector<std::unique_ptr<SensingPipeline>> pipelines;
  for (const double sign : {1.0, -1.0}) {
    LidarConfig config = SensingPipeline::Config();
    if (pitch_deg != 0.0) {
      config.mount.mode = MountMode::kBodyFixed;
      config.mount.R_BS =
          Eigen::AngleAxisd(sign * pitch_deg * M_PI / 180.0, Eigen::Vector3d::UnitY()).toRotationMatrix();
    }
    pipelines.push_back(std::make_unique<SensingPipeline>(world, config));
    if (pitch_deg == 0.0) break;
  }
  const WorldObject& box = world.objects.at(0);
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> uv(-1.5, 8.0), height(-3.0, 3.0), yaw(-M_PI, M_PI);
  BoxCornerRun r;
  while (r.poses < kBoxPoses) {
    const double z = height(rng);
    const double y = uv(rng);
    const double x = uv(rng);
    const Eigen::Vector3d p_B(2.0 + x, 2.0 + y, z);
    const Eigen::Vector3d q_B = p_B.cwiseMax(Eigen::Vector3d(-2, -2, -6)).cwiseMin(Eigen::Vector3d(2, 2, 6));
    const double d = (p_B - q_B).norm();
    if (d < 0.6 || d > 10.0) continue;
    if (p_B.x() > 2.0 && p_B.y() > 2.0) ++r.edge_region;
    const Eigen::Vector3d p = box.pose_IO * p_B;
    SensingPipeline& pipeline = *pipelines[r.poses % pipelines.size()];
    std::vector<ExtractedPlane> core_only;
    const std::vector<ExtractedPlane> planes = pipeline.PlanesAt(p, yaw(rng), rng, &core_only);
    pipeline.Compare(p, planes, ObjectKind::kBox, 10.0, &r.errors);
    pipeline.Compare(p, core_only, ObjectKind::kBox, 10.0, &r.core_only);
    ++r.poses;
  }
  const std::string name = pitch_deg == 0.0 ? std::string("box corner")
                                            : "box corner, body-fixed lidar pitched +-" +
                                                  std::to_string(static_cast<int>(pitch_deg)) + " deg";
  // (The main figure last: Report records it as the test's normal_p95_deg property.)
  Report((name + ", core tangent plane only (edge_fit = false)").c_str(), r.core_only);
  Report(name.c_str(), r.errors);
  std::printf("%s: %d poses, %d in the edge region\n", name.c_str(), r.poses, r.edge_region);
  return r;
}

void ExpectBoxCorner(const BoxCornerRun& r) {
  EXPECT_GT(r.edge_region, r.poses / 4);
  EXPECT_EQ(r.errors.compared, r.poses);
  EXPECT_EQ(r.errors.missing, 0);
  EXPECT_LE(Percentile95(r.errors.normal_deg), 3.0);
  EXPECT_LE(Percentile95(r.errors.distance_excess), 0.0);
}

TEST(SensingPipeline, BoxCornerPlaneMatchesGroundTruth) { ExpectBoxCorner(RunBoxCorner(0.0)); }

TEST(SensingPipeline, BoxCornerPlaneMatchesGroundTruthWithABodyFixedLidarPitched10Deg) {
  ExpectBoxCorner(RunBoxCorner(10.0));
}

// A body-fixed lidar pitched up and down by 10 deg (MountMode::kBodyFixed, R_BS a pitch): the
// rings cross the wall at a slant. 80 poses drawn as in WallPlaneMatchesGroundTruth, the sign
// alternating from pose to pose.
TEST(SensingPipeline, WallPlaneMatchesGroundTruthWithABodyFixedLidarPitched10Deg) {
  std::vector<std::unique_ptr<SensingPipeline>> pipelines;
  std::vector<SensingPipeline*> turns;
  for (const double pitch_deg : {10.0, -10.0}) {
    LidarConfig config = SensingPipeline::Config();
    config.mount.mode = MountMode::kBodyFixed;
    config.mount.R_BS = Eigen::AngleAxisd(pitch_deg * M_PI / 180.0, Eigen::Vector3d::UnitY()).toRotationMatrix();
    pipelines.push_back(std::make_unique<SensingPipeline>(
        LoadWorld(std::string(HOVERGUARD_SOURCE_DIR) + "/worlds/wall.yaml"), config));
    turns.push_back(pipelines.back().get());
  }
  const Errors errors = WallErrors(turns, 80, 2027);
  Report("wall, body-fixed lidar pitched +-10 deg", errors);
  EXPECT_EQ(errors.compared, 80);
  EXPECT_EQ(errors.missing, 0);
  EXPECT_LE(Percentile95(errors.normal_deg), 3.0);
  EXPECT_LE(Percentile95(errors.distance_excess), 0.0);
}

// The bundled corridor (3 m wide and high, a right-angle corner, floor and ceiling, a door and a
// window; 13 boxes): the vehicle anywhere inside it, >= 0.6 m from every surface. Compared: the
// closest point of every box that is a closest point of the scene there (not a wall's end hidden
// in the crossing wall, nor a floor slab's edge under the next leg's coplanar slab) and lies in
// the lidar's +-15 deg field of view (the floor and ceiling below and above the vehicle never
// do); the rims of the door and the window are only checked to be covered.
TEST(SensingPipeline, CorridorPlanesMatchGroundTruth) {
  SensingPipeline pipeline("corridor.yaml");
  // The openings of worlds/corridor.yaml: the door in the west wall of the first leg (inner face
  // y = -1.5, x in [6.5, 7.5], from the floor to 2.1 m up) and the window in the north wall of the
  // second (inner face x = 26.5, y in [9.25, 10.75], 1.0 to 2.2 m up); the walls are 0.2 m thick.
  struct Opening {
    int axis;      // the wall's normal axis
    double face;   // the inner face's coordinate along it; the wall lies beyond, away from 0
    double u0, u1; // along the wall (the other horizontal axis)
    double z0, z1; // NED: z1 < z0 <= 0
  };
  const std::vector<Opening> openings = {{1, -1.5, 6.5, 7.5, 0.0, -2.1}, {0, 26.5, 9.25, 10.75, -1.0, -2.2}};
  for (const Opening& o : openings) {  // the file still has them: a ray across each goes through
    Eigen::Vector3d from = Eigen::Vector3d::Zero(), dir = Eigen::Vector3d::Zero();
    from[1 - o.axis] = 0.5 * (o.u0 + o.u1);
    from[o.axis] = o.face - std::copysign(1.0, o.face);
    from.z() = 0.5 * (o.z0 + o.z1);
    dir[o.axis] = std::copysign(1.0, o.face);
    const RayHit hit = pipeline.scene().CastRay(from, dir.cast<float>());
    ASSERT_TRUE(!hit.hit || hit.range > 1.5) << "worlds/corridor.yaml changed: no opening at " << from.transpose();
  }
  CompareOptions options;
  options.surfaces = true;
  options.max_elevation_deg = 15.0;
  options.on_opening_rim = [&openings](const Eigen::Vector3d& q) {
    for (const Opening& o : openings) {
      const double depth = std::abs(q[o.axis]) - std::abs(o.face);  // into the wall
      if (depth >= -0.01 && depth <= 0.21 && q[1 - o.axis] >= o.u0 - 0.02 && q[1 - o.axis] <= o.u1 + 0.02 &&
          q.z() <= o.z0 + 0.02 && q.z() >= o.z1 - 0.02) {
        return true;
      }
    }
    return false;
  };
  std::mt19937_64 rng(41);
  std::uniform_real_distribution<double> unit(0.0, 1.0), lateral(-0.9, 0.9), height(-2.4, -0.6),
      yaw(-M_PI, M_PI);
  Errors errors;
  for (int pose = 0; pose < kCorridorPoses; ++pose) {
    // The first leg runs north from (-5, 0) to (25, 0), the second east from (25, 0) to (25, 20).
    const double s = 50.0 * unit(rng);
    const double h = height(rng);
    const double l = lateral(rng);
    const Eigen::Vector3d p = s < 30.0 ? Eigen::Vector3d(-5.0 + s, l, h) : Eigen::Vector3d(25.0 + l, s - 30.0, h);
    pipeline.Compare(p, pipeline.PlanesAt(p, yaw(rng), rng), ObjectKind::kBox, 10.0, &errors, options);
  }
  Report("corridor", errors);
  std::printf("corridor: %d poses; %d opening rims (%d not covered); not compared: %d closest points "
              "outside the field of view, %d not closest points of the scene\n",
              kCorridorPoses, errors.rims, errors.rims_uncovered, errors.outside_fov, errors.not_scene_minimum);
  EXPECT_GT(errors.compared, 2 * kCorridorPoses);
  EXPECT_GT(errors.rims, 10);
  EXPECT_LE(errors.rims_uncovered, errors.rims / 20) << errors.rims_uncovered << " of " << errors.rims;
  EXPECT_LE(errors.missing, errors.compared / 20) << errors.missing << " of " << errors.compared;
  EXPECT_LE(Percentile95(errors.normal_deg), 3.0);
  EXPECT_LE(Percentile95(errors.distance_excess), 0.0);
}

}  // namespace
}  // namespace hoverguard
