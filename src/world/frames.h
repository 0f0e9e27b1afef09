#pragma once
// Axis conventions of mesh files, and poses written as position + roll/pitch/yaw.
// hoverguard's world frame I is NED: x north, y east, z down (world_model.h).

#include <optional>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace hoverguard {

// The axes a mesh file's coordinates are written in. R_IF(frame) maps them into NED:
//   ned:  x north, y east, z down              R_IF = I
//   enu:  x east, y north, z up                (x, y, z)_I = ( y_F,  x_F, -z_F)
//   flu:  x forward (north), y left, z up      (x, y, z)_I = ( x_F, -y_F, -z_F)   (ROS, most CAD/STL)
//   y_up: x right, y up, z toward the viewer   (x, y, z)_I = (-z_F,  x_F, -y_F)   (OBJ, glTF)
//         i.e. the viewer of the model's front view stands south of it and looks north.
// Each is a proper rotation (det = +1), so triangle orientation is kept.
enum class MeshFrame { kNed, kEnu, kFlu, kYUp };

const char* MeshFrameName(MeshFrame frame);  // "ned", "enu", "flu", "y_up"
std::optional<MeshFrame> ParseMeshFrame(const std::string& name);  // nullopt if unknown
Eigen::Matrix3d R_IF(MeshFrame frame);

// Aerospace ZYX Euler angles: R_IO = Rz(yaw) Ry(pitch) Rx(roll), angles in radians.
Eigen::Matrix3d RotationFromRollPitchYaw(const Eigen::Vector3d& rpy);
// The pose of O in I from its origin p_I [m] and roll, pitch, yaw in degrees (as in world files).
Eigen::Isometry3d PoseFromPositionRpyDegrees(const Eigen::Vector3d& p_I,
                                             const Eigen::Vector3d& rpy_deg);

}  // namespace hoverguard
