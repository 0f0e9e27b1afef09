#pragma once
// Lidar scans to files for point-cloud viewers (CloudCompare, pcl_viewer, MeshLab), written by
// PCL's own writers. PCL is confined to scan_export.cc: this header includes none of it.

#include <cstddef>
#include <string>

#include "sensing/lidar.h"

namespace hoverguard {

enum class ScanFileFormat { kPcd, kPly };
// kWorld: world coordinates, as floats: refused (std::invalid_argument) when a point is 32768 m
// or more from the world's origin, where a float rounds by more than 1 mm (georeferenced worlds);
// kLocal: LidarScan::points_L (world axes, relative to the sensor position: exact anywhere);
// kSensor: points_S.
enum class ScanFrame { kWorld, kSensor, kLocal };

struct ScanExportOptions {
  ScanFileFormat format = ScanFileFormat::kPcd;
  ScanFrame frame = ScanFrame::kWorld;
  // PCD: savePCDFileBinary or ASCII (8 digits); PLY: binary or ASCII (PCL prints 6 significant
  // digits: 5e-5 m at 10 m). Binary files hold the floats exactly.
  bool binary = true;
  // Throws std::invalid_argument for a format or frame outside the enums ("export.format = 7: ...").
  void Validate(const std::string& path = "export") const;
};

// Writes the scan's returns (kHit, kSpurious; in ray order) as PCL PointXYZL points: x y z in
// metres and label = WorldObject::id (0xFFFFFFFF for spurious returns). The PCD viewpoint is the
// sensor pose (world frame), the sensor's orientation at the origin (local frame) or identity
// (sensor frame). Returns the number of points written;
// throws std::runtime_error naming the path if PCL cannot write it. A scan without returns gives
// a PCD file with a header and no points; PCL's PLY writer refuses it (std::runtime_error).
std::size_t WriteScanFile(const LidarScan& scan, const std::string& path,
                          const ScanExportOptions& options = {});

}  // namespace hoverguard
