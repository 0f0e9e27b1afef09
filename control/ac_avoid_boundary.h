#pragma once
// ArduPilot's proximity boundary (AP_Proximity/AP_Proximity_Boundary_3D.cpp) as simple avoidance
// (control/ac_avoid_law.h) reads it: 8 sectors of 45 deg (centred on 0, 45, ... deg of body yaw,
// 0 ahead, 90 right) x 5 layers of 30 deg (centred on -60, -30, 0, 30, 60 deg of pitch, up > 0).
// Each face keeps the distance of the nearest return that fell in it and a first-order low-pass
// of it (cutoff PRX_FILT, 0.25 Hz); a face not updated for 1 s is cleared.
// The boundary points lie on the sector edges (k 45 + 22.5 deg) at the layer's centre pitch, at
// the smaller filtered distance of the two faces beside them (100 m when neither has data); the
// 40 obstacles are the nearest points of the segments edge k -> edge k+1 of each layer.
//
// Frame: body axes of a level vehicle (x ahead, y right, z UP, as AP_Math's offset_bearing),
// centimetres (as get_obstacle returns them). Our returns are world-axis NED points relative to the
// sensor; PushScan rotates them by the vehicle's yaw only (roll and pitch are ignored: the boundary
// of a level vehicle).
//
// How a scan reaches the faces follows AP_Proximity_Temp_Boundary (the path of 3D sources such as
// MAVLink OBSTACLE_DISTANCE_3D): the nearest return per face over the scan, then
// set_face_attributes for each face that got one, in layer-major order; faces without a return in
// this scan are left as they are (and expire after 1 s through check_face_timeout).

#include <array>
#include <limits>
#include <vector>

#include <Eigen/Core>

namespace hoverguard::ac_avoid {

constexpr int kSectors = 8;             // PROXIMITY_NUM_SECTORS
constexpr int kLayers = 5;              // PROXIMITY_NUM_LAYERS
constexpr int kObstacles = kSectors * kLayers;
constexpr double kSectorWidthDeg = 45.0;       // PROXIMITY_SECTOR_WIDTH_DEG
constexpr double kPitchWidthDeg = 30.0;        // PROXIMITY_PITCH_WIDTH_DEG
constexpr double kBoundaryDistMin = 0.6;       // [m] PROXIMITY_BOUNDARY_DIST_MIN
constexpr double kBoundaryDistDefault = 100.0; // [m] PROXIMITY_BOUNDARY_DIST_DEFAULT
constexpr double kFilterResetTime = 1.0;       // [s] PROXIMITY_FILT_RESET_TIME
constexpr double kFaceResetTime = 1.0;         // [s] PROXIMITY_FACE_RESET_MS
constexpr double kTimeoutCheckPeriod = 0.75;   // [s] PROXIMITY_BOUNDARY_3D_TIMEOUT_MS

struct ProximityFace {
  bool valid = false;
  double distance = 0.0;  // [m] the raw distance of the last update
  double filtered = 0.0;  // [m] its low-pass
  double last_update = -std::numeric_limits<double>::infinity();  // [s]
};

struct FaceIndex {
  int layer = 0;
  int sector = 0;
};

struct ProximityBoundary {
  std::array<std::array<ProximityFace, kSectors>, kLayers> faces;
  // Edge k of a layer lies between sectors k and k+1 (yaw k 45 + 22.5 deg). [cm], body frame.
  std::array<std::array<Eigen::Vector3d, kSectors>, kLayers> points_cm;
  double last_timeout_check = -std::numeric_limits<double>::infinity();  // [s]
};

// The unit (100 cm) vector along edge k of a layer (init(): offset_bearing(k 45 + 22.5, pitch, 100)).
Eigen::Vector3d EdgeVectorCm(int layer, int sector);

// init(): no face valid, every boundary point 100 m out.
ProximityBoundary InitialBoundary();

// get_face(pitch, yaw) [deg]: sector = wrap_360(yaw + 22.5) / 45, layer = (clamp(pitch, -75,
// 74.9) + 75) / 30, both truncated.
FaceIndex FaceOf(double pitch_deg, double yaw_deg);

// set_face_attributes(face, distance) at time `now`: marks the face valid, filters its distance
// (set_filtered_distance: first-order low-pass, alpha = dt / (dt + 1 / (2 pi cutoff)), reset to
// the sample when the last update is >= 1 s old) and updates the boundary points around it.
void SetFace(ProximityBoundary& boundary, const FaceIndex& face, double distance, double now,
             double cutoff_hz);

// update_boundary(face): the edge on either side of the face at the smaller filtered distance of
// its two faces (100 m if neither has data; the clockwise edge floored at 0.6 m), and where the
// neighbour beyond has no data, that neighbour's far edge copies it (the "cup").
void UpdateBoundary(ProximityBoundary& boundary, const FaceIndex& face);

// check_face_timeout at time `now` (throttled to every 0.75 s): faces not updated for > 1 s are
// cleared and their boundary updated.
void CheckFaceTimeout(ProximityBoundary& boundary, double now);

// One scan (world-axis NED points relative to the sensor) at vehicle yaw `yaw` [rad], time `now`:
// the nearest return per face, then SetFace for each face that got one, in layer-major order.
// Non-finite or zero-length points are ignored (the drivers' sanity check).
void PushScan(ProximityBoundary& boundary, const std::vector<Eigen::Vector3f>& points_L, double yaw,
              double now, double cutoff_hz);

// get_obstacle(i): obstacle i = (layer i / 8, sector i % 8) is the point nearest the vehicle on the
// segment from edge (sector + 1) to edge sector, valid when face sector, sector + 1 or sector + 2 of
// its layer has data (convert_obstacle_num_to_face). [cm], body frame.
bool Obstacle(const ProximityBoundary& boundary, int index, Eigen::Vector3d* r_cm);

// AP_Math Vector3::point_on_line_closest_to_other_point(w1, w2, p): the point of segment w1-w2
// nearest p (zero for a degenerate segment, as the source).
Eigen::Vector3d ClosestPointOnSegment(const Eigen::Vector3d& w1, const Eigen::Vector3d& w2,
                                      const Eigen::Vector3d& p);

}  // namespace hoverguard::ac_avoid
