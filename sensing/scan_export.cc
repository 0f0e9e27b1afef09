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
  if (frame != ScanFrame::kWorld && frame != ScanFrame::kSensor) {
    throw std::invalid_argument(path + ".frame = " + std::to_string(static_cast<int>(frame)) +
                                ": must be world or sensor");
  }
}

std::size_t WriteScanFile(const LidarScan& scan, const std::string& path,
                          const ScanExportOptions& options) {
  options.Validate();
  pcl::PointCloud<pcl::PointXYZL> cloud;
  cloud.reserve(scan.return_count);
  const bool world = options.frame == ScanFrame::kWorld;
  const auto& points = world ? scan.points_I : scan.points_S;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    if (!HasReturn(scan.status[i])) continue;
    pcl::PointXYZL p;
    p.x = points[i].x();
    p.y = points[i].y();
    p.z = points[i].z();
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
