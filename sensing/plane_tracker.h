#pragma once
// Stable identities for the extracted planes, so that each plane's sigma filter (eq. (15))
// keeps its state across updates. Stateless compute, explicit state (docs/ARCHITECTURE.md):
//   PlaneTrackerOutput out = tracker.Update(state, extraction.planes, p_I);  state = out.state;
//
// Association, per update: every (track, measurement) pair within all three gates
//   - angle between the normals            <= gate_angle_deg
//   - offset of the measured contact from the track's plane |<q, n_track> - c_track| <= gate_offset
//   - distance from the measured contact to the track's support box (the box of the points last
//     fitted, in the plane's own frame: a wall's foot slides along the wall, inside it)
//     <= gate_distance
// is scored by the sum of the three ratios to their gates; pairs are taken best first (greedy),
// each track and measurement once. Kinds need not agree (a thick trunk far away may read
// planar in one scan and curved in the next). A matched track
// takes the measured plane, its normal optionally smoothed (normal_smoothing), its offset set
// so that the distance at p_I is the measured one. Unmatched measurements start new tracks
// with new ids (never reused). A track unmatched for more than max_missed_updates consecutive
// updates is reported once in lost_ids and dropped; until then it coasts: it stays in `planes`
// with its last plane (its d still follows the vehicle's motion), so one missed scan does not
// reset a sigma filter. A curved track whose closest point (its measured contact, or its last
// contact when unmatched) lies behind the support box of a nearer curved measurement is occluded:
// the tangent plane at a partly hidden closest point tilts toward the occluder's edge, so the
// track keeps its last plane and is not counted as missed (for up to 20 consecutive updates).

#include <string>
#include <vector>

#include <Eigen/Core>

#include "control/plane.h"
#include "sensing/plane_extraction.h"

namespace hoverguard {

struct PlaneTrackerParams {
  double gate_angle_deg = 30.0;  // [deg] in (0, 180]
  double gate_offset = 0.4;      // [m] > 0
  double gate_distance = 1.5;    // [m] > 0: contact to the track's support box
  // Weight of the previous normal in the update, in [0, 1): 0 takes the measurement as it is.
  // The measured normals already move smoothly with the geometry (0.2-0.5 deg jitter), and
  // smoothing lags a trunk's tangent plane behind the vehicle, so the default is 0.
  double normal_smoothing = 0.0;
  int max_missed_updates = 2;    // >= 0: coasting updates before a track is lost
  void Validate(const std::string& path = "plane_tracker") const;
};

struct PlaneTrack {
  Plane plane;                    // id = the track's id (>= 1)
  SurfaceKind kind = SurfaceKind::kPlanar;
  Eigen::Vector3d contact_I = Eigen::Vector3d::Zero();
  SupportBox support;             // of the points last fitted (plane_extraction.h)
  int hits = 0;    // updates matched
  int missed = 0;  // consecutive updates unmatched
  int occluded = 0;  // consecutive updates coasting behind a nearer obstacle (curved tracks)
};

struct PlaneTrackerState {
  std::vector<PlaneTrack> tracks;
  int next_id = 1;
};

struct PlaneTrackerOutput {
  PlaneTrackerState state;
  std::vector<Plane> planes;   // every live track (matched or coasting), by id
  std::vector<int> new_ids;    // tracks started by this update
  std::vector<int> lost_ids;   // tracks dropped by this update: let their sigma decay
  int matched = 0;
  int coasting = 0;
};

class PlaneTracker {
 public:
  explicit PlaneTracker(const PlaneTrackerParams& params);  // validates
  PlaneTrackerOutput Update(const PlaneTrackerState& state,
                            const std::vector<ExtractedPlane>& measurements,
                            const Eigen::Vector3d& p_I) const;
  const PlaneTrackerParams& params() const { return params_; }

 private:
  PlaneTrackerParams params_;
};

}  // namespace hoverguard
