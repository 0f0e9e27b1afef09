// The only translation unit of hoverguard_sensing that includes PCL (it is slow to compile).
#include "sensing/scan_export.h"

#include <cstdint>
#include <exception>
#include <stdexcept>
#include <string>

#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace hoverguard {

void ScanExportOptions::Validate(const std::string& path) const {
  if (format != ScanFileFormat::kPcd && format != ScanFileFormat::kPly) {
    throw std::invalid_argument(path + ".format = " + std::to_string(static_cast<int>(format)) +
                                ": must be pcd or ply");
  }
  if (frame != ScanFrame::kWorld && frame != ScanFrame::kSensor && frame != ScanFrame::kLocal) {
    throw std::invalid_argument(path + ".frame = " + std::to_string(static_cast<int>(frame)) +
                                ": must be world, sensor or local");
  }
}

std::size_t WriteScanFile(const LidarScan& scan, const std::string& path,
                          const ScanExportOptions& options) {
  options.Validate();
  pcl::PointCloud<pcl::PointXYZL> cloud;
  cloud.reserve(scan.return_count);
  const bool world = options.frame == ScanFrame::kWorld;
  const auto& points = options.frame == ScanFrame::kSensor ? scan.points_S : scan.points_L;
  // A float rounds by at most 2^-10 m (< 1 mm) below 32768 m, by 2 mm or more beyond.
  constexpr double kMaxWorldCoordinate = 32768.0;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    if (!HasReturn(scan.status[i])) continue;
    pcl::PointXYZL p;
    if (world) {
      const Eigen::Vector3d p_I = scan.PointI(i);
      if (!(p_I.lpNorm<Eigen::Infinity>() < kMaxWorldCoordinate)) {
        throw std::invalid_argument(
            "cannot write scan to " + path + " in the world frame: point " + std::to_string(i) +
            " lies " + std::to_string(p_I.lpNorm<Eigen::Infinity>()) +
            " m from the origin, where a float rounds by more than 1 mm (limit 32768 m); "
            "use the local frame (points relative to the sensor)");
      }
      p.x = static_cast<float>(p_I.x());
      p.y = static_cast<float>(p_I.y());
      p.z = static_cast<float>(p_I.z());
    } else {
      p.x = points[i].x();
      p.y = points[i].y();
      p.z = points[i].z();
    }
    p.label = scan.status[i] == ReturnStatus::kSpurious
                  ? 0xFFFFFFFFu
                  : static_cast<std::uint32_t>(scan.object_id[i]);
    cloud.push_back(p);
  }
  cloud.width = static_cast<std::uint32_t>(cloud.size());
  cloud.height = 1;
  cloud.is_dense = true;
  if (world) {
    const Eigen::Vector3f p_IS = scan.T_IS.translation().cast<float>();
    cloud.sensor_origin_ = Eigen::Vector4f(p_IS.x(), p_IS.y(), p_IS.z(), 0.0f);
    cloud.sensor_orientation_ = Eigen::Quaternionf(scan.T_IS.linear().cast<float>());
  } else if (options.frame == ScanFrame::kLocal) {
    cloud.sensor_orientation_ = Eigen::Quaternionf(scan.T_IS.linear().cast<float>());
  }

  if (cloud.empty() && options.format == ScanFileFormat::kPly) {
    throw std::runtime_error("cannot write scan to " + path +
                             ": the scan has no returns and PCL's PLY writer refuses empty clouds");
  }
  int result = -1;
  try {
    if (options.format == ScanFileFormat::kPcd) {
      result = options.binary ? pcl::io::savePCDFileBinary(path, cloud)
                              : pcl::io::savePCDFileASCII(path, cloud);
    } else {
      pcl::PLYWriter writer;
      result = writer.write(path, cloud, options.binary, /*use_camera=*/false);
    }
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot write scan to " + path + ": " + e.what());
  }
  if (result < 0) throw std::runtime_error("cannot write scan to " + path);
  return cloud.size();
}

}  // namespace hoverguard
