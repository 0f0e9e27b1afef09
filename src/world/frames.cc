#include "src/world/frames.h"

#include <cmath>

namespace hoverguard {

const char* MeshFrameName(MeshFrame frame) {
  switch (frame) {
    case MeshFrame::kNed: return "ned";
    case MeshFrame::kEnu: return "enu";
    case MeshFrame::kFlu: return "flu";
    case MeshFrame::kYUp: return "y_up";
  }
  return "unknown";
}

std::optional<MeshFrame> ParseMeshFrame(const std::string& name) {
  for (MeshFrame frame : {MeshFrame::kNed, MeshFrame::kEnu, MeshFrame::kFlu, MeshFrame::kYUp}) {
    if (name == MeshFrameName(frame)) return frame;
  }
  return std::nullopt;
}

Eigen::Matrix3d R_IF(MeshFrame frame) {
  Eigen::Matrix3d R;
  switch (frame) {
    case MeshFrame::kNed: R.setIdentity(); break;
    case MeshFrame::kEnu: R << 0, 1, 0, 1, 0, 0, 0, 0, -1; break;
    case MeshFrame::kFlu: R << 1, 0, 0, 0, -1, 0, 0, 0, -1; break;
    case MeshFrame::kYUp: R << 0, 0, -1, 1, 0, 0, 0, -1, 0; break;
  }
  return R;
}

Eigen::Matrix3d RotationFromRollPitchYaw(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Isometry3d PoseFromPositionRpyDegrees(const Eigen::Vector3d& p_I,
                                             const Eigen::Vector3d& rpy_deg) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = RotationFromRollPitchYaw(rpy_deg * (M_PI / 180.0));
  pose.translation() = p_I;
  return pose;
}

}  // namespace hoverguard
