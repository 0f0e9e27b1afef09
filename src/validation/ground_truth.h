#pragma once
// Ground truth for the simulator: the true clearance of a point to every obstacle near it, and
// collisions of the vehicle's shape (at a pose, and swept over one step) with the world. Built
// once from a WorldModel; every query is const and may run from several threads at once.
//
// Right for any triangle soup (overlapping solids, open surfaces, inverted or mixed winding,
// near-duplicate vertices, T-junctions), because contact is decided by surface proximity, never
// by winding:
// - distance: the exact distance from the point (or segment) to the object's triangles, the
//   minimum of point_triangle.h's exact leaf tests over a BVH walk, up to rounding: within
//   2e-14 m of brute force near the origin and 2e-10 m (about one spacing of doubles) at 1e6 m
//   (triangle_soup_test), so about 2e-9 m at 1e7 m;
// - collision: a sphere touches an object exactly when a triangle is within its radius
//   (touching counts), a capsule when a triangle is within its radius of its segment; a step's
//   swept volume is a capsule around the centre's chord (SweptCollide);
// - "inside" only where it is certain, and then the shape collides even with no triangle near:
//   * kGroundPlane and kHeightfield objects are the solid below their sheet: inside iff the
//     sheet covers (x, y) and p is below (NED: larger z than) every layer of it there (down to
//     1000 km), whatever its winding;
//   * other objects, per connected component (triangles sharing an edge, after welding vertices
//     closer than kWeldTolerance): inside iff the component is closed (every edge shared by
//     exactly two faces), consistently wound (each such edge traversed once each way) and of
//     non-zero volume, and the sign of <p - c, N> says so, N the angle-weighted pseudonormal of
//     the feature (face, edge, vertex) the component's closest point c lies on (Baerentzen and
//     Aanaes, IEEE TVCG 2005; exact for such components). A closed component wound inside out
//     (negative signed volume) is flipped for the test. Everything else (open, non-manifold,
//     inconsistently wound) has an unsigned distance only and is never "inside".
//   A closed component is assumed not to intersect itself (not checked), and a cavity (an
//   inward-facing closed shell inside another) is flipped like any inverted part, so it counts
//   as solid.
// What is computed once at load, per object and component, is Topology() (hoverguard world
// prints it); the constructor logs one spdlog warning per world (once per process) naming the
// mesh objects with components whose inside cannot be trusted.
//
// How (FCL stays behind this header): one fcl::BVHModel<OBBRSS> per component, from the same
// world-frame triangles the lidar sees (degenerate triangles dropped; never AABB BVHs, which FCL
// copies on every query); a broadphase, fcl::DynamicAABBTreeCollisionManager over one box per
// component (a sheet's box reaches 1000 km below it); closest points by a
// walk of each candidate's OBBRSS tree, nearer child first, pruning nodes farther than the best
// triangle so far (or than the search radius). Not fcl::distance(): its sphere-triangle leaf
// returns without writing the distance when the sphere touches the triangle. Not
// fcl::collide() for capsules either: the same walk with segment-triangle leaves decides it
// exactly, gives the closest points the collision monitor measures at, and is twice as fast.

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
  double distance = 0.0;    // [m] >= 0, from p to the object's surface (its triangles): exact
  double signed_distance = 0.0;  // [m] distance, negated when p is inside the object
  // p is inside a sheet's solid or a trusted closed component (see the top of this file);
  // never for an open, non-manifold or inconsistently wound part.
  bool inside = false;
  Eigen::Vector3d closest_point_I = Eigen::Vector3d::Zero();  // on the surface, world frame
  // Unit normal at the closest point, pointing to p's side: (p - c) / |p - c| outside,
  // (c - p) / |c - p| inside; within 1e-9 m of the surface (where that direction is rounding
  // noise), the pseudonormal of a trusted component there, else the triangle's face normal.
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
  // A point of the overlap, world frame: the object's surface point nearest the shape's core
  // (the sphere's centre, the capsule's segment); the shape's centre only when the shape is
  // entirely inside a sheet's solid or a trusted closed component (shape_inside).
  Eigen::Vector3d point_I = Eigen::Vector3d::Zero();
  // The point of the core nearest point_I (for a swept check, on the chord p0 -> p1), and the
  // distance between them [m], <= the radius; for shape_inside, the centre and 0.
  Eigen::Vector3d core_point_I = Eigen::Vector3d::Zero();
  double distance = 0.0;
  bool shape_inside = false;  // true: no surface contact, the shape is entirely inside
};

// Computed once at load, per edge-connected component of an object (after welding).
struct ComponentTopology {
  int triangles = 0;
  bool closed = false;              // every edge shared by exactly two faces
  bool consistently_wound = false;  // no edge has more than two faces, and each edge with two
                                    // is traversed once each way by them
  bool flipped = false;             // trusted and wound inside out: flipped for the inside test
  bool inside_trusted = false;      // closed, consistently wound, non-zero volume
};

enum class InsideTest {
  kNone,            // no component is trusted: unsigned distance only
  kSomeComponents,  // inside only of its trusted components
  kEveryComponent,  // every component trusted: the object is a union of closed solids
  kBelowSheet,      // kGroundPlane, kHeightfield: the solid below the sheet
};
const char* InsideTestName(InsideTest test);  // "none", "partial", "closed", "below-sheet"

struct ObjectTopology {
  int object_id = -1;
  ObjectKind kind = ObjectKind::kMesh;
  int triangles = 0;        // non-degenerate
  int welded_vertices = 0;  // distinct vertices after welding
  // Edge-connected components, in order of their first triangle; triangles that welding
  // collapsed (an edge shorter than kWeldTolerance) form one last, open component. A sheet
  // object (kBelowSheet) is one component, whatever its connectivity.
  std::vector<ComponentTopology> components;
  InsideTest inside_test = InsideTest::kNone;
  int ClosedComponents() const;
  int TrustedComponents() const;
  int FlippedComponents() const;
};

struct CollisionCheck {
  bool collides = false;
  std::vector<ContactInfo> contacts;  // one per colliding object, by increasing id
  int candidates_tested = 0;          // objects the broadphase passed to the exact test
  double radius = 0.0;  // [m] the radius tested around the core (the shape's, or a swept one)
  int FirstObjectId() const { return contacts.empty() ? -1 : contacts.front().object_id; }
};

class GroundTruth {
 public:
  // [m] vertices of an object closer than this are one vertex for the topology (components,
  // closedness, pseudonormals); distances always use the original vertices. It must exceed the
  // jitter of exporters' duplicated vertices (1e-7 m) and the spacing of doubles far from the
  // origin (2e-9 m at 1e7 m: 500 of them), and stay below any real feature. A pair it fails to
  // weld leaves a component open: unsigned distance only, never a wrong "inside".
  static constexpr double kWeldTolerance = 1e-6;

  // Builds the topology, the BVHs, the pseudonormals and the broadphase, once: 19 ms for 150
  // trunks of 64 triangles, 2.3 s for a 327,680-triangle mesh (almost all of it FCL's OBBRSS
  // fitting).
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
  // (> 0, +inf for the whole world) with their true closest point, distance and normal, and
  // the overall minimum clearance (negative only when p is inside, see the top of this file). (d), when a check may be skipped after it, is
  // CanSkipCollisionCheck in skip_rule.h. Throws std::invalid_argument for a non-finite
  // p_I or a radius that is not > 0.
  ClearanceResult Clearance(const Eigen::Vector3d& p_I, double radius) const;
  // The same query for the nearest obstacle only, bit for bit Clearance's min_clearance,
  // nearest_object_id and clearance_bound, with `obstacles` holding just that nearest one
  // (Clearance's front()) and candidates_tested the objects the broadphase passed. Faster: the
  // objects are taken nearest root bound first, and one whose bounding volume is provably
  // farther than the nearest found so far (by more than a rounding margin) and that does not
  // contain p is not searched (the collision monitor's per-step query). With `object_class`
  // (per object id, 0 or 1: e.g. ground or not), the nearest of each class is kept, the pruning
  // done per class, and `obstacles` holds each class's nearest by increasing signed distance
  // (ties by object id), so Clearance's nearest ground and nearest other obstacle, to the bit.
  ClearanceResult NearestClearance(const Eigen::Vector3d& p_I, double radius,
                                   const std::vector<char>* object_class = nullptr) const;

  // (b) Whether the shape, centred at p_I with attitude q_IB (body to world; a capsule's axis
  // is the shape's body axis), overlaps any obstacle. Throws std::invalid_argument for an
  // invalid shape (VehicleShape::Validate) or a non-finite pose.
  CollisionCheck Collide(const VehicleShape& shape, const Eigen::Vector3d& p_I,
                         const Eigen::Quaterniond& q_IB) const;

  // (c) Whether the shape can touch an obstacle while its centre moves from p0_I to p1_I
  // (one dynamics step) along a path within path_deviation [m] (>= 0) of that chord: a
  // capsule of radius shape.BoundingRadius() + path_deviation around the chord (a sphere when
  // p0 = p1) collided with the world. It holds every position of the shape along such a path,
  // in any orientation: exact for a sphere moving along the chord, conservative for a capsule
  // (by up to length / 2 across its axis) and by path_deviation. CollisionCheck::radius is
  // the radius tested around the chord.
  CollisionCheck SweptCollide(const VehicleShape& shape, const Eigen::Vector3d& p0_I,
                              const Eigen::Vector3d& p1_I, double path_deviation = 0.0) const;

  // (c') The same with the attitude known: q1_IB at the step's end, and the body turning by at
  // most rotation_bound [rad] (>= 0) over the step (skip_rule.h, StepRotationBound). For a
  // sphere it is (c). A capsule's segment, axis a1 at the end, then stays within
  // (length / 2) min(rotation_bound, 2) of the parallelogram {c + s a1 length / 2 : c on the
  // chord, |s| <= 1}, which N + 1 segments parallel to a1, centred at evenly spaced points of
  // the chord (spacing h <= 2 mm, N <= 64), cover to within h / 2. Each is tested with radius
  // radius + path_deviation + (length / 2) min(rotation_bound, 2) + h / 2 (conservative by that
  // margin beyond the radius, not by length / 2), unless that is no smaller than (c)'s radius,
  // when (c) is used. One contact per object (its nearest), by increasing id.
  CollisionCheck SweptCollide(const VehicleShape& shape, const Eigen::Vector3d& p0_I,
                              const Eigen::Vector3d& p1_I, const Eigen::Quaterniond& q1_IB,
                              double path_deviation, double rotation_bound) const;

  // The shape's own clearance at a pose [m]: the distance from its surface to the nearest
  // obstacle within `radius` (> 0) of it (for a capsule, segment distance minus radius), exact;
  // negative (minus the core's distance to the surface, minus the radius) when the centre is
  // inside (see the top of this file); +inf when nothing is within radius. *object_id (if not
  // null) gets the nearest object, -1 for none. Throws like Collide, and for radius <= 0.
  double ShapeClearance(const VehicleShape& shape, const Eigen::Vector3d& p_I,
                        const Eigen::Quaterniond& q_IB, double radius, int* object_id = nullptr) const;

  // Per object (by id), computed at load.
  const std::vector<ObjectTopology>& Topology() const;

  int ObjectCount() const;
  std::size_t TriangleCount() const;  // non-degenerate triangles in the BVHs

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hoverguard
