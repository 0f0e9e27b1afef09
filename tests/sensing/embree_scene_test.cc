#include "sensing/embree_scene.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "src/world/primitives.h"
#include "tests/sensing/far_world.h"

namespace hoverguard {
namespace {

constexpr double kTol = 1e-4;  // [m] the bound against analytic geometry
const double kInf = std::numeric_limits<double>::infinity();

WorldObject WithId(WorldObject object, int id) {
  object.id = id;
  return object;
}

Eigen::Isometry3d Pose(const Eigen::Vector3d& p, const Eigen::Matrix3d& R = Eigen::Matrix3d::Identity()) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = p;
  return T;
}

Eigen::Vector3d RandomUnit(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
}

Eigen::Matrix3d RandomRotation(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
}

// Entry range of a ray into a box (pose_IO, full extents) by the slab method; inf if missed.
double RayBoxEntry(const Eigen::Isometry3d& pose_IO, const Eigen::Vector3d& extents,
                   const Eigen::Vector3d& o_I, const Eigen::Vector3d& d_I) {
  const Eigen::Vector3d o = pose_IO.inverse() * o_I, d = pose_IO.linear().transpose() * d_I;
  double t0 = 0.0, t1 = kInf;
  for (int k = 0; k < 3; ++k) {
    const double h = 0.5 * extents[k];
    if (std::abs(d[k]) < 1e-15) {
      if (std::abs(o[k]) > h) return kInf;
      continue;
    }
    double a = (-h - o[k]) / d[k], b = (h - o[k]) / d[k];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
  }
  return t0 <= t1 ? t0 : kInf;
}

// First intersection with a sphere of radius r at c (origin outside); inf if missed.
double RaySphereEntry(const Eigen::Vector3d& c, double r, const Eigen::Vector3d& o,
                      const Eigen::Vector3d& d) {
  const Eigen::Vector3d oc = o - c;
  const double b = oc.dot(d), disc = b * b - (oc.squaredNorm() - r * r);
  if (disc < 0.0) return kInf;
  const double t = -b - std::sqrt(disc);
  return t >= 0.0 ? t : kInf;
}

// Moller-Trumbore in double, both faces, t in [0, inf).
double MollerTrumbore(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& a,
                      const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d e1 = b - a, e2 = c - a, p = d.cross(e2);
  const double det = e1.dot(p);
  if (std::abs(det) < 1e-300) return kInf;
  const double inv = 1.0 / det;
  const Eigen::Vector3d s = o - a;
  const double u = s.dot(p) * inv;
  if (u < 0.0 || u > 1.0) return kInf;
  const Eigen::Vector3d q = s.cross(e1);
  const double v = d.dot(q) * inv;
  if (v < 0.0 || u + v > 1.0) return kInf;
  const double t = e2.dot(q) * inv;
  return t >= 0.0 ? t : kInf;
}

struct BruteHit {
  double range = kInf;
  int object_id = -1;
};

BruteHit BruteForce(const WorldModel& world, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  BruteHit best;
  for (const WorldObject& object : world.objects) {
    const auto& v = object.mesh.vertices_I;
    for (const Eigen::Vector3i& t : object.mesh.triangles) {
      const double range = MollerTrumbore(o, d, v[t[0]], v[t[1]], v[t[2]]);
      if (range < best.range) best = {range, object.id};
    }
  }
  return best;
}

TEST(EmbreeScene, BoxRangesMatchTheSlabMethodTo1e4) {
  const Eigen::Isometry3d pose = Pose({4.0, -1.0, -2.0}, Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix());
  const Eigen::Vector3d extents(2.0, 1.0, 3.0);
  WorldModel world;
  world.objects.push_back(WithId(MakeBox("box", pose, extents), 7));
  const EmbreeScene scene(world);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> jitter(-1.6, 1.6);
  int hits = 0, checked = 0;
  for (int i = 0; i < 4000; ++i) {
    const Eigen::Vector3d o = pose.translation() + 8.0 * RandomUnit(rng);
    const Eigen::Vector3d target = pose.translation() + Eigen::Vector3d(jitter(rng), jitter(rng), jitter(rng));
    const Eigen::Vector3d d = (target - o).normalized();
    const double expected = RayBoxEntry(pose, extents, o, d);
    const RayHit hit = scene.CastRay(o, d.cast<float>());
    ++checked;
    ASSERT_EQ(hit.hit, std::isfinite(expected)) << "ray " << i;
    if (!hit.hit) continue;
    ++hits;
    EXPECT_NEAR(hit.range, expected, kTol) << "ray " << i;
    EXPECT_EQ(hit.object_id, 7);
  }
  EXPECT_GT(hits, checked / 3);  // the test exercises hits, not only misses
  EXPECT_LT(hits, checked);
}

TEST(EmbreeScene, SphereRaysThroughVerticesMatchTheAnalyticSphereTo1e4) {
  // The geodesic sphere's vertices lie on the true sphere, so a ray entering the mesh at a
  // vertex also enters the true sphere there: its range is analytic. Each ray is aimed 1e-5 m
  // from the vertex into one of its facets (the range changes by < 1e-5 m): a ray within a float
  // ulp of a vertex can slip between the facets around it (measured with this seed: exactly
  // through the vertex 16 of 163 rays slip without RTC_SCENE_FLAG_ROBUST, 1 with it; 1e-6 m off
  // 8 and 0; 1e-5 m off none; sensing/README.md).
  const Eigen::Vector3d c(1.0, 2.0, -3.0);
  const double r = 2.5;
  WorldModel world;
  world.objects.push_back(WithId(MakeSphere("ball", c, r, 3), 3));
  const TriangleMesh& mesh = world.objects[0].mesh;
  std::vector<Eigen::Vector3d> facet_centre(mesh.vertices_I.size());  // of one facet per vertex
  for (const Eigen::Vector3i& t : mesh.triangles) {
    for (int j = 0; j < 3; ++j) {
      facet_centre[t[j]] = (mesh.vertices_I[t[0]] + mesh.vertices_I[t[1]] + mesh.vertices_I[t[2]]) / 3.0;
    }
  }
  for (bool robust : {false, true}) {
    EmbreeSceneConfig config;
    config.robust = robust;
    const EmbreeScene scene(world, config);
    std::mt19937_64 rng(2);
    int checked = 0;
    for (std::size_t k = 0; k < mesh.vertices_I.size(); ++k) {
      const Eigen::Vector3d& v = mesh.vertices_I[k];
      const Eigen::Vector3d o = c + 9.0 * RandomUnit(rng);
      const Eigen::Vector3d d = (v - o).normalized();
      if (d.dot((v - c) / r) > -0.3) continue;  // only vertices clearly facing the origin
      ++checked;
      const double analytic = RaySphereEntry(c, r, o, d);
      ASSERT_NEAR(analytic, (v - o).norm(), 1e-9);
      const Eigen::Vector3d aim = v + 1e-5 * (facet_centre[k] - v).normalized();
      const RayHit hit = scene.CastRay(o, (aim - o).normalized().cast<float>());
      ASSERT_TRUE(hit.hit) << "robust " << robust << " vertex " << k;
      EXPECT_NEAR(hit.range, analytic, kTol) << "robust " << robust << " vertex " << k;
      EXPECT_EQ(hit.object_id, 3);
    }
    EXPECT_GT(checked, 100);
  }
}

TEST(EmbreeScene, SphereRangesLieBetweenTheCircumscribedAndInscribedSpheres) {
  // Every facet point p satisfies r_in <= |p - c| <= r, r_in = the smallest facet-plane distance
  // from the centre; so a ray entering the inner sphere enters the mesh in [t(r), t(r_in)].
  const Eigen::Vector3d c(-2.0, 0.5, -1.0);
  const double r = 1.5;
  WorldModel world;
  world.objects.push_back(MakeSphere("ball", c, r, 4));
  const TriangleMesh& mesh = world.objects[0].mesh;
  double r_in = r;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices_I[t[0]];
    const Eigen::Vector3d n = (mesh.vertices_I[t[1]] - a).cross(mesh.vertices_I[t[2]] - a).normalized();
    r_in = std::min(r_in, std::abs(n.dot(a - c)));
  }
  EXPECT_LT(r - r_in, 2e-3);  // 4 subdivisions of 1.5 m: facets within 2 mm of the sphere
  const EmbreeScene scene(world);
  std::mt19937_64 rng(3);
  int inside = 0;
  for (int i = 0; i < 3000; ++i) {
    const Eigen::Vector3d o = c + 6.0 * RandomUnit(rng);
    const Eigen::Vector3d d = ((c + 1.2 * r * RandomUnit(rng)) - o).normalized();
    const double t_outer = RaySphereEntry(c, r, o, d), t_inner = RaySphereEntry(c, r_in, o, d);
    const RayHit hit = scene.CastRay(o, d.cast<float>());
    if (!std::isfinite(t_outer)) {
      EXPECT_FALSE(hit.hit) << "ray " << i << " misses the circumscribed sphere";
      continue;
    }
    if (!std::isfinite(t_inner)) continue;  // grazes between the two spheres: either is right
    ++inside;
    ASSERT_TRUE(hit.hit) << "ray " << i;
    EXPECT_GE(hit.range, t_outer - 1e-5);
    EXPECT_LE(hit.range, t_inner + 1e-5);
  }
  EXPECT_GT(inside, 1000);
}

// A world of rotated boxes, cylinders and spheres floating apart (no coplanar faces).
WorldModel RandomWorld(std::mt19937_64& rng) {
  WorldModel world;
  std::uniform_real_distribution<double> pos(-10.0, 10.0), size(0.3, 2.0);
  for (int k = 0; k < 24; ++k) {
    const Eigen::Isometry3d pose = Pose({pos(rng), pos(rng), pos(rng)}, RandomRotation(rng));
    const std::string name = "object/" + std::to_string(k);
    WorldObject object;
    switch (k % 3) {
      case 0: object = MakeBox(name, pose, {size(rng), size(rng), size(rng)}); break;
      case 1: object = MakeCylinder(name, pose, 0.5 * size(rng), 2.0 * size(rng), 16); break;
      default: object = MakeSphere(name, pose.translation(), size(rng), 2); break;
    }
    object.id = 100 + k;  // ids need not be indices: the scene maps geomID back to them
    world.objects.push_back(std::move(object));
  }
  return world;
}

TEST(EmbreeScene, AgreesWithBruteForceMollerTrumboreOnRandomRays) {
  std::mt19937_64 rng(4);
  const WorldModel world = RandomWorld(rng);
  const EmbreeScene scene(world);
  ASSERT_EQ(scene.geometry_count(), world.objects.size());
  ASSERT_EQ(scene.triangle_count(), world.TriangleCount());
  std::uniform_real_distribution<double> pos(-14.0, 14.0);
  std::uniform_int_distribution<std::size_t> pick(0, world.objects.size() - 1);
  int hits = 0;
  const int kRays = 5000;
  for (int i = 0; i < kRays; ++i) {
    const Eigen::Vector3d o(pos(rng), pos(rng), pos(rng));
    // Half the rays aim at an object (so most hit), half go anywhere.
    Eigen::Vector3d d;
    if (i % 2 == 0) {
      const WorldObject& target = world.objects[pick(rng)];
      d = (target.pose_IO.translation() + 0.5 * RandomUnit(rng) - o).normalized();
    } else {
      d = RandomUnit(rng);
    }
    // Embree works in float: compare with the brute force on the same float-rounded ray.
    const Eigen::Vector3f df = d.cast<float>();
    const BruteHit expected = BruteForce(world, scene.RayOrigin(o), df.cast<double>());
    const RayHit hit = scene.CastRay(o, df);
    ASSERT_EQ(hit.hit, std::isfinite(expected.range)) << "ray " << i;
    if (!hit.hit) continue;
    ++hits;
    EXPECT_NEAR(hit.range, expected.range, kTol) << "ray " << i;
    EXPECT_EQ(hit.object_id, expected.object_id) << "ray " << i;
  }
  EXPECT_GT(hits, kRays / 3);
}

TEST(EmbreeScene, FanBatchingsAgreeWithSingleRays) {
  std::mt19937_64 rng(5);
  const WorldModel world = RandomWorld(rng);
  const EmbreeScene scene(world);
  std::vector<Eigen::Vector3f> directions;
  for (int i = 0; i < 1001; ++i) directions.push_back(RandomUnit(rng).cast<float>());  // not a multiple of 16
  RayFan fan;
  fan.origin_I = Eigen::Vector3d(0.5, -0.25, 1.0);
  fan.R_IS = RandomRotation(rng).cast<float>();
  fan.directions_S = directions.data();
  fan.count = directions.size();
  fan.t_far = 12.0f;
  for (RayBatching batching : {RayBatching::kSingle, RayBatching::kPacket8, RayBatching::kPacket16}) {
    std::vector<float> range(fan.count, -1.0f);
    std::vector<std::int32_t> id(fan.count, -2);
    scene.CastFan(fan, batching, range.data(), id.data());
    int hits = 0;
    for (std::size_t i = 0; i < fan.count; ++i) {
      const RayHit one = scene.CastRay(fan.origin_I, fan.R_IS * directions[i], 0.0f, fan.t_far);
      ASSERT_EQ(std::isfinite(range[i]), one.hit) << RayBatchingName(batching) << " ray " << i;
      EXPECT_EQ(id[i], one.object_id);
      if (one.hit) {
        ++hits;
        EXPECT_NEAR(range[i], one.range, kTol);
        EXPECT_LE(range[i], fan.t_far);
      }
    }
    EXPECT_GT(hits, 30) << RayBatchingName(batching);
  }
}

TEST(EmbreeScene, RangeWindowAndEmptyWorld) {
  WorldModel world;
  world.objects.push_back(MakeBox("wall", Pose({10.0, 0.0, 0.0}), {2.0, 20.0, 20.0}));
  const EmbreeScene scene(world);
  const Eigen::Vector3d o = Eigen::Vector3d::Zero();
  const Eigen::Vector3f x = Eigen::Vector3f::UnitX();
  EXPECT_NEAR(scene.CastRay(o, x).range, 9.0, kTol);
  EXPECT_FALSE(scene.CastRay(o, x, 0.0f, 8.5f).hit);                 // beyond t_far: a miss
  EXPECT_NEAR(scene.CastRay(o, x, 9.5f).range, 11.0, kTol);          // t_near skips the near face
  EXPECT_FALSE(scene.CastRay(o, -x).hit);
  EXPECT_EQ(scene.CastRay(o, -x).object_id, -1);
  EXPECT_TRUE(std::isinf(scene.CastRay(o, -x).range));

  const EmbreeScene empty(WorldModel{});
  EXPECT_EQ(empty.geometry_count(), 0u);
  EXPECT_FALSE(empty.CastRay(o, x).hit);
}

TEST(EmbreeScene, IsMovableAndMapsGeometriesToObjectIds) {
  WorldModel world;
  world.objects.push_back(WithId(MakeBox("a", Pose({5, 0, 0}), {1, 1, 1}), 42));
  world.objects.push_back(WithId(WorldObject{}, 9));  // no triangles: no geometry
  world.objects.push_back(WithId(MakeBox("b", Pose({-5, 0, 0}), {1, 1, 1}), 17));
  EmbreeScene first(world);
  EmbreeScene scene(std::move(first));
  EXPECT_EQ(scene.geometry_count(), 2u);
  EXPECT_EQ(scene.ObjectIdOfGeometry(0), 42);
  EXPECT_EQ(scene.ObjectIdOfGeometry(1), 17);
  EXPECT_EQ(scene.ObjectIdOfGeometry(2), -1);
  EXPECT_EQ(scene.ObjectIdOfGeometry(static_cast<unsigned int>(-1)), -1);
  EXPECT_EQ(scene.CastRay(Eigen::Vector3d::Zero(), -Eigen::Vector3f::UnitX()).object_id, 17);
  EXPECT_GT(scene.build_seconds(), 0.0);
  EXPECT_NE(scene.native_scene(), nullptr);
}

TEST(EmbreeScene, BuildQualitiesGiveTheSameRanges) {
  std::mt19937_64 rng(6);
  const WorldModel world = RandomWorld(rng);
  EmbreeSceneConfig low, high;
  low.build_quality = BvhQuality::kLow;
  high.build_quality = BvhQuality::kHigh;
  high.threads = 1;
  const EmbreeScene a(world, low), b(world, high);
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector3d o = Eigen::Vector3d::Zero();
    const Eigen::Vector3f d = RandomUnit(rng).cast<float>();
    const RayHit ha = a.CastRay(o, d), hb = b.CastRay(o, d);
    ASSERT_EQ(ha.hit, hb.hit);
    if (ha.hit) {
      EXPECT_NEAR(ha.range, hb.range, kTol);
    }
    EXPECT_EQ(ha.object_id, hb.object_id);
  }
}

std::string ErrorOf(const WorldModel& world, const EmbreeSceneConfig& config = {}) {
  try {
    EmbreeScene scene(world, config);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(EmbreeScene, RefusesBadMeshesAndConfigs) {
  WorldModel world;
  world.objects.push_back(MakeBox("a", Pose({5, 0, 0}), {1, 1, 1}));
  world.objects.push_back(MakeBox("b", Pose({-5, 0, 0}), {1, 1, 1}));
  world.objects[1].mesh.triangles[3] = Eigen::Vector3i(0, 1, 8);
  EXPECT_EQ(ErrorOf(world),
            "world.objects[1].mesh.triangles[3] = (0, 1, 8): vertex index out of [0, 8)");
  world.objects[1] = MakeBox("b", Pose({-5, 0, 0}), {1, 1, 1});
  world.objects[0].mesh.vertices_I[2].y() = std::nan("");
  EXPECT_EQ(ErrorOf(world), "world.objects[0].mesh.vertices_I[2]: must be finite");
  EmbreeSceneConfig config;
  config.threads = -1;
  EXPECT_EQ(ErrorOf(WorldModel{}, config), "embree.threads = -1: must be >= 0");
}

// The scene keeps its floats relative to the world's centre, so a world translated by a
// georeferenced offset gives the same hits as at the origin. In world-frame floats a coordinate
// at 1e7 m rounds by 0.5 m: ranges would differ by up to a metre.
TEST(EmbreeScene, FarFromTheOriginGivesTheSameRangesAsAtTheOrigin) {
  const WorldModel near = testing::FarTestScene();
  const EmbreeScene at_origin(near);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> xy(-3.0, 3.0), z(-4.0, -0.5);
  std::vector<Eigen::Vector3d> origins;
  std::vector<Eigen::Vector3f> directions;
  for (int i = 0; i < 3000; ++i) {
    origins.emplace_back(xy(rng), xy(rng), z(rng));
    directions.push_back(RandomUnit(rng).cast<float>());
  }
  for (const Eigen::Vector3d& offset : testing::FarOffsets()) {
    const EmbreeScene far(testing::Translated(near, offset));
    EXPECT_LT((far.origin_I() - (at_origin.origin_I() + offset)).norm(), 1e-8 * offset.norm());
    EXPECT_EQ(far.extent(), at_origin.extent());
    int hits = 0;
    double worst = 0.0;
    for (std::size_t i = 0; i < origins.size(); ++i) {
      const RayHit a = at_origin.CastRay(origins[i], directions[i]);
      const RayHit b = far.CastRay(origins[i] + offset, directions[i]);
      ASSERT_EQ(a.hit, b.hit) << "offset " << offset.x() << " ray " << i;
      ASSERT_EQ(a.object_id, b.object_id) << "offset " << offset.x() << " ray " << i;
      if (!a.hit) continue;
      ++hits;
      worst = std::max(worst, std::abs(double(a.range) - double(b.range)));
    }
    EXPECT_GT(hits, 1500);
    EXPECT_LE(worst, 1e-5) << "offset " << offset.x();  // embree_scene.h's offset invariance
    // A fan (one conversion of its origin) agrees with the single rays.
    RayFan fan;
    fan.origin_I = origins[0] + offset;
    fan.directions_S = directions.data();
    fan.count = directions.size();
    fan.t_far = 50.0f;
    std::vector<float> range(fan.count);
    std::vector<std::int32_t> id(fan.count);
    far.CastFan(fan, RayBatching::kPacket16, range.data(), id.data());
    for (std::size_t i = 0; i < fan.count; ++i) {
      const RayHit one = at_origin.CastRay(origins[0], directions[i], 0.0f, fan.t_far);
      ASSERT_EQ(id[i], one.object_id) << "ray " << i;
      if (one.hit) {
        ASSERT_NEAR(range[i], one.range, 1e-5) << "ray " << i;
      }
    }
  }
}

// Absolute precision where it is weakest: a wall 3.3 km from the centre of a world 1e6 m from
// the origin, against the exact range, within the bound embree_scene.h states.
TEST(EmbreeScene, AWall3p3KmFromTheCentreOfAFarWorldIsWithinTheStatedBound) {
  const Eigen::Vector3d offset(1e6, -4e5, -300.0);
  WorldModel world;
  world.objects.push_back(WithId(MakeGroundPlane("ground", 0.0, 8000.0), 0));
  world.objects.push_back(WithId(MakeBox("wall", Pose({3300.2, 0.0, -5.0}), {0.4, 40.0, 10.0}), 1));
  const EmbreeScene scene(testing::Translated(world, offset));
  EXPECT_NEAR(scene.extent(), 4000.0, 1e-9);
  EXPECT_EQ(scene.vertex_rounding(), std::ldexp(1.0, 11 - 24));  // half an ulp in [2048, 4096)
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst = 0.0;
  int checked = 0;
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d o = offset + Eigen::Vector3d(3295.0 + 2.0 * u(rng), 3.0 * u(rng), -2.0 + u(rng));
    // The ray leaves from o rounded to the scene's floats: within 2^-24 |o - centre| per axis.
    const Eigen::Vector3d from = scene.RayOrigin(o);
    EXPECT_LE((from - o).lpNorm<Eigen::Infinity>(),
              std::ldexp(1.0, -24) * (o - scene.origin_I()).lpNorm<Eigen::Infinity>());
    const Eigen::Vector3d d = Eigen::Vector3d(1.0, 0.6 * u(rng), 0.1 * u(rng)).normalized();
    const RayHit hit = scene.CastRay(o, d.cast<float>());
    ASSERT_TRUE(hit.hit);
    ASSERT_EQ(hit.object_id, 1);
    const double cos_incidence = d.x();
    const double exact = (offset.x() + 3300.0 - from.x()) / d.x();  // the wall's face x = 3300
    const double bound = 2.0 * (scene.vertex_rounding() + std::ldexp(1.0, -24) * (scene.extent() + exact)) *
                             std::sqrt(3.0) / cos_incidence + 1e-7 * exact / cos_incidence;
    const double error = std::abs(hit.range - exact);
    EXPECT_LE(error, bound) << "ray " << i;
    worst = std::max(worst, error);
    ++checked;
  }
  EXPECT_EQ(checked, 2000);
  EXPECT_LT(worst, 1e-3);  // the 1 mm the default max_vertex_rounding promises
}

TEST(EmbreeScene, RefusesAWorldTooLargeForItsFloats) {
  WorldModel world;
  world.source = "big.yaml";
  world.objects.push_back(MakeGroundPlane("ground", 0.0, 80000.0));  // extent 40 km
  try {
    const EmbreeScene scene(testing::Translated(world, {1e6, 0.0, 0.0}));
    ADD_FAILURE() << "an 80 km world was accepted at 1 mm";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("big.yaml translated: vertices extend 4e+04 m from the scene centre (1e+06, 0, 0)", 0), 0u) << what;
    EXPECT_NE(what.find("0.001953125 m > embree.max_vertex_rounding = 0.001 m"), std::string::npos) << what;
  }
  EmbreeSceneConfig lenient;
  lenient.max_vertex_rounding = 0.002;
  const EmbreeScene scene(world, lenient);
  EXPECT_EQ(scene.vertex_rounding(), std::ldexp(1.0, -9));
  lenient.max_vertex_rounding = 0.0;
  EXPECT_THROW(EmbreeScene(world, lenient), std::invalid_argument);
}

}  // namespace
}  // namespace hoverguard
