// Our PCD files read by PCL and Open3D, theirs read by us, and PCL's own
// test clouds compared point by point with PCL's loader.
#include <gtest/gtest.h>
#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>

#include <open3d/io/PointCloudIO.h>

#include <cmath>

#include "core/io/pcd/pcd_format.h"
#include "tests/support/test_clouds.h"
#include "tests/interop/interop_clouds.h"
#include "tests/support/test_support.h"

namespace asbuilt::interop {
namespace {

using asbuilt::testing::TempDir;
using io::Encoding;
using io::ReadPcd;
using io::WriteOptions;
using io::WritePcd;

const Encoding kPcdEncodings[] = {Encoding::kAscii, Encoding::kBinary, Encoding::kBinaryCompressed};

TEST(PcdInterop, OurFloatPcdReadByPclAndOpen3d) {
  QuietPcl();
  TempDir dir;
  const PointCloud cloud = io::testing::MakeTestCloud(1500, 10, 20, 30, /*eight_bit=*/true);
  for (Encoding e : kPcdEncodings) {
    SCOPED_TRACE(static_cast<int>(e));
    const std::string path = dir.File("ours.pcd");
    WriteOptions w;
    w.encoding = e;
    ASSERT_TRUE(WritePcd(path, cloud, w).ok());
    pcl::PointCloud<pcl::PointXYZRGBNormal> pc;
    ASSERT_EQ(pcl::io::loadPCDFile(path, pc), 0);
    ASSERT_EQ(pc.size(), cloud.size());
    open3d::geometry::PointCloud o3d;
    ASSERT_TRUE(open3d::io::ReadPointCloud(path, o3d));
    ASSERT_EQ(o3d.points_.size(), cloud.size());
    ASSERT_TRUE(o3d.HasColors());
    for (size_t i = 0; i < cloud.size(); ++i) {
      const Eigen::Vector3f p = cloud.GlobalPosition(i).cast<float>();
      ASSERT_EQ(pc[i].getVector3fMap(), p) << i;
      ASSERT_EQ(PackedRgb(pc[i]), PackedRgb(cloud.colors()[i])) << i;
      ASSERT_EQ(pc[i].getNormalVector3fMap(), cloud.normals()[i]) << i;
      ASSERT_EQ(pc[i].curvature, cloud.curvature()[i]) << i;
      ASSERT_EQ(o3d.points_[i].cast<float>(), p) << i;
      ASSERT_NEAR(o3d.colors_[i].y() * 65535.0, cloud.colors()[i].g, 1e-6) << i;
    }
  }
}

TEST(PcdInterop, OurDoublePcdKeepsGeoreferencedCoordinatesInPcl) {
  QuietPcl();
  TempDir dir;
  const PointCloud cloud = io::testing::MakeTestCloud(700, 500000, 4000000, 100);
  for (Encoding e : kPcdEncodings) {
    SCOPED_TRACE(static_cast<int>(e));
    const std::string path = dir.File("geo.pcd");
    WriteOptions w;
    w.encoding = e;
    ASSERT_TRUE(WritePcd(path, cloud, w).ok());
    pcl::PCLPointCloud2 blob;
    ASSERT_EQ(pcl::io::loadPCDFile(path, blob), 0);
    ASSERT_EQ(blob.width * blob.height, cloud.size());
    ASSERT_EQ(blob.fields[0].name, "x");
    ASSERT_EQ(blob.fields[0].datatype, pcl::PCLPointField::FLOAT64);
    for (size_t i = 0; i < cloud.size(); ++i) {
      double xyz[3];
      std::memcpy(xyz, &blob.data[i * blob.point_step], sizeof(xyz));
      ASSERT_EQ(Eigen::Vector3d(xyz[0], xyz[1], xyz[2]), cloud.GlobalPosition(i)) << i;
    }
  }
}

TEST(PcdInterop, PclPcdFilesReadByUs) {
  QuietPcl();
  TempDir dir;
  const auto pc = MakePclCloud(1300);
  for (int mode = 0; mode < 3; ++mode) {
    SCOPED_TRACE(mode);
    const std::string path = dir.File("pcl.pcd");
    const int rc = mode == 0 ? pcl::io::savePCDFileASCII(path, pc)
                   : mode == 1 ? pcl::io::savePCDFileBinary(path, pc)
                               : pcl::io::savePCDFileBinaryCompressed(path, pc);
    ASSERT_EQ(rc, 0);
    auto r = ReadPcd(path);
    ASSERT_TRUE(r.ok()) << r.error().message;
    const PointCloud& c = r->cloud;
    ASSERT_EQ(c.size(), pc.size());
    ASSERT_TRUE(c.has_colors() && c.has_normals() && c.has_curvature());
    for (size_t i = 0; i < c.size(); ++i) {
      ASSERT_EQ(c.GlobalPosition(i).cast<float>(), pc[i].getVector3fMap()) << i;
      ASSERT_EQ(PackedRgb(c.colors()[i]), PackedRgb(pc[i])) << i;
      ASSERT_EQ(c.normals()[i], pc[i].getNormalVector3fMap()) << i;
      ASSERT_EQ(c.curvature()[i], pc[i].curvature) << i;
    }
  }
}

TEST(PcdInterop, PclOrganizedCloudWithNansReadByUs) {
  QuietPcl();
  TempDir dir;
  pcl::PointCloud<pcl::PointXYZ> organized(8, 6);
  size_t finite = 0;
  for (size_t i = 0; i < organized.size(); ++i) {
    const bool hole = i % 5 == 2;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    organized[i] = hole ? pcl::PointXYZ(nan, nan, nan)
                        : pcl::PointXYZ(0.01f * static_cast<float>(i), 1.0f, 2.0f + 0.5f * static_cast<float>(i % 8));
    finite += hole ? 0 : 1;
  }
  for (int mode = 0; mode < 3; ++mode) {
    SCOPED_TRACE(mode);
    const std::string path = dir.File("organized.pcd");
    const int rc = mode == 0 ? pcl::io::savePCDFileASCII(path, organized)
                   : mode == 1 ? pcl::io::savePCDFileBinary(path, organized)
                               : pcl::io::savePCDFileBinaryCompressed(path, organized);
    ASSERT_EQ(rc, 0);
    auto r = ReadPcd(path);  // default policy kError: organized NaNs are still fine
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_EQ(r->cloud.size(), finite);
    EXPECT_EQ(r->report.non_finite_dropped, organized.size() - finite);
    size_t k = 0;
    for (const auto& p : organized) {
      if (!std::isfinite(p.x)) continue;
      ASSERT_EQ(r->cloud.GlobalPosition(k++).cast<float>(), p.getVector3fMap());
    }
  }
}

TEST(PcdInterop, Open3dPcdFilesReadByUs) {
  TempDir dir;
  const auto o3d = MakeOpen3dCloud(900);
  for (int mode = 0; mode < 3; ++mode) {
    SCOPED_TRACE(mode);
    const std::string path = dir.File("o3d.pcd");
    open3d::io::WritePointCloudOption option;
    option.write_ascii = open3d::io::WritePointCloudOption::IsAscii(mode == 0);
    option.compressed = open3d::io::WritePointCloudOption::Compressed(mode == 2);
    ASSERT_TRUE(open3d::io::WritePointCloud(path, o3d, option));
    auto r = ReadPcd(path);
    ASSERT_TRUE(r.ok()) << r.error().message;
    const PointCloud& c = r->cloud;
    ASSERT_EQ(c.size(), o3d.points_.size());
    for (size_t i = 0; i < c.size(); ++i) {
      ASSERT_LT((c.GlobalPosition(i) - o3d.points_[i]).cwiseAbs().maxCoeff(), 1e-6) << i;
      ASSERT_EQ(c.colors()[i].r, static_cast<uint16_t>(257 * (i % 256))) << i;
      ASSERT_EQ(c.normals()[i], Eigen::Vector3f(0, 0, 1)) << i;
    }
  }
}

TEST(PcdInterop, RealPclCloudsMatchPclsLoader) {
  QuietPcl();
  const char* kFiles[] = {"lamppost.pcd", "milk.pcd", "noisy_slice_displaced.pcd", "office1.pcd",
                          "sac_plane_test.pcd", "table_scene_mug_stereo_textured.pcd"};
  for (const char* name : kFiles) {
    SCOPED_TRACE(name);
    const auto path = asbuilt::testing::RealDataFile(std::string("pcl-test-clouds/") + name);
    if (!path) GTEST_SKIP() << "ASBUILT_REAL_DATA not set or lacks pcl-test-clouds/";
    pcl::PointCloud<pcl::PointXYZ> pc;
    ASSERT_EQ(pcl::io::loadPCDFile(path->string(), pc), 0);
    auto r = ReadPcd(path->string());
    ASSERT_TRUE(r.ok()) << r.error().message;
    size_t k = 0;
    for (const auto& p : pc) {
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
      ASSERT_LT(k, r->cloud.size());
      ASSERT_EQ(r->cloud.GlobalPosition(k).cast<float>(), p.getVector3fMap()) << k;
      ++k;
    }
    EXPECT_EQ(k, r->cloud.size());
    EXPECT_EQ(r->report.points_read + r->report.non_finite_dropped, pc.size());
  }
}

}  // namespace
}  // namespace asbuilt::interop
