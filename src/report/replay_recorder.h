#pragma once
// What a run's replay page (replay_page.h) shows over time, recorded through the observer seam
// (src/loop/run_observer.h, docs/ARCHITECTURE.md): at every log tick the vehicle's state, the
// pilot's stick x_dot_xi, the law's reference x_dot_r, the judge's clearance (with its object, and
// the ground's and other objects' apart), thrust, tilt,
// |sum_i sigma_i n_i| and, for the hua law, sigma_i per tracked plane id; at every perception
// update the planes delivered (normal, offset, estimated contact point; a plane has no extent,
// control/plane.h) and the lidar returns, subsampled to at most `max_points_per_scan`.
// It only reads, so a run's verdict is the same with or without it.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "src/loop/run_observer.h"

namespace hoverguard {

struct ReplayFrame {  // one log tick
  double t = 0.0;                                   // [s]
  Eigen::Vector3d p_I = Eigen::Vector3d::Zero();    // [m] NED
  Eigen::Vector4d q_IB = Eigen::Vector4d(1, 0, 0, 0);  // attitude, (w, x, y, z)
  Eigen::Vector3d v_I = Eigen::Vector3d::Zero();    // [m/s]
  Eigen::Vector3d stick_I = Eigen::Vector3d::Zero();  // [m/s] the pilot's raw stick
  Eigen::Vector3d xdot_r_I = Eigen::Vector3d::Zero(); // [m/s] the law's reference
  double clearance = 0.0;   // [m] the judge's, NaN when it measured none
  int nearest_id = -1;      // the object it is measured to (-1: nothing within reach)
  double ground_clearance = 0.0;    // [m] the bounding sphere's to the ground sheets, and
  double obstacle_clearance = 0.0;  // to the nearest other object (NaN: none within reach):
                                    // the judge's, from the same query (LogClearance)
  double thrust = 0.0;      // [N] applied
  double tilt_deg = 0.0;    // [deg] angle between body z and NED z
  double sigma_sum = 0.0;   // [m/s] |the law's correction| (hua: |sum_i sigma_i n_i|)
  bool intervening = false; // the law changed the stick this tick
  std::vector<std::pair<int, double>> sigma;  // hua: (plane id, sigma_i [m/s]) of every tracked
                                              // plane with sigma_i > 0; empty for other laws
};

struct ReplayPlane {
  int id = 0;
  Eigen::Vector3d n_I = Eigen::Vector3d::UnitX();  // unit normal, toward the vehicle
  double c = 0.0;                                  // [m] d = <p, n> - c
  Eigen::Vector3d contact_I = Eigen::Vector3d::Zero();  // estimated nearest surface point
};

struct ReplayScan {  // one perception update
  double t = 0.0;                                    // [s] when it was taken
  Eigen::Vector3d origin_I = Eigen::Vector3d::Zero();  // [m] sensor position (body without a scan)
  std::vector<Eigen::Vector3f> points_L;  // [m] returns, world axes, from origin_I (subsampled)
  std::size_t returns_total = 0;          // returns of the scan before subsampling
  std::vector<ReplayPlane> planes;
};

struct ReplayRecording {
  std::vector<ReplayFrame> frames;
  std::vector<ReplayScan> scans;
};

class ReplayRecorder : public RunObserver {
 public:
  // max_points_per_scan >= 0: returns kept per scan, every k-th in ray order (k the smallest
  // whole step that keeps at most this many).
  explicit ReplayRecorder(ReplayRecording* out, std::size_t max_points_per_scan = 600)
      : out_(out), max_points_(max_points_per_scan) {}
  void OnPerception(const PerceptionEvent& event) override;
  void OnLog(const ControlTick& tick) override;

 private:
  ReplayRecording* out_;
  std::size_t max_points_;
  std::vector<Eigen::Vector3f> returns_;  // scratch
};

}  // namespace hoverguard
