#include "sensing/plane_tracker.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "control/parameter_checks.h"

namespace hoverguard {

namespace {

double AngleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// True when the segment from p to q passes through the support box of a measurement (other
// than `self`) nearer than q: q's surface is hidden, wholly or in part, behind that obstacle.
bool Shadowed(const Eigen::Vector3d& p, const Eigen::Vector3d& q,
              const std::vector<ExtractedPlane>& measurements, int self) {
  constexpr double kMargin = 0.1;   // [m] around the occluder's support
  constexpr double kBehind = 0.3;   // [m] the occluder must be this much nearer
  const Eigen::Vector3d d = q - p;
  const double len = d.norm();
  if (len <= kBehind) return false;
  const Eigen::Vector3d end = p + d * ((len - kBehind) / len);
  for (int j = 0; j < static_cast<int>(measurements.size()); ++j) {
    if (j == self) continue;
    const ExtractedPlane& m = measurements[j];
    if (m.kind != SurfaceKind::kCurved) continue;  // a wall behind the vehicle's target is the target's background
    if (m.support.SegmentHits(p, end, kMargin)) return true;
  }
  return false;
}

// Updates a curved track may coast while its closest point is hidden behind a nearer obstacle
// (the tangent plane at a partly hidden closest point tilts toward the occluder's edge).
constexpr int kMaxOccludedUpdates = 20;

struct Pair {
  double cost;
  int track;
  int measurement;
};

}  // namespace

void PlaneTrackerParams::Validate(const std::string& path) const {
  RequireInRange(path + ".gate_angle_deg", gate_angle_deg, 1e-9, 180.0);
  RequirePositive(path + ".gate_offset", gate_offset);
  RequirePositive(path + ".gate_distance", gate_distance);
  RequireInRange(path + ".normal_smoothing", normal_smoothing, 0.0, 0.999);
  if (max_missed_updates < 0) {
    throw std::invalid_argument(path + ".max_missed_updates = " + std::to_string(max_missed_updates) +
                                ": must be >= 0");
  }
}

PlaneTracker::PlaneTracker(const PlaneTrackerParams& params) : params_(params) { params_.Validate(); }

PlaneTrackerOutput PlaneTracker::Update(const PlaneTrackerState& state,
                                        const std::vector<ExtractedPlane>& measurements,
                                        const Eigen::Vector3d& p_I) const {
  const double gate_angle = params_.gate_angle_deg * M_PI / 180.0;
  const int T = static_cast<int>(state.tracks.size());
  const int M = static_cast<int>(measurements.size());

  std::vector<Pair> pairs;
  for (int t = 0; t < T; ++t) {
    const PlaneTrack& track = state.tracks[t];
    for (int m = 0; m < M; ++m) {
      const ExtractedPlane& meas = measurements[m];
      const double angle = AngleBetween(track.plane.n_I, meas.plane.n_I);
      if (angle > gate_angle) continue;
      const double offset = std::abs(track.plane.Distance(meas.contact_I));
      if (offset > params_.gate_offset) continue;
      const double distance = track.support.Distance(meas.contact_I);
      if (distance > params_.gate_distance) continue;
      pairs.push_back({angle / gate_angle + offset / params_.gate_offset +
                           distance / params_.gate_distance,
                       t, m});
    }
  }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) {
    return a.cost != b.cost ? a.cost < b.cost : (a.track != b.track ? a.track < b.track : a.measurement < b.measurement);
  });
  std::vector<int> track_to(T, -1), meas_to(M, -1);
  for (const Pair& pair : pairs) {
    if (track_to[pair.track] >= 0 || meas_to[pair.measurement] >= 0) continue;
    track_to[pair.track] = pair.measurement;
    meas_to[pair.measurement] = pair.track;
  }

  PlaneTrackerOutput out;
  out.state.next_id = state.next_id;
  const double w = params_.normal_smoothing;
  for (int t = 0; t < T; ++t) {
    PlaneTrack track = state.tracks[t];
    const int m = track_to[t];
    const bool occluded_curved =
        track.kind == SurfaceKind::kCurved && track.occluded < kMaxOccludedUpdates &&
        Shadowed(p_I, m >= 0 ? measurements[m].contact_I : track.contact_I, measurements, m);
    if (occluded_curved) {
      // Hidden (partly or wholly) behind a nearer obstacle: keep the last plane, not missed.
      ++track.occluded;
      ++out.coasting;
    } else if (m >= 0) {
      const ExtractedPlane& meas = measurements[m];
      track.occluded = 0;
      Eigen::Vector3d n = meas.plane.n_I;
      if (w > 0.0) n = ((1.0 - w) * n + w * track.plane.n_I).normalized();
      track.plane.n_I = n;
      track.plane.c = p_I.dot(n) - meas.distance;  // keeps the measured d at p_I
      track.kind = meas.kind;  // a thick trunk far away may read planar, then curved
      track.contact_I = meas.contact_I;
      track.support = meas.support;
      ++track.hits;
      track.missed = 0;
      ++out.matched;
    } else if (++track.missed > params_.max_missed_updates) {
      out.lost_ids.push_back(track.plane.id);
      continue;
    } else {
      ++out.coasting;
    }
    out.state.tracks.push_back(track);
  }
  for (int m = 0; m < M; ++m) {
    if (meas_to[m] >= 0) continue;
    const ExtractedPlane& meas = measurements[m];
    PlaneTrack track;
    track.plane = meas.plane;
    track.plane.id = out.state.next_id++;
    track.kind = meas.kind;
    track.contact_I = meas.contact_I;
    track.support = meas.support;
    track.hits = 1;
    out.new_ids.push_back(track.plane.id);
    out.state.tracks.push_back(track);
  }
  std::sort(out.state.tracks.begin(), out.state.tracks.end(),
            [](const PlaneTrack& a, const PlaneTrack& b) { return a.plane.id < b.plane.id; });
  for (const PlaneTrack& track : out.state.tracks) out.planes.push_back(track.plane);
  return out;
}

}  // namespace hoverguard
