#pragma once
// Lidar scans to files for point-cloud viewers (CloudCompare, pcl_viewer, MeshLab), written by
// PCL's own writers. PCL is confined to scan_export.cc: this header includes none of it.

#include <cstddef>
#include <string>

#include "sensing/lidar.h"

namespace hoverguard {

enum class ScanFileFormat { kPcd, kPly };
enum class ScanFrame { kWorld, kSensor };

struct ScanExportOptions {
  ScanFileFormat format = ScanFileFormat::kPcd;
  ScanFrame frame = ScanFrame::kWorld;  // points_I, or points_S
  // PCD: savePCDFileBinary or ASCII (8 digits); PLY: binary or ASCII (PCL prints 6 significant
  // digits: 5e-5 m at 10 m). Binary files hold the floats exactly.
  bool binary = true;
  // Throws std::invalid_argument for a format or frame outside the enums ("export.format = 7: ...").
  void Validate(const std::string& path = "export") const;
};

// Writes the scan's returns (kHit, kSpurious; in ray order) as PCL PointXYZL points: x y z in
// metres and label = WorldObject::id (0xFFFFFFFF for spurious returns). The PCD viewpoint is the
// sensor pose (world frame) or identity (sensor frame). Returns the number of points written;
// throws std::runtime_error naming the path if PCL cannot write it. A scan without returns gives
// a PCD file with a header and no points; PCL's PLY writer refuses it (std::runtime_error).
std::size_t WriteScanFile(const LidarScan& scan, const std::string& path,
                          const ScanExportOptions& options = {});

}  // namespace hoverguard
