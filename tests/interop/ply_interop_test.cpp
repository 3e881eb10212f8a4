// Our PLY files read by PCL and Open3D, and theirs read by us.
#include <gtest/gtest.h>
#include <pcl/PCLPointCloud2.h>
#include <pcl/io/ply_io.h>

#include <open3d/io/PointCloudIO.h>

#include "core/io/ply/ply_format.h"
#include "tests/support/test_clouds.h"
#include "tests/interop/interop_clouds.h"
#include "tests/support/test_support.h"

namespace asbuilt::interop {
namespace {

using asbuilt::testing::TempDir;
using io::Encoding;
using io::ReadPly;
using io::WriteOptions;
using io::WritePly;

// Values of a float64 field of a PCLPointCloud2, in point order.
std::vector<double> DoubleField(const pcl::PCLPointCloud2& blob, const std::string& name) {
  for (const auto& f : blob.fields) {
    if (f.name != name) continue;
    EXPECT_EQ(f.datatype, pcl::PCLPointField::FLOAT64) << name;
    std::vector<double> out(blob.width * blob.height);
    for (size_t i = 0; i < out.size(); ++i) std::memcpy(&out[i], &blob.data[i * blob.point_step + f.offset], 8);
    return out;
  }
  ADD_FAILURE() << "no field " << name;
  return {};
}

TEST(PlyInterop, OurFloatPlyReadByPclAndOpen3d) {
  QuietPcl();
  TempDir dir;
  // A local cloud (float32 coordinates) with 8-bit colours: what viewers expect.
  const PointCloud cloud = io::testing::MakeTestCloud(1500, 10, 20, 30, /*eight_bit=*/true);
  for (Encoding e : {Encoding::kBinary, Encoding::kBinaryBigEndian, Encoding::kAscii}) {
    SCOPED_TRACE(static_cast<int>(e));
    const std::string path = dir.File("ours.ply");
    WriteOptions w;
    w.encoding = e;
    ASSERT_TRUE(WritePly(path, cloud, w).ok());

    pcl::PointCloud<pcl::PointXYZRGBNormal> pc;
    ASSERT_EQ(pcl::io::loadPLYFile(path, pc), 0);
    ASSERT_EQ(pc.size(), cloud.size());
    open3d::geometry::PointCloud o3d;
    ASSERT_TRUE(open3d::io::ReadPointCloud(path, o3d));
    ASSERT_EQ(o3d.points_.size(), cloud.size());
    ASSERT_TRUE(o3d.HasColors());
    ASSERT_TRUE(o3d.HasNormals());
    for (size_t i = 0; i < cloud.size(); ++i) {
      const Eigen::Vector3f p = cloud.GlobalPosition(i).cast<float>();
      ASSERT_EQ(pc[i].getVector3fMap(), p) << i;
      ASSERT_EQ(PackedRgb(pc[i]), PackedRgb(cloud.colors()[i])) << i;
      ASSERT_EQ(pc[i].getNormalVector3fMap(), cloud.normals()[i]) << i;
      ASSERT_EQ(pc[i].curvature, cloud.curvature()[i]) << i;
      ASSERT_EQ(o3d.points_[i].cast<float>(), p) << i;
      ASSERT_NEAR(o3d.colors_[i].x() * 65535.0, cloud.colors()[i].r, 1e-6) << i;
      ASSERT_EQ(o3d.normals_[i].cast<float>(), cloud.normals()[i]) << i;
    }
  }
}

TEST(PlyInterop, OurDoublePlyKeepsGeoreferencedCoordinatesInPclAndOpen3d) {
  QuietPcl();
  TempDir dir;
  const PointCloud cloud = io::testing::MakeTestCloud(800, 500000, 4000000, 100, /*eight_bit=*/true);
  const std::string path = dir.File("geo.ply");
  ASSERT_TRUE(WritePly(path, cloud).ok());  // kAuto: float64 coordinates
  pcl::PCLPointCloud2 blob;
  ASSERT_EQ(pcl::io::loadPLYFile(path, blob), 0);
  const auto xs = DoubleField(blob, "x");
  const auto ys = DoubleField(blob, "y");
  open3d::geometry::PointCloud o3d;
  ASSERT_TRUE(open3d::io::ReadPointCloud(path, o3d));
  ASSERT_EQ(xs.size(), cloud.size());
  ASSERT_EQ(o3d.points_.size(), cloud.size());
  for (size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d g = cloud.GlobalPosition(i);
    ASSERT_EQ(xs[i], g.x()) << i;  // the double written is read back bit for bit
    ASSERT_EQ(ys[i], g.y()) << i;
    ASSERT_EQ(o3d.points_[i], g) << i;
  }
}

TEST(PlyInterop, PclPlyFilesReadByUs) {
  QuietPcl();
  TempDir dir;
  const auto pc = MakePclCloud(1200);
  for (bool binary : {true, false}) {
    SCOPED_TRACE(binary ? "binary" : "ascii");
    const std::string path = dir.File("pcl.ply");
    ASSERT_EQ(binary ? pcl::io::savePLYFileBinary(path, pc) : pcl::io::savePLYFileASCII(path, pc), 0);
    auto r = ReadPly(path);
    ASSERT_TRUE(r.ok()) << r.error().message;
    const PointCloud& c = r->cloud;
    ASSERT_EQ(c.size(), pc.size());
    ASSERT_TRUE(c.has_colors());
    ASSERT_TRUE(c.has_normals());
    ASSERT_TRUE(c.has_curvature());
    for (size_t i = 0; i < c.size(); ++i) {
      ASSERT_EQ(c.GlobalPosition(i).cast<float>(), pc[i].getVector3fMap()) << i;
      ASSERT_EQ(PackedRgb(c.colors()[i]), PackedRgb(pc[i])) << i;
      ASSERT_EQ(c.normals()[i], pc[i].getNormalVector3fMap()) << i;
      ASSERT_EQ(c.curvature()[i], pc[i].curvature) << i;
    }
  }
}

TEST(PlyInterop, Open3dPlyFilesReadByUs) {
  TempDir dir;
  const auto o3d = MakeOpen3dCloud(900);
  for (bool ascii : {false, true}) {
    SCOPED_TRACE(ascii ? "ascii" : "binary");
    const std::string path = dir.File("o3d.ply");
    open3d::io::WritePointCloudOption option;
    option.write_ascii = open3d::io::WritePointCloudOption::IsAscii(ascii);
    ASSERT_TRUE(open3d::io::WritePointCloud(path, o3d, option));
    auto r = ReadPly(path);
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

}  // namespace
}  // namespace asbuilt::interop
