#pragma once
// Planes from the ground truth instead of the sensors, so a failure can be blamed on perception
// or on control: an upper bound on what a perception can give, the true tangent plane of every
// surface within `range` of the vehicle, whatever the mesh is made of (one piece holding a whole
// building with its terrain, or a wall split into dozens of coplanar pieces).
//
// Built once from the WorldModel's triangles (all objects, degenerate triangles dropped):
//  - patches: locally planar sets of triangles, irrespective of connectivity and of objects.
//    Triangles are grouped within cubic cells of edge cell_size (by centroid); in a cell, each
//    triangle joins the first patch whose seed normal is within patch_angle_deg of its own (up to
//    sign: inverted parts join their surface) and whose seed plane holds its three vertices within
//    patch_offset, else seeds a new patch. So the coplanar pieces of a split wall form one patch,
//    the walls, floor and ceiling of a one-piece room one patch each, a round trunk one patch per
//    facet (or per few facets);
//  - a bounding-volume hierarchy over the triangles (for the queries below); triangles larger than
//    max(16 m, twice the range) (a ground plane's) are kept aside and tested one by one.
// Each Update(p):
//  1. every patch's nearest point q to p over its triangles (exact point-triangle test), kept
//     when |p - q| <= range;
//  2. q is kept only when it is a local minimum of the distance over the whole world's surface:
//     no triangle within `neighbourhood` of q is closer to p (by more than 1e-6 m). Tested when
//     q lies on an edge or a vertex of its triangle (in a face's interior it is a local minimum of
//     its own plane). This drops a trunk's other facets, whose nearest points lie on the edges of
//     the nearest one, and a box's side when its top is nearer;
//  3. with visible_only, q is kept only when the segment p -> q crosses no other triangle (a face
//     of one box buried inside an overlapping box is no surface a sensor sees);
//  4. plane n = (p - q)/|p - q|, c = <q, n>, so d = <p, n> - c = |p - q| is the true distance to
//     that patch; the contact is q. Planes within merge_angle_deg and merge_offset of each other
//     (GroupSurfaces, control/plane_merge.h: an outside corner's two faces meet at one point of
//     the edge) are given once, as the nearest;
//  5. ids: a plane keeps the id of the previous update's plane it continues (the previous plane
//     of the same patch, else of the same object within track_angle_deg and track_offset, else
//     any within merge_angle_deg and merge_offset), else takes a new id (never reused), so the
//     sigma filters stay continuous while the vehicle moves along a wall or round a trunk (whose
//     nearest facet, and so patch, changes).
// Planes closer than 1e-9 m (the vehicle on a surface: no direction) are not given.
// Cost (the bundled forest, 9,922 triangles, 2,504 patches): 2 ms to build, 9.5 us per update
// (the triangles near p are gathered 1 m beyond the range and reused while p stays within 1 m).

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "src/mission/perception_update.h"
#include "src/validation/point_triangle.h"
#include "src/world/world_model.h"

namespace hoverguard {

struct OracleParams {
  double patch_angle_deg = 10.0;  // [deg] in [0, 90): patch normals agree within this (up to sign)
  double patch_offset = 0.03;     // [m] >= 0: a patch's vertices lie within this of its seed plane
  double cell_size = 16.0;        // [m] > 0: patches are grouped within cells of this edge
  double neighbourhood = 0.1;     // [m] > 0: step 2's radius around q
  bool visible_only = true;       // step 3
  double merge_angle_deg = 1.0;   // [deg] in [0, 90]: step 4
  double merge_offset = 0.01;     // [m] >= 0: step 4
  double track_angle_deg = 30.0;  // [deg] in [0, 90]: step 5
  double track_offset = 0.5;      // [m] >= 0: step 5
  void Validate(const std::string& path) const;
};

class OraclePerception {
 public:
  // range [m] > 0. Throws std::invalid_argument for bad params (path "perception.oracle"), a
  // triangle index out of range or a non-finite vertex. The world may be destroyed afterwards.
  OraclePerception(const WorldModel& world, double range, const OracleParams& params = {});

  // Steps 1-5 at the vehicle's centre p_I. Not const: step 5 keeps the previous planes.
  PerceptionUpdate Update(double t, const Eigen::Vector3d& p_I);

  int PatchCount() const { return static_cast<int>(patch_object_.size()); }
  // The patch of triangle `triangle` of object `object` (-1 for a dropped degenerate triangle).
  int PatchOf(int object, int triangle) const;
  // The patch each plane of the last Update() came from (its nearest member's), one per plane.
  const std::vector<int>& last_patches() const { return last_patches_; }

 private:
  struct Triangle {
    Eigen::Vector3d a, b, c;
    Eigen::AlignedBox3d box;
    int patch = -1;
    int object = -1;
  };
  struct Node {
    Eigen::AlignedBox3d box;
    int left = -1, right = -1;  // children, or -1 for a leaf
    int begin = 0, end = 0;     // leaf: triangles order_[begin, end)
  };
  struct Previous {
    Plane plane;
    int patch = -1;
    int object = -1;
  };

  void BuildPatches();
  int BuildNode(int begin, int end);
  void Gather(const Eigen::Vector3d& p, double radius, std::vector<int>* out) const;
  // Whether triangle `tri` (closest point tp to p, at distance ft) has a point within
  // `neighbourhood` of q closer to p than fq = |p - q| (by more than the tolerance).
  bool Dominates(const Triangle& tri, const Eigen::Vector3d& tp, double ft, const Eigen::Vector3d& p,
                 const Eigen::Vector3d& q, double fq) const;

  double range_;
  OracleParams params_;
  std::vector<Triangle> triangles_;
  std::vector<std::vector<int>> triangle_of_;  // [object][mesh triangle] -> triangles_ index or -1
  std::vector<int> patch_object_;              // the object of each patch's seed
  std::vector<Node> nodes_;
  std::vector<int> order_;  // the hierarchy's triangles, leaves' ranges into it
  std::vector<int> large_;  // triangles too large for the hierarchy
  std::vector<Previous> previous_;
  std::vector<int> last_patches_;
  int next_id_ = 1;
  // Scratch of Update(), kept to avoid allocations: the triangles near p, their closest points,
  // each patch's nearest one among them (-1: none) and the patches touched.
  std::vector<int> near_;
  std::vector<TriangleClosestPoint> closest_;
  std::vector<double> distance_;  // |p - closest point|
  std::vector<int> run_begin_, run_end_;  // the run of near_ holding each one's object
  bool gathered_ = false;                 // near_ holds the triangles near gathered_at_
  Eigen::Vector3d gathered_at_ = Eigen::Vector3d::Zero();
  std::vector<int> best_slot_;
  std::vector<int> touched_;
};

}  // namespace hoverguard
