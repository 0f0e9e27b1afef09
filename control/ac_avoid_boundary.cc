#include "control/ac_avoid_boundary.h"

#include <algorithm>
#include <cmath>

#include "control/ac_avoid_math.h"

namespace hoverguard::ac_avoid {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kPitchMiddleDeg[kLayers] = {-60.0, -30.0, 0.0, 30.0, 60.0};

int NextSector(int s) { return s >= kSectors - 1 ? 0 : s + 1; }  // clockwise
int PrevSector(int s) { return s <= 0 ? kSectors - 1 : s - 1; }  // counter-clockwise

double Wrap360(double deg) {
  double w = std::fmod(deg, 360.0);
  if (w < 0.0) w += 360.0;
  return w;
}

// AP_Math calc_lowpass_alpha_dt.
double LowPassAlpha(double dt, double cutoff_hz) {
  if (dt < 0.0 || cutoff_hz <= 0.0) return 1.0;
  if (dt == 0.0) return 0.0;
  const double rc = 1.0 / (2.0 * M_PI * cutoff_hz);
  return dt / (dt + rc);
}

}  // namespace

Eigen::Vector3d EdgeVectorCm(int layer, int sector) {
  const double bearing = (kSectorWidthDeg * sector + 0.5 * kSectorWidthDeg) * kDeg;
  const double pitch = kPitchMiddleDeg[layer] * kDeg;
  return 100.0 * Eigen::Vector3d(std::cos(pitch) * std::cos(bearing),
                                 std::cos(pitch) * std::sin(bearing), std::sin(pitch));
}

ProximityBoundary InitialBoundary() {
  ProximityBoundary b;
  for (int l = 0; l < kLayers; ++l) {
    for (int s = 0; s < kSectors; ++s) b.points_cm[l][s] = EdgeVectorCm(l, s) * kBoundaryDistDefault;
  }
  return b;
}

FaceIndex FaceOf(double pitch_deg, double yaw_deg) {
  FaceIndex f;
  f.sector = std::min(kSectors - 1,
                      static_cast<int>(Wrap360(yaw_deg + 0.5 * kSectorWidthDeg) / kSectorWidthDeg));
  const double pitch = std::clamp(pitch_deg, -75.0, 74.9);
  f.layer = static_cast<int>((pitch + 75.0) / kPitchWidthDeg);
  return f;
}

void UpdateBoundary(ProximityBoundary& b, const FaceIndex& face) {
  const int l = face.layer, s = face.sector;
  auto& faces = b.faces[l];
  // The smaller filtered distance of two adjacent faces, 100 m when neither has data.
  auto shortest = [&](int a, int c) {
    if (faces[a].valid && faces[c].valid) return std::min(faces[a].filtered, faces[c].filtered);
    if (faces[a].valid) return faces[a].filtered;
    if (faces[c].valid) return faces[c].filtered;
    return kBoundaryDistDefault;
  };
  // Clockwise edge (between s and s+1), floored at PROXIMITY_BOUNDARY_DIST_MIN.
  const int next = NextSector(s);
  double d = std::max(shortest(s, next), kBoundaryDistMin);
  b.points_cm[l][s] = EdgeVectorCm(l, s) * d;
  if (!faces[next].valid) b.points_cm[l][next] = EdgeVectorCm(l, next) * d;  // the cup
  // Counter-clockwise edge (between s-1 and s): the source does not floor this one.
  const int prev = PrevSector(s);
  d = shortest(prev, s);
  b.points_cm[l][prev] = EdgeVectorCm(l, prev) * d;
  const int prev_ccw = PrevSector(prev);
  if (!faces[prev_ccw].valid) b.points_cm[l][prev_ccw] = EdgeVectorCm(l, prev_ccw) * d;
}

void SetFace(ProximityBoundary& b, const FaceIndex& face, double distance, double now,
             double cutoff_hz) {
  ProximityFace& f = b.faces[face.layer][face.sector];
  f.distance = distance;
  f.valid = true;
  const double dt = now - f.last_update;
  if (dt < kFilterResetTime) {
    f.filtered += (distance - f.filtered) * LowPassAlpha(dt, cutoff_hz);
  } else {
    f.filtered = distance;  // the last sample is too old: restart the filter
  }
  f.last_update = now;
  UpdateBoundary(b, face);
}

void CheckFaceTimeout(ProximityBoundary& b, double now) {
  if (now - b.last_timeout_check < kTimeoutCheckPeriod) return;
  b.last_timeout_check = now;
  for (int l = 0; l < kLayers; ++l) {
    for (int s = 0; s < kSectors; ++s) {
      ProximityFace& f = b.faces[l][s];
      if (f.valid && now - f.last_update > kFaceResetTime) {
        f.valid = false;
        UpdateBoundary(b, {l, s});
      }
    }
  }
}

void PushScan(ProximityBoundary& b, const std::vector<Eigen::Vector3f>& points_L, double yaw,
              double now, double cutoff_hz) {
  const double c = std::cos(yaw), sn = std::sin(yaw);
  double nearest[kLayers][kSectors];
  for (auto& row : nearest) std::fill(std::begin(row), std::end(row), std::numeric_limits<double>::infinity());
  for (const Eigen::Vector3f& q : points_L) {
    // World NED -> level body (ahead, right, up).
    const double x = c * q.x() + sn * q.y(), y = -sn * q.x() + c * q.y(), z = -q.z();
    const double horizontal = std::hypot(x, y);
    const double distance = std::sqrt(horizontal * horizontal + z * z);
    if (!std::isfinite(distance) || distance <= 0.0) continue;
    const FaceIndex f = FaceOf(std::atan2(z, horizontal) / kDeg, std::atan2(y, x) / kDeg);
    nearest[f.layer][f.sector] = std::min(nearest[f.layer][f.sector], distance);
  }
  for (int l = 0; l < kLayers; ++l) {
    for (int s = 0; s < kSectors; ++s) {
      if (nearest[l][s] < std::numeric_limits<double>::infinity()) {
        SetFace(b, {l, s}, nearest[l][s], now, cutoff_hz);
      }
    }
  }
}

Eigen::Vector3d ClosestPointOnSegment(const Eigen::Vector3d& w1, const Eigen::Vector3d& w2,
                                      const Eigen::Vector3d& p) {
  const Eigen::Vector3d line = w2 - w1;
  const double length_sq = line.squaredNorm();
  if (IsZero(std::sqrt(length_sq))) return Eigen::Vector3d::Zero();
  const double t = std::clamp((p - w1).dot(line) / length_sq, 0.0, 1.0);
  return w1 + t * line;
}

bool Obstacle(const ProximityBoundary& b, int index, Eigen::Vector3d* r_cm) {
  const int l = index / kSectors, s = index % kSectors;
  const auto& faces = b.faces[l];
  if (!faces[s].valid && !faces[NextSector(s)].valid && !faces[NextSector(NextSector(s))].valid) {
    return false;  // no update_boundary touched this segment: stale
  }
  *r_cm = ClosestPointOnSegment(b.points_cm[l][NextSector(s)], b.points_cm[l][s],
                                Eigen::Vector3d::Zero());
  return true;
}

}  // namespace hoverguard::ac_avoid
