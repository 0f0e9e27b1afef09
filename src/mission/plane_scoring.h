#pragma once
// The perceived planes of a lidar mission scored against the ground truth, at every perception
// update (10 Hz, not on the control path).
//
// Every plane within d* of the vehicle is scored against the true surface along its contact
// direction: the ray from the vehicle p toward the plane's contact point (its estimated nearest
// surface point, PerceptionUpdate::contacts_I; along -n_i when there is none) meets the first
// surface of any obstacle at t; where the ray meets nothing within `ray_reach` (the sensing
// range), the nearest point of any obstacle stands for it; where it meets nothing, or a surface
// more than kPlaneContactTolerance beyond the contact (it passed the edge the contact lies on by
// the contact's voxel rounding: an eave's, a wall's top, and met the ground metres behind), the
// surface point nearest the contact, when within kPlaneContactTolerance of it, is where the
// plane's surface was met (d_true its distance from p). The plane the surface there should
// give is the true tangent plane of its patch (the oracle's, OraclePerception: exact for walls,
// trunks, corners, recesses, one-piece and split meshes alike) whose contact lies within
// kPlaneContactTolerance of the point met; errors are |d_i - d_true| and the angle between n_i
// and the true normal. Where no true plane is that near (a surface the oracle gives no plane
// for: hidden, or not a local minimum of the distance), d_true is the ray's t and the true
// normal the surface's at the point met. A plane whose contact point lies farther than
// kPlaneContactTolerance from every true surface is a false plane: it is scored like the
// others, and counted with its worst error. So a one-piece mesh (terrain, a building) is
// scored where each plane says it is, not at the object's single closest point, and no plane is
// dropped from the statistics. (Along -n_i instead of the contact direction, a trunk plane only
// 9 degrees off sends its ray past a 0.25 m lamp to the ceiling; against the object's closest
// point instead of the oracle's planes, exact planes of a one-piece house scored up to 60 deg.)

#include <cmath>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "src/mission/perception_update.h"
#include "src/validation/ground_truth.h"

namespace hoverguard {

inline constexpr double kPlaneContactTolerance = 0.5;  // [m] 5 map voxels of 0.1 m

// What a run reports (MissionResult::perception_errors). Percentiles are nearest-rank; a
// statistic with no sample is NaN (JSON null).
struct PerceptionErrors {
  long samples = 0;              // planes within d* scored, false planes included
  long scored_by_ray = 0;        // of them, against a surface the ray met
  long scored_by_true_plane = 0; // of them, against a true (oracle) plane near where it was met
  long scored_by_contact = 0;    // of them, at the surface nearest their contact (the ray missed
                                 // it: passed an edge by the contact's rounding)
  double angle_p95_deg = NAN;    // [deg]
  double angle_max_deg = NAN;
  double distance_p95_m = NAN;   // [m] |d_i - d_true|
  double distance_max_m = NAN;
  long false_planes = 0;
  double false_plane_max_error_m = NAN;  // [m] largest |d_i - d_true| of a false plane
};

struct SurfaceHit {
  double t = 0.0;                                      // [m] along the ray
  Eigen::Vector3d normal_I = Eigen::Vector3d::Zero();  // the surface's outward normal there
  int object_id = -1;
};

// The first surface of any obstacle along p + t u (u unit), t in [0, t_max], by sphere tracing
// over GroundTruth::Clearance (exact, in double, for triangle soups too): no surface is nearer
// to q = p + t u than the unsigned clearance c at q, so t += c never steps over one; the ray has
// met a surface when c < 1e-4 m. A ray that grazes a surface without meeting it shrinks its
// steps; after 64 steps it counts as a miss. Throws std::invalid_argument for a non-finite p, u.
std::optional<SurfaceHit> TraceRay(const GroundTruth& truth, const Eigen::Vector3d& p,
                                   const Eigen::Vector3d& u, double t_max);

// The scores of a run so far.
class PlaneScores {
 public:
  // Scores update.planes (with their contacts_I) seen from p: those with d_i <= d_star, against
  // truth_planes, the oracle's planes at p (OraclePerception::Update) within at least d_star + 1 m.
  void Add(const GroundTruth& truth, const PerceptionUpdate& truth_planes,
           const PerceptionUpdate& update, const Eigen::Vector3d& p, double d_star,
           double ray_reach);
  PerceptionErrors Errors() const;

 private:
  std::vector<double> angles_, distances_;
  long by_ray_ = 0, by_true_plane_ = 0, by_contact_ = 0, false_planes_ = 0;
  double false_max_ = NAN;
};

}  // namespace hoverguard
