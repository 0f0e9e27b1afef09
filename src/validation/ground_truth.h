#pragma once
// Ground truth for the simulator, with FCL: the true clearance of a point to every obstacle near
// it, and collisions of the vehicle's shape (at a pose, and swept over one step) with the world.
// Built once from a WorldModel; every query is const and may run from several threads at once.
//
// How (FCL stays behind this header):
// - one fcl::BVHModel<OBBRSS> per object, from the same world-frame triangles the lidar sees
//   (degenerate triangles dropped); never AABB BVHs, which FCL copies on every query;
// - a broadphase, fcl::DynamicAABBTreeCollisionManager over one box per object (the object's
//   bounds), so a query only touches objects whose bounds come near it;
// - closest points: a walk of each candidate's OBBRSS tree, nearer child first, pruning nodes
//   farther than the best triangle so far (or than the search radius), with the exact
//   point-triangle test of point_triangle.h at the leaves. Not fcl::distance(): its
//   sphere-triangle leaf (sphereTriangleDistance) returns without writing the distance when the
//   sphere touches the triangle, and the traversal then uses the uninitialised value, so a query
//   point on a surface gets garbage; it also bounds the point by an RSS and pays rectangle-
//   rectangle tests: 9.5 us against 2.0 us per query on a 1,280-triangle sphere, 39 against
//   22 us on a 327,680-triangle one;
// - inside or outside: the sign of <p - c, N>, N the angle-weighted pseudonormal of the feature
//   (face, edge, vertex) the closest point c lies on (Baerentzen and Aanaes, IEEE TVCG 2005);
//   exact for closed, consistently oriented meshes (counter-clockwise seen from outside, as
//   world_model.h requires). Coincident vertices are welded first, so meshes that repeat a
//   vertex per face (flat shading) are handled. An open sheet's "inside" is the side its
//   normals point away from; a ground plane's solid is the slab below it, as deep as it is wide;
// - collision: a sphere collides when a triangle is within its radius (the walk above, bounded
//   by the radius); a capsule by fcl::collide against each candidate's BVH. Surfaces only: a
//   shape entirely inside an obstacle touches no triangle, so when no surface is touched the
//   shape's centre is tested for being inside (the shape is connected, so it is then entirely
//   inside or entirely outside each object). That test costs a closest-point query, and runs
//   only when the centre is within the object's bounds;
// - swept: FCL 0.7's continuous collision is not used (its conservative advancement segfaulted
//   for a sphere against an OBBRSS mesh, DESIGN.md). The step is checked as a capsule of the
//   shape's bounding radius around the segment p0 -> p1, which contains every position of the
//   shape while its centre moves along the segment, in any orientation: conservative, and exact
//   for a sphere in translation. The centre's true path over a step leaves the chord by at most
//   a_max dt^2 / 8 (6 um for 50 m/s^2 at 1 ms).

#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "src/validation/vehicle_shape.h"
#include "src/world/world_model.h"

namespace hoverguard {

// One obstacle near a query point p.
struct ObstacleClearance {
  int object_id = -1;       // its index in WorldModel::objects (WorldObject::id)
  double distance = 0.0;    // [m] >= 0, from p to the object's surface (its triangles)
  double signed_distance = 0.0;  // [m] distance, negated when p is inside the object
  bool inside = false;
  Eigen::Vector3d closest_point_I = Eigen::Vector3d::Zero();  // on the surface, world frame
  // Outward unit normal at the closest point: (p - c) / |p - c| outside, (c - p) / |c - p|
  // inside; within 1e-9 m of the surface (where that direction is rounding noise), the surface's
  // pseudonormal there (the face normal inside a face).
  Eigen::Vector3d normal_I = Eigen::Vector3d::Zero();
  int triangle = -1;        // index of the closest triangle in WorldObject::mesh.triangles
};

struct ClearanceResult {
  // Every object whose surface is closer than the radius, and every object p is inside of
  // (even deeper than the radius), by increasing signed distance (ties by id).
  std::vector<ObstacleClearance> obstacles;
  // [m] the smallest signed distance of obstacles; +inf when none, which proves only that
  // nothing is closer than the radius.
  double min_clearance = 0.0;
  int nearest_object_id = -1;  // -1 when obstacles is empty
  // [m] a lower bound of the signed distance from p to every object of the world:
  // min(min_clearance, radius). What the skip rule (skip_rule.h) needs.
  double clearance_bound = 0.0;
  int candidates_tested = 0;   // objects the broadphase passed to the exact test
};

struct ContactInfo {
  int object_id = -1;  // its index in WorldModel::objects (WorldObject::id)
  // A point of the overlap, world frame: for a sphere the surface point nearest its centre, for
  // a capsule FCL's contact position; the shape's centre when it is entirely inside the object.
  Eigen::Vector3d point_I = Eigen::Vector3d::Zero();
  bool shape_inside = false;  // true: no surface contact, the shape is entirely inside
};

struct CollisionCheck {
  bool collides = false;
  std::vector<ContactInfo> contacts;  // one per colliding object, by increasing id
  int candidates_tested = 0;          // objects the broadphase passed to the exact test
  int FirstObjectId() const { return contacts.empty() ? -1 : contacts.front().object_id; }
};

class GroundTruth {
 public:
  // Builds the BVHs, the pseudonormals and the broadphase, once: 19 ms for 150 trunks of 64
  // triangles, 2.3 s for a 327,680-triangle mesh (almost all of it FCL's OBBRSS fitting).
  // Throws std::invalid_argument for a triangle with an index out of range or a non-finite
  // vertex, naming it ("world.objects[2].mesh.triangles[7] = ..."). Objects without a
  // non-degenerate triangle are kept but never reported.
  explicit GroundTruth(const WorldModel& world);
  ~GroundTruth();
  // Movable (a moved-from GroundTruth may only be destroyed or assigned to), not copyable.
  GroundTruth(GroundTruth&&) noexcept;
  GroundTruth& operator=(GroundTruth&&) noexcept;
  GroundTruth(const GroundTruth&) = delete;
  GroundTruth& operator=(const GroundTruth&) = delete;

  // (a) The obstacles near the point p_I (the vehicle's centre): those closer than radius [m]
  // (> 0, +inf for the whole world) with their true closest point, distance and outward
  // normal, and the overall minimum clearance. (d), when a check may be skipped after it, is
  // CanSkipCollisionCheck in skip_rule.h. Throws std::invalid_argument for a non-finite
  // p_I or a radius that is not > 0.
  ClearanceResult Clearance(const Eigen::Vector3d& p_I, double radius) const;

  // (b) Whether the shape, centred at p_I with attitude q_IB (body to world; a capsule's axis
  // is the shape's body axis), overlaps any obstacle. Throws std::invalid_argument for an
  // invalid shape (VehicleShape::Validate) or a non-finite pose.
  CollisionCheck Collide(const VehicleShape& shape, const Eigen::Vector3d& p_I,
                         const Eigen::Quaterniond& q_IB) const;

  // (c) Whether the shape can touch an obstacle while its centre moves from p0_I to p1_I
  // (one dynamics step): a capsule of radius shape.BoundingRadius() around the segment
  // (a sphere when p0 = p1) collided with the world. Conservative (see the top of this file).
  CollisionCheck SweptCollide(const VehicleShape& shape, const Eigen::Vector3d& p0_I,
                              const Eigen::Vector3d& p1_I) const;

  int ObjectCount() const;
  std::size_t TriangleCount() const;  // non-degenerate triangles in the BVHs

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hoverguard
