#pragma once
// Per-obstacle planes for the avoidance law (Section III, eq. (10)): for every obstacle near the
// vehicle, a plane with unit normal n_I pointing away from the obstacle toward the vehicle and an
// offset c such that d = <p_I, n_I> - c is the distance from the vehicle to the obstacle's local
// surface (control/plane.h). Input: occupied voxel centres of the local map (or raw returns) in
// an NED frame (z down; any origin: all geometry is taken relative to p_I, so the result moves
// with a translation of the input), and the vehicle position p_I. No step uses a shape aligned
// with the frame's axes: supports are hulls and boxes in each plane's own frame. The one use of
// the z axis is step 8's band of elevations the points span (where the sensor has looked).
// PCL is confined to plane_extraction.cc.
//
// The algorithm, per update (all geometry relative to p_I):
//  1. Crop to the points within d_star + range_margin + fit_radius_max of the vehicle.
//  2. Obstacles: connected components of the occupied cells of a grid of edge cluster_cell
//     (26-neighbourhood, union-find). Points closer than cluster_cell always join, points farther
//     than 2 sqrt(3) cluster_cell never do. PCL's EuclideanClusterExtraction gives the same
//     partition on separated obstacles but costs ~30x more (measured in plane_benchmark.cc).
//  3. Contacts: one obstacle may need several planes (a room corner, or everything standing on
//     the ground, which connects into one component), so each cell whose nearest point is nearer
//     than the nearest point of every neighbouring cell of the same obstacle is a contact
//     candidate: a local minimum of the distance. So is a cell's nearest point q that no point
//     of the obstacle within cluster_cell of it undercuts, when the points of its fit ball
//     (step 4) not nearer than q form a planar patch (planar_rms_max, min_planar_extent,
//     min_planar_points) facing the vehicle within facing_angle_deg: a corridor's far wall seen
//     from near a side wall, whose cells touch the side wall's nearer ones at the corner (such a
//     candidate is fitted on those points only). Candidates are taken nearest first; one lying
//     within explain_offset of a plane already accepted for its obstacle (planar: anywhere;
//     curved: within explain_radius of its contact along its axis, within its fit radius across
//     it: the tangent plane at an eave's edge passes within explain_offset of the wall under it)
//     is that plane's, and is skipped.
//  4. Fit at each contact q0, with PCA (PCL computeMeanAndCovarianceMatrix + eigen33) of the
//     obstacle's points within fit_radius(range) of q0 — a radius neighbourhood, never k-NN
//     (docs/ARCHITECTURE.md: k-NN on lidar rings errs by ~15 deg):
//     - planar (RMS off the PCA plane <= planar_rms_max, 2-D spread sqrt(lambda1) >=
//       min_planar_extent, >= min_planar_points points): n = the PCA normal oriented toward
//       the vehicle, c = <centroid, n>. Walls, box faces, the ground. The patch is then grown:
//       refitted on every cropped point within explain_offset of its plane, within each of
//       grow_lateral_steps (3 m, 6 m), then any lateral distance of the ball's centroid
//       (stopping when the refit is not planar or turns by > merge_angle_deg), so a wall's or
//       the ground's normal comes from all of it, not from a few rings. Only points connected to
//       the patch through such points count (chains with links up to 2 max(merge_max_gap,
//       cluster_cell), in the plane): a plane extended past its surface cuts other surfaces
//       along strips (a wall's plane the ground along the wall's line, a roof slope's the
//       ground 12 m away), and with those strips its hull covered air (a garden wall's plane
//       kept 14 m long behind a vehicle, a roof's 0.4 m under one beside the house). A patch whose grown
//       support stays narrower than min_grown_extent (0.15 m; sqrt of the middle eigenvalue: a
//       thin trunk's front strip at range) is curved instead. Before that, a planar ball of >=
//       min_axis_points points is given to the edge fit (below, with the quadric's axis as the
//       edge): a shallow convex crease (faces 30 deg apart) stays within planar_rms_max and its
//       PCA plane blends the faces; when the ball splits into two faces, the vehicle lies in
//       front of both planes (normals within 90 deg) and the wedge's closest point is on the
//       crease line, the plane is the tangent plane there.
//     - otherwise (a cylinder, a box edge or vertex, a pole or a wire): the tangent plane at the
//       closest point. q = the mean of the "core" (the points within core_depth of the nearest
//       range), n = (p - q)/|p - q| with its component along the neighbourhood's axis removed
//       (the direction of least curvature of a quadric fitted in the PCA frame of a
//       neighbourhood of >= min_axis_points points, when it is less than axis_curvature_ratio x
//       the other: a trunk's generator, a box's edge; the normal at the closest point is
//       perpendicular to it), d = the core's mean depth along n minus core_bias,
//       c = <p, n> - d; where that contact (the foot on the axis) lies farther than 2 x the fit
//       radius from every point of the ball (past a surface's end: an eave's edge or a wall's top
//       seen from above, a ground ring whose "axis" is its tangent), or farther than 1 x the fit
//       radius when removing the axis turns n by >= 45 deg (a sphere's arbitrary "axis": the
//       room's lamp gave contacts 0.6-0.9 m off it, in the air; a ground ring's stay within
//       0.15 m of a point), the tangent plane at the core itself, n = -q/|q|; likewise when removing the axis would turn n by more than
//       axis_max_turn_deg and less than 45 deg, the axis is not the ball's direction of largest
//       spread (within axis_spread_angle_deg) and the ball has >= 4 min_planar_points points (a
//       window's corner: two rims and the pane in one ball, whose quadric's flattest direction
//       lay along the wall: 9-18 deg of normal error). The axis is refined from a ball axis_refine_scale (2) x as large when
//       that agrees within axis_refine_angle_deg (5 deg): a thin trunk's generator from few
//       rings errs by 2-4 deg.
//       A box's edge (edge_fit): when that larger ball's points, seen across the axis, split into
//       two runs (the split of least total-least-squares residual of two lines, then each point to
//       the nearer of the runs' PCA planes, twice) that are two flat faces (each RMS <=
//       planar_rms_max, the wider >= edge_min_face_width and the narrower (a jamb, a fascia) >=
//       edge_min_narrow_face_width wide across the edge, each with a curvature across it <=
//       edge_max_curvature, normals differing by edge_min_angle_deg to 180 deg minus that, each
//       behind the other's plane (convex)), the plane is instead the tangent plane at the closest
//       point of the wedge the two faces' planes bound: the face's plane when the vehicle's foot on
//       it lies behind the other face's plane, else n = (p - q)/|p - q|, d = |p - q| with q the
//       closest point of the edge line (the planes' intersection; the wedge contains the box, so it
//       is never farther than the box), provided that point lies within the fit radius of a point
//       of the faces (two faces' planes that meet in the air, metres from the data, are no edge:
//       such wedge points gave eave planes facing down from 1.7 m above the vehicle). Its normal comes from hundreds of points instead of the
//       core's mean (which, near the face boundary of the edge region, spreads along the face seen
//       head-on and tilts the normal by 3-4 deg) and the quadric's axis (which, from a few rings,
//       or slanted rings with a tilted sensor, tilts it vertically by several degrees). A trunk's
//       halves fail it: each is at most ~0.7 R wide and curved by 1/R (tests: no trunk is ever
//       taken for an edge).
//  5. Coplanar planar patches (of one obstacle, or of several, or pieces of a wall split by an
//     opening) are merged when their normals differ by <= merge_angle_deg, their offsets by
//     <= merge_offset and their supports' convex hulls (in the first one's plane) come within
//     merge_max_gap; the merged plane is refitted on the union of the supports. Curved planes are
//     never merged.
//  6. Curved planes whose contact lies on a planar plane (within explain_offset + tan(
//     explain_angle_deg) x lateral, normals within curved_on_planar_angle_deg = 30 deg) are
//     dropped: facing a window, the rim's sliver of rings is nearer than any candidate of the
//     wall proper and reads curved.
//  7. Planes with d > d_star + range_margin are dropped.
//  8. A planar plane's support is the convex hull of its points projected into its plane (in the
//     plane's own frame, whatever its orientation). When the vehicle's foot on the plane lies
//     within foot_tolerance of the hull, the plane is kept. Else:
//     - if the sensor looked at the foot and saw nothing there (a point behind the plane within
//       foot_view_cone_deg of the foot's direction: the rays went through; or no point there at
//       all while the foot's elevation lies within the band the points span: sky), the surface
//       ends: the plane becomes the tangent plane at the hull's closest point q,
//       n = (p - q)/|p - q|, d = |p - q|. The hull holds the patch, so the patch lies behind it
//       (projection onto a convex set), and q lies on the fitted plane, so it is never nearer than
//       the fitted plane. Round a corridor's corner the next leg's wall, extended, passes right
//       beside the vehicle (d -> 0.1 m, sigma -> hundreds of m/s, measured); its hull does not.
//       (An axis-aligned bounding box, used before, is mostly air on a slope: a vehicle flying
//       low over one came within 1 cm of its face, a normal of exactly +x, sigma 3851 m/s; the
//       tilted-ground test reproduced it: normals exactly along an axis, up to 4.2 m too near.)
//     - else, only with the unseen-foot extension on (unseen_extension_max_tilt_deg > 0; off
//       by default, which gives the tangent plane above here too), when the foot lies where the
//       sensor never looked (out of its elevations or behind a nearer point: the ground under a
//       low vehicle whose lidar sees +-15 deg) and the plane faces up within that tilt, the
//       surface is taken to go on: the fitted plane, or, on a patch at least
//       edge_min_face_width wide both ways, the tangent plane at the point closest to the vehicle of its quadric height over
//       the plane (a hillside or a dome seen only at the lowest beams curves away from the plane,
//       which, extended, would come nearer than the surface), when the quadric fits within
//       planar_rms_max, the foot lies within the patch's own radius of its centre, the normal
//       turns by <= 4 merge_angle_deg and the distance stays <= |p - q| (the surface reaches at
//       least to its nearest seen point).
//     Measured against the analytic truth in plane_extraction_test's scenes at every 15 deg of yaw
//     (figures in sensing/README.md): on planar ground (30-40 deg slopes) no plane is nearer than
//     the surface by more than the allowance max(0.1 m, 2 % d); on a hillside (R 30 m) or a dome
//     whose closest point is never seen, or a roof seen past its edge, the extended plane can be
//     up to ~2 m nearer (on the safe side: the data cannot say where an unseen surface ends).
//
// A box corner gives the tangent plane at its closest point: the face's plane when the vehicle
// faces a face (only that face is then visible), the plane through the edge (or vertex)
// perpendicular to the direction from it to the vehicle when the vehicle is in the edge (vertex)
// region (an edge from its two faces' planes, step 4; a vertex from the core). Why it is safe: for
// a convex obstacle K with closest point q to the vehicle p, every x in K satisfies <x - q, p - q>
// <= 0 (projection onto a convex set), so K lies behind the plane, d equals the true distance at p,
// and from any other position in front of the plane the plane's distance never exceeds the true
// clearance: between updates the law only errs on the safe side. It is also continuous in p (the
// plane rotates with the vehicle around the edge; the "nearest face" choice jumps by 90 deg at the
// diagonal, which resets a sigma filter), and the face plane, which extends beyond the box, never
// reports d -> 0 when the vehicle only flies past the box's side. A planar patch's plane is used
// even where the vehicle's foot falls outside the patch (a window opening: the wall stays one
// plane; flying through the window is refused, conservatively).

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "control/plane.h"

namespace hoverguard {

enum class ClusteringMethod {
  kVoxelGrid,     // connected components of occupied cells (the default: ~0.1 ms per update)
  kPclEuclidean,  // pcl::EuclideanClusterExtraction with tolerance cluster_cell (for comparison)
};

struct PlaneExtractionParams {
  double d_star = 10.0;       // [m] > 0: chi's threshold (eq. (13)); farther planes do nothing
  double range_margin = 1.0;  // [m] >= 0: planes are reported while d <= d_star + range_margin
  double foot_tolerance = 0.1;  // [m] >= 0: step 8: the foot may lie this far outside the
                                // support's convex hull in the plane
  double foot_view_cone_deg = 3.0;  // [deg] in (0, 45]: step 8: the cone around the direction of
                                    // the foot in which points say whether the sensor saw it
  // [deg] in [0, 90]: step 8: a plane whose foot the sensor never looked at is taken to go on
  // (the unseen-foot extension) only when this is > 0 and it faces up within this of the
  // vertical (the ground, terrain, a roof seen from above); otherwise, and by default (0), it
  // gives the tangent plane at its hull's closest point, so no plane is ever nearer than the
  // points it was fitted from. Extended, an eave's underside became a ceiling right over a
  // vehicle flying beside a house and pushed it into the ground, and a valley's side slopes,
  // extended under the vehicle, became false planes off the floor by 1-2 m
  // (tests/verdicts/); in a mission the map remembers the ground under the vehicle, so the
  // extension is needed only for single scans (the scene tests use 50).
  double unseen_extension_max_tilt_deg = 0.0;
  ClusteringMethod clustering = ClusteringMethod::kVoxelGrid;
  double cluster_cell = 0.4;  // [m] > 0: grid edge; bridges lidar ring gaps (0.35 m at 10 m for 2 deg)
  int min_cluster_points = 3;  // >= 1: smaller components are noise
  double facing_angle_deg = 10.0;  // [deg] in [0, 90]: a cell's nearest point that is no local
                                   // minimum among the cells is still a contact when nothing
                                   // within cluster_cell is nearer and the planar patch there
                                   // faces the vehicle within this (step 3; 0: off)
  // Fit neighbourhood radius around a contact at range r: clamp(fit_radius_min +
  // fit_radius_per_m * r, fit_radius_min, fit_radius_max); larger far away where rings are sparse.
  double fit_radius_min = 0.4;     // [m] > 0
  double fit_radius_per_m = 0.06;  // [m/m] >= 0
  double fit_radius_max = 1.0;     // [m] >= fit_radius_min
  int min_fit_points = 6;          // >= 3: fewer gives the tangent plane from the core alone
  double planar_rms_max = 0.062;   // [m] > 0: planarity test (voxel centres of a plane: 3-5 cm)
  double min_planar_extent = 0.12; // [m] > 0: sqrt of PCA's middle eigenvalue for a planar patch
  int min_planar_points = 15;      // >= 3: a smaller patch (a grazing sliver) tilts: tangent plane
  // Growth of a planar patch (step 4): refitted within each of these lateral distances [m] of
  // its ball's centroid in turn (each > 0, increasing), then on the whole plane.
  std::vector<double> grow_lateral_steps = {3.0, 6.0};
  double min_grown_extent = 0.15;  // [m] >= 0: a grown patch narrower than this (sqrt of PCA's
                                   // middle eigenvalue: a thin trunk's front strip) is curved
  double core_depth = 0.1;         // [m] > 0: the core is the points within this of the nearest range
  double core_radius = 0.0;        // [m] >= 0: ... and within this of the nearest point across
                                   // the axis (anywhere without one); 0: no such limit
  double contact_reach = 100.0;     // [m] > 0: a curved plane's contact (the foot on its axis)
                                   // farther than this from every point of its ball: no axis
  double axis_max_turn_deg = 6.0;  // [deg] in [0, 90]: removing the axis' component may turn the
                                   // core's normal by at most this; more: no axis, unless
  double axis_spread_angle_deg = 20.0;  // [deg] in [0, 90]: ... it lies within this of the
                                   // ball's direction of largest spread (a trunk's generator)
  double axis_curvature_ratio = 1.0;  // [-] in [0, 1]: a neighbourhood is cylinder-like (has an
                                      // axis) when its least curvature is below this x the other
  int min_axis_points = 10;           // >= 6: fewer points in the ball: no axis is estimated
  double axis_refine_scale = 2.0;     // [-] >= 1: the axis is re-estimated from a ball this x the
                                      // fit radius (1: never) ...
  double axis_refine_angle_deg = 5.0; // [deg] in [0, 90]: ... and used when within this of the first
  double core_bias = 0.0;          // [m]: subtracted from the core's mean depth (see the .cc)
  // A box's edge (step 4): a curved contact whose neighbourhood splits into two flat faces.
  bool edge_fit = true;               // false: the core's tangent plane only
  double edge_min_face_width = 0.5;   // [m] > 0: the wider face's extent across the edge (a
                                      // trunk's half is at most ~0.7 R wide)
  double edge_min_narrow_face_width = 0.15;  // [m] in (0, edge_min_face_width]: the narrower
                                      // face's (a window's jamb, an eave's fascia, 0.2-0.3 m)
  double edge_max_curvature = 0.5;    // [1/m] >= 0: each face's curvature across the edge (a
                                      // trunk's is 1/R; a box face's measures <= 0.3)
  double edge_min_angle_deg = 30.0;   // [deg] in [0, 90]: the faces' normals differ by at least
                                      // this and at most 180 deg minus this
  double explain_offset = 0.15;    // [m] >= 0: candidates this close to an accepted plane are its
  double explain_radius = 2.0;     // [m] >= 0: ... for a curved plane, within this of its contact
  double explain_angle_deg = 3.0;  // [deg] in [0, 45]: ... for a planar one, plus tan(this) x the
                                   // lateral distance from its contact (its normal's error)
  double merge_angle_deg = 8.0;    // [deg] in [0, 90]
  double merge_offset = 0.15;      // [m] >= 0
  double merge_max_gap = 2.0;      // [m] >= 0: a street between aligned facades is not a window
  double curved_on_planar_angle_deg = 30.0;  // [deg] in [0, 90]: a curved plane whose contact
                                   // lies on a planar one with a normal within this is dropped
  void Validate(const std::string& path = "plane_extraction") const;
};

enum class SurfaceKind {
  kPlanar,  // PCA plane of a planar patch (possibly merged from several)
  kCurved,  // tangent plane at the closest point of a curved or non-smooth surface
};
const char* SurfaceKindName(SurfaceKind kind);  // "planar", "curved"

// The box of a plane's fitted points in the plane's own frame: axes_I's columns are the normal and
// the principal directions of the points' spread in the plane; half the extents along them
// (all zero for a plane without points). The tracker gates and tests occlusion with it.
struct SupportBox {
  Eigen::Vector3d centre_I = Eigen::Vector3d::Zero();
  Eigen::Matrix3d axes_I = Eigen::Matrix3d::Identity();
  Eigen::Vector3d half = Eigen::Vector3d::Zero();  // [m] >= 0
  double Distance(const Eigen::Vector3d& x_I) const;  // [m] from x_I to the box (0 inside)
  // True when the segment from a_I to b_I passes within `margin` of the box.
  bool SegmentHits(const Eigen::Vector3d& a_I, const Eigen::Vector3d& b_I, double margin) const;
};

struct ExtractedPlane {
  Plane plane;                 // id = 0: ids are the tracker's (sensing/plane_tracker.h)
  SurfaceKind kind = SurfaceKind::kPlanar;
  Eigen::Vector3d contact_I = Eigen::Vector3d::Zero();  // estimated closest surface point
  double distance = 0.0;       // [m] plane.Distance(p_I) at the extraction
  SupportBox support;          // the fitted points' box in the plane's frame
  int support_points = 0;      // points in the fit (summed over merged patches)
  double rms = 0.0;            // [m] RMS distance of the support to the plane (planar only)
  int obstacle = -1;           // index of the obstacle (component) of its contact
  int patches = 1;             // planar patches merged into this plane
};

struct PlaneExtractionStats {
  std::size_t input_points = 0;
  std::size_t cropped_points = 0;
  std::size_t obstacles = 0;    // components with >= min_cluster_points
  std::size_t candidates = 0;   // local minima of the distance
  std::size_t fits = 0;         // candidates not explained by an accepted plane
  std::size_t planes = 0;       // reported
  double crop_ms = 0.0, cluster_ms = 0.0, fit_ms = 0.0, merge_ms = 0.0;  // wall time per stage
};

struct PlaneExtractionResult {
  std::vector<ExtractedPlane> planes;  // nearest first
  PlaneExtractionStats stats;
};

class PlaneExtractor {
 public:
  explicit PlaneExtractor(const PlaneExtractionParams& params);  // validates
  ~PlaneExtractor();
  PlaneExtractor(PlaneExtractor&&) noexcept;
  PlaneExtractor& operator=(PlaneExtractor&&) noexcept;

  // Points in the inertial frame (voxel centres from LocalMap::OccupiedVoxels, or raw returns)
  // and the vehicle position. Not thread-safe on one instance (it reuses scratch buffers).
  PlaneExtractionResult Extract(const std::vector<Eigen::Vector3d>& points_I,
                                const Eigen::Vector3d& p_I);
  PlaneExtractionResult Extract(const std::vector<Eigen::Vector3f>& points_I,
                                const Eigen::Vector3d& p_I);

  // Radius of every point considered: d_star + range_margin + fit_radius_max. Pass it to
  // LocalMap::OccupiedVoxels(p_I, CropRadius()).
  double CropRadius() const;
  const PlaneExtractionParams& params() const { return params_; }

 private:
  struct Impl;
  PlaneExtractionParams params_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hoverguard
