// The inspector on real files from outside (ASBUILT_REAL_DATA; skipped when
// unset): IFC exports of DDS-CAD and TRICAD-MS, phone photos with GPS, PCL
// sensor clouds. Expected counts are the ones /work/shared/data/README.md
// states (counted there independently of this code).
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "asbuilt/v1/datasets.pb.h"
#include "core/image/image_test_files.h"
#include "server/inspect/dataset_inspector.h"
#include "tests/support/test_support.h"

namespace asbuilt::inspect {
namespace {

namespace it = ::asbuilt::image::testing;

v1::DatasetMetadata Inspect(storage::DatasetKind kind, const std::filesystem::path& file) {
  auto m = InspectDataset(kind, file);
  EXPECT_TRUE(m.ok()) << m.error().ToString();
  return m.ok() ? *m : v1::DatasetMetadata();
}

TEST(RealData, DdsCadHeatingIfc2x3PipesAreTypedFlowSegments) {
  ASBUILT_REQUIRE_REAL_DATA(file, "ifc2x3-dds-heating/Heizung_080729.Ifc");
  const auto m = Inspect(storage::DatasetKind::kDesignModel, file);
  EXPECT_EQ(m.format(), "ifc");
  const auto& d = m.design_model();
  EXPECT_EQ(d.schema(), "IFC2X3");
  EXPECT_EQ(d.pipe_segment_count(), 231u);  // IfcFlowSegment typed IfcPipeSegmentType
  EXPECT_EQ(d.fitting_count(), 154u);       // IfcFlowFitting typed IfcPipeFittingType
  EXPECT_EQ(d.duct_segment_count(), 0u);
  EXPECT_EQ(d.entity_count(), 43613u);      // lines starting '#' (grep -c '^#')
  EXPECT_EQ(d.authoring_application(), "DDS-CAD Version 6.40 Release build 6/7-2008");
}

TEST(RealData, DdsCadCablingHasFlowSegmentsThatAreNotPipes) {
  ASBUILT_REQUIRE_REAL_DATA(file, "ifc2x3-dds-heating/Elektro_080729.Ifc");
  const auto m = Inspect(storage::DatasetKind::kDesignModel, file);
  EXPECT_EQ(m.design_model().schema(), "IFC2X3");
  EXPECT_EQ(m.design_model().pipe_segment_count(), 0u);  // 44 IfcFlowSegment, all IfcCableSegmentType
  EXPECT_EQ(m.design_model().fitting_count(), 0u);
  EXPECT_EQ(m.design_model().entity_count(), 14323u);
}

TEST(RealData, TricadIfc4HeatExchangers) {
  const std::pair<const char*, uint64_t> files[] = {
      {"ifc4-tricad-heat-exchanger/B01_2_HeatExchanger_Pipes.ifc", 1651},
      {"ifc4-tricad-heat-exchanger/B01_3_HeatExchanger_noPorts.ifc", 1542},
      {"ifc4-tricad-heat-exchanger/B01_4_HeatExchanger_noConnection.ifc", 1644},
      {"ifc4-tricad-heat-exchanger/B01_5_HeatExchanger_mixConnection.ifc", 1647},
  };
  for (const auto& [relative, entities] : files) {
    const auto file = ::asbuilt::testing::RealDataFile(relative);
    if (!file) GTEST_SKIP() << "ASBUILT_REAL_DATA not set or lacks " << relative;
    const auto m = Inspect(storage::DatasetKind::kDesignModel, *file);
    const auto& d = m.design_model();
    EXPECT_EQ(d.schema(), "IFC4") << relative;
    EXPECT_EQ(d.pipe_segment_count(), 4u) << relative;
    EXPECT_EQ(d.fitting_count(), 1u) << relative;
    EXPECT_EQ(d.entity_count(), entities) << relative;
    EXPECT_EQ(d.authoring_application(), "TRICAD-MS using IFC Engine DLL") << relative;
  }
}

TEST(RealData, BerlinPhotosInATarAndAZip) {
  ::asbuilt::testing::TempDir dir;
  std::vector<it::Member> members;
  for (const char* name : {"01.jpg", "02.jpg", "03.jpg"}) {
    const std::string relative = std::string("opensfm-berlin-images/images/") + name;
    const auto file = ::asbuilt::testing::RealDataFile(relative);
    if (!file) GTEST_SKIP() << "ASBUILT_REAL_DATA not set or lacks " << relative;
    const std::string bytes = ::asbuilt::testing::ReadFile(file->string());
    members.push_back(it::File(std::string("berlin/") + name, it::Bytes(bytes.begin(), bytes.end())));
  }
  for (const it::Container c : {it::Container::kTar, it::Container::kZip}) {
    const std::string archive = dir.File("berlin");
    it::WriteArchive(archive, c, members);
    const auto m = Inspect(storage::DatasetKind::kImageSet, archive);
    const auto& s = m.image_set();
    EXPECT_EQ(s.image_count(), 3u);
    EXPECT_EQ(s.images_with_gps(), 3u);
    EXPECT_EQ(s.width(), 3264u);
    EXPECT_EQ(s.height(), 2448u);
    EXPECT_TRUE(s.images_without_gps().empty());
    EXPECT_TRUE(s.camera_models().empty());  // these files carry no EXIF Make/Model
  }
}

TEST(RealData, PclSensorClouds) {
  struct Expect {
    const char* file;
    uint64_t max_points;
    std::vector<std::string> attributes;
  };
  const Expect clouds[] = {
      {"pcl-test-clouds/lamppost.pcd", 1771, {}},
      {"pcl-test-clouds/milk.pcd", 13704, {}},
      {"pcl-test-clouds/noisy_slice_displaced.pcd", 3782, {}},
      {"pcl-test-clouds/sac_plane_test.pcd", 3283, {"normal", "curvature"}},
      {"pcl-test-clouds/office1.pcd", 307200, {"rgb"}},
      {"pcl-test-clouds/table_scene_mug_stereo_textured.pcd", 307200, {"rgb"}},
  };
  for (const Expect& e : clouds) {
    const auto file = ::asbuilt::testing::RealDataFile(e.file);
    if (!file) GTEST_SKIP() << "ASBUILT_REAL_DATA not set or lacks " << e.file;
    const auto m = Inspect(storage::DatasetKind::kPointCloud, *file);
    EXPECT_EQ(m.format(), "pcd") << e.file;
    const auto& pc = m.point_cloud();
    // Organized clouds (640 x 480) lose their NaN "no return" pixels.
    EXPECT_GT(pc.point_count(), e.max_points / 4) << e.file;
    EXPECT_LE(pc.point_count(), e.max_points) << e.file;
    if (e.max_points < 307200) {
      EXPECT_EQ(pc.point_count(), e.max_points) << e.file;
    }
    for (const std::string& a : e.attributes) {
      EXPECT_NE(std::find(pc.attribute_names().begin(), pc.attribute_names().end(), a), pc.attribute_names().end())
          << e.file << " lacks " << a;
    }
    EXPECT_FALSE(pc.georeferenced()) << e.file;
    EXPECT_GT(pc.mean_spacing(), 0.0) << e.file;
    EXPECT_LT(pc.mean_spacing(), 0.1) << e.file;  // sensor clouds of a room or smaller
    EXPECT_LT(pc.bounds().min().x(), pc.bounds().max().x()) << e.file;
  }
}

}  // namespace
}  // namespace asbuilt::inspect
