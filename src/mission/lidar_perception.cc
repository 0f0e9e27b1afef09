#include "src/mission/lidar_perception.h"

#include <chrono>
#include <cmath>

namespace hoverguard {
namespace {

using Clock = std::chrono::steady_clock;
double Ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

// An extracted plane from the local frame (origin o_I) back to the world, in double:
// <p_L, n> - c_L = <p_I - o_I, n> - c_L, so c_I = c_L + <n, o_I>; points move by o_I.
void ToWorld(const Eigen::Vector3d& o_I, ExtractedPlane* plane) {
  plane->plane.c += plane->plane.n_I.dot(o_I);
  plane->contact_I += o_I;
  plane->support.centre_I += o_I;  // its axes and half extents do not move
}

}  // namespace

Eigen::Vector3d LidarPerception::LocalOrigin(const Eigen::Vector3d& p_I) {
  return (p_I / kLocalLattice).array().round() * kLocalLattice;
}

LidarPerception::LidarPerception(const EmbreeScene& scene, const PerceptionConfig& config,
                                 double d_star, std::uint64_t noise_seed)
    : scene_(scene),
      lidar_(config.lidar),
      map_(config.map),
      extractor_(config.PlanesFor(d_star)),
      tracker_(config.tracker),
      rng_(noise_seed) {}

LidarPerception::LidarPerception(const LidarPerception& other)
    : scene_(other.scene_),
      lidar_(other.lidar_),
      map_(other.map_),
      extractor_(other.extractor_.params()),
      tracker_(other.tracker_),
      tracker_state_(other.tracker_state_),
      rng_(other.rng_),
      scan_(other.scan_),
      map_stats_(other.map_stats_),
      map_rejected_total_(other.map_rejected_total_),
      local_origin_I_(other.local_origin_I_) {}

PerceptionUpdate LidarPerception::Update(double t, const Eigen::Vector3d& p_IB,
                                         const Eigen::Quaterniond& q_IB, const ScanEdit& edit) {
  PerceptionUpdate update;
  update.time = t;
  const Clock::time_point t0 = Clock::now();
  lidar_.Scan(scene_, p_IB, q_IB, t, rng_, &scan_);
  if (edit) edit(scan_, lidar_);
  const Clock::time_point t1 = Clock::now();
  // The rays that returned nothing within the lidar's range are free space up to it.
  map_stats_ = map_.InsertScan(scan_, lidar_.directions_S(), lidar_.config().max_range);
  map_rejected_total_ += map_stats_.rejected();
  const Clock::time_point t2 = Clock::now();
  // The extractor sees only local coordinates (double subtraction first); its planes come back
  // to the world in double, where the tracker keeps its state (so a moving local origin does
  // not disturb the tracks or their ids).
  local_origin_I_ = LocalOrigin(p_IB);
  PlaneExtractionResult extraction = extractor_.Extract(
      map_.OccupiedVoxels(p_IB, extractor_.CropRadius(), local_origin_I_), p_IB - local_origin_I_);
  for (ExtractedPlane& plane : extraction.planes) ToWorld(local_origin_I_, &plane);
  PlaneTrackerOutput tracked = tracker_.Update(tracker_state_, extraction.planes, p_IB);
  tracker_state_ = std::move(tracked.state);
  const Clock::time_point t3 = Clock::now();

  update.planes = std::move(tracked.planes);
  update.contacts_I.reserve(update.planes.size());
  for (const Plane& plane : update.planes) {
    Eigen::Vector3d contact = p_IB - plane.Distance(p_IB) * plane.n_I;  // foot on the plane
    for (const PlaneTrack& track : tracker_state_.tracks) {
      if (track.plane.id == plane.id) contact = track.contact_I;
    }
    update.contacts_I.push_back(contact);
  }
  update.return_count = scan_.return_count;
  update.map_rejected = map_stats_.rejected();
  update.lidar_ms = Ms(t0, t1);
  update.map_ms = Ms(t1, t2);
  update.planes_ms = Ms(t2, t3);
  return update;
}

}  // namespace hoverguard
