#include "sensing/scan_export.h"

#include <cstdio>
#include <filesystem>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "src/world/primitives.h"
#include "tests/scratch_dir.h"

namespace hoverguard {
namespace {

// A noisy scan in a room with a post: returns from two objects, dropouts and spurious returns.
LidarScan TestScan() {
  WorldModel world;
  Eigen::Isometry3d room = Eigen::Isometry3d::Identity();
  room.translation() = Eigen::Vector3d(1, 2, -3);
  world.objects.push_back(MakeBox("room", room, {20, 14, 8}));
  world.objects.back().id = 0;
  Eigen::Isometry3d post = Eigen::Isometry3d::Identity();
  post.translation() = Eigen::Vector3d(5, 3, -3);
  world.objects.push_back(MakeCylinder("post", post, 0.3, 8.0));
  world.objects.back().id = 1;
  const EmbreeScene scene(world);
  LidarConfig config = Spinning16Lidar();
  config.noise.range_sigma = 0.02;
  config.noise.dropout_probability = 0.1;
  config.noise.spurious_probability = 0.01;
  std::mt19937_64 rng(1);
  return Lidar(config).Scan(scene, {2.3, 1.1, -2.2},
                            Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ())), 0.0,
                            rng);
}

// The returns as the file should hold them, in ray order.
void ExpectSameReturns(const LidarScan& scan, const pcl::PointCloud<pcl::PointXYZL>& cloud,
                       ScanFrame frame, float tol) {
  ASSERT_EQ(cloud.size(), scan.return_count);
  std::size_t k = 0;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    if (!HasReturn(scan.status[i])) continue;
    const Eigen::Vector3f p = frame == ScanFrame::kWorld    ? scan.PointI(i).cast<float>()
                              : frame == ScanFrame::kLocal ? scan.points_L[i]
                                                           : scan.points_S[i];
    ASSERT_NEAR(cloud[k].x, p.x(), tol) << "point " << k;
    ASSERT_NEAR(cloud[k].y, p.y(), tol);
    ASSERT_NEAR(cloud[k].z, p.z(), tol);
    const std::uint32_t label = scan.status[i] == ReturnStatus::kSpurious
                                    ? 0xFFFFFFFFu
                                    : static_cast<std::uint32_t>(scan.object_id[i]);
    ASSERT_EQ(cloud[k].label, label);
    ++k;
  }
}

TEST(ScanExport, BinaryPcdReadsBackWithTheSamePoints) {
  const LidarScan scan = TestScan();
  ASSERT_GT(scan.return_count, 20000u);
  ASSERT_LT(scan.return_count, scan.size());  // some dropouts: only returns are written
  const testing::ScratchDir scratch("scan_export_test");
  const std::string path = scratch.Path("binary.pcd");
  EXPECT_EQ(WriteScanFile(scan, path), scan.return_count);
  pcl::PointCloud<pcl::PointXYZL> cloud;
  ASSERT_EQ(pcl::io::loadPCDFile(path, cloud), 0);
  ExpectSameReturns(scan, cloud, ScanFrame::kWorld, 0.0f);  // binary: bit for bit
  EXPECT_NEAR(cloud.sensor_origin_.x(), scan.T_IS.translation().x(), 1e-6);
  EXPECT_NEAR(cloud.sensor_origin_.z(), scan.T_IS.translation().z(), 1e-6);
}

TEST(ScanExport, PlyReadsBackWithTheSamePointsInEitherFrame) {
  const LidarScan scan = TestScan();
  const testing::ScratchDir scratch("scan_export_test");
  for (bool binary : {true, false}) {
    for (ScanFrame frame : {ScanFrame::kWorld, ScanFrame::kSensor, ScanFrame::kLocal}) {
      ScanExportOptions options;
      options.format = ScanFileFormat::kPly;
      options.frame = frame;
      options.binary = binary;
      const std::string path = scratch.Path(binary ? "binary.ply" : "ascii.ply");
      EXPECT_EQ(WriteScanFile(scan, path, options), scan.return_count);
      pcl::PointCloud<pcl::PointXYZL> cloud;
      pcl::PLYReader reader;
      ASSERT_EQ(reader.read(path, cloud), 0);
      // ASCII PLY: PCL's writer prints 6 significant digits (5e-5 m at 11 m; the room's farthest
      // point is 13 m away): binary is exact.
      ExpectSameReturns(scan, cloud, frame, binary ? 0.0f : 1e-4f);
      std::remove(path.c_str());
    }
  }
}

TEST(ScanExport, AsciiPcdReadsBack) {
  const LidarScan scan = TestScan();
  ScanExportOptions options;
  options.binary = false;
  const testing::ScratchDir scratch("scan_export_test");
  const std::string path = scratch.Path("ascii.pcd");
  WriteScanFile(scan, path, options);
  pcl::PointCloud<pcl::PointXYZL> cloud;
  ASSERT_EQ(pcl::io::loadPCDFile(path, cloud), 0);
  ExpectSameReturns(scan, cloud, ScanFrame::kWorld, 1e-5f);
}

// 1e6 m from the origin a float rounds by 3 cm: the world frame is refused, the local frame
// (relative to the sensor) holds the points exactly.
TEST(ScanExport, AFarScanIsRefusedInTheWorldFrameAndWrittenInTheLocalFrame) {
  WorldModel world;
  Eigen::Isometry3d room = Eigen::Isometry3d::Identity();
  room.translation() = Eigen::Vector3d(1e6, 2e5, -3);
  world.objects.push_back(MakeBox("room", room, {20, 14, 8}));
  const EmbreeScene scene(world);
  std::mt19937_64 rng(1);
  const LidarScan scan =
      Lidar(Spinning16Lidar()).Scan(scene, {1e6 + 2.3, 2e5 + 1.1, -2.2}, Eigen::Quaterniond::Identity(), 0.0, rng);
  ASSERT_GT(scan.return_count, 20000u);
  const testing::ScratchDir scratch("scan_export_test");
  const std::string path = scratch.Path("far.pcd");
  ScanExportOptions options;
  try {
    WriteScanFile(scan, path, options);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("use the local frame"), std::string::npos) << e.what();
  }
  options.frame = ScanFrame::kLocal;
  EXPECT_EQ(WriteScanFile(scan, path, options), scan.return_count);
  pcl::PointCloud<pcl::PointXYZL> cloud;
  ASSERT_EQ(pcl::io::loadPCDFile(path, cloud), 0);
  ExpectSameReturns(scan, cloud, ScanFrame::kLocal, 0.0f);
}

TEST(ScanExport, UnwritablePathIsRefusedWithItsName) {
  const LidarScan scan = TestScan();
  for (ScanFileFormat format : {ScanFileFormat::kPcd, ScanFileFormat::kPly}) {
    ScanExportOptions options;
    options.format = format;
    try {
      WriteScanFile(scan, "/nonexistent-dir/scan.out", options);
      FAIL();
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/scan.out"), std::string::npos) << e.what();
    }
  }
}

TEST(ScanExport, ValidateNamesTheField) {
  ScanExportOptions options;
  options.format = static_cast<ScanFileFormat>(7);
  const testing::ScratchDir scratch("scan_export_test");
  try {
    WriteScanFile(LidarScan{}, scratch.Path("never.pcd"), options);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "export.format = 7: must be pcd or ply");
  }
}

TEST(ScanExport, ScanWithoutReturnsWritesAnEmptyPcdAndIsRefusedAsPly) {
  const EmbreeScene empty(WorldModel{});
  std::mt19937_64 rng(2);
  const LidarScan scan =
      Lidar(Spinning16Lidar()).Scan(empty, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(), 0.0, rng);
  ASSERT_EQ(scan.return_count, 0u);
  const testing::ScratchDir scratch("scan_export_test");
  const std::string path = scratch.Path("empty.pcd");
  EXPECT_EQ(WriteScanFile(scan, path), 0u);
  EXPECT_TRUE(std::filesystem::exists(path));
  ScanExportOptions ply;
  ply.format = ScanFileFormat::kPly;
  EXPECT_THROW(WriteScanFile(scan, scratch.Path("empty.ply"), ply), std::runtime_error);
}

}  // namespace
}  // namespace hoverguard
