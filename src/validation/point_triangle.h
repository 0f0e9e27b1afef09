#pragma once
// The exact closest point of a triangle to a point, and which feature of the triangle (its
// interior, an edge, a vertex) it lies on; the closest points of a segment and a triangle. The
// leaf tests of the ground truth's BVH queries (ground_truth.h): a sphere is a point and its
// radius, a capsule (and a step's swept sphere) a segment and its radius.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace hoverguard {

// Where on triangle (a, b, c) the closest point lies. Edge k joins vertex k and vertex k+1 mod 3.
enum class TriangleFeature { kFace, kEdge01, kEdge12, kEdge20, kVertex0, kVertex1, kVertex2 };

struct TriangleClosestPoint {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();        // closest point of the triangle [m]
  Eigen::Vector3d barycentric = Eigen::Vector3d::Zero();  // its weights of a, b, c (sum 1)
  double squared_distance = 0.0;                           // |p - point|^2 [m^2]
  TriangleFeature feature = TriangleFeature::kFace;
};

// Voronoi-region walk of Ericson, "Real-Time Collision Detection" 5.1.5: exact up to rounding.
// Precondition: (a, b, c) is not degenerate (non-zero area); the ground truth drops those.
TriangleClosestPoint ClosestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                            const Eigen::Vector3d& b, const Eigen::Vector3d& c);

// The closest points of segment [s0, s1] and triangle (a, b, c), exact up to rounding: zero
// distance where the segment crosses the triangle, else the nearest of the two endpoints to the
// triangle (ClosestPointOnTriangle) and the three edges to the segment (Ericson 5.1.9). Computed
// relative to a, so that the result keeps its precision far from the origin (1e7 m).
// Same precondition as ClosestPointOnTriangle; s0 = s1 is allowed (a point).
struct SegmentTriangleClosestPoints {
  Eigen::Vector3d on_segment = Eigen::Vector3d::Zero();   // [m]
  Eigen::Vector3d on_triangle = Eigen::Vector3d::Zero();  // [m]
  double segment_parameter = 0.0;  // on_segment = s0 + segment_parameter (s1 - s0), in [0, 1]
  double squared_distance = 0.0;   // |on_segment - on_triangle|^2 [m^2]
};
SegmentTriangleClosestPoints ClosestPointsSegmentTriangle(const Eigen::Vector3d& s0,
                                                          const Eigen::Vector3d& s1,
                                                          const Eigen::Vector3d& a,
                                                          const Eigen::Vector3d& b,
                                                          const Eigen::Vector3d& c);

}  // namespace hoverguard
