#include "core/registration/design_sampling.h"

#include <gtest/gtest.h>

#include <cmath>

namespace asbuilt::registration {
namespace {

bim::StructuralElement Box(const Eigen::Vector3d& centre, const Eigen::Vector3d& half, double yaw_deg = 0.0,
                           bim::StructureKind kind = bim::StructureKind::kWall) {
  bim::StructuralElement e;
  e.kind = kind;
  e.centre = centre;
  e.axes = Eigen::AngleAxisd(yaw_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  e.half_extents = half;
  return e;
}

// Distance of a global point from the surface of an oriented box (0 on a face).
double BoxSurfaceDistance(const bim::StructuralElement& e, const Eigen::Vector3d& p) {
  const Eigen::Vector3d q = (e.axes.transpose() * (p - e.centre)).cwiseAbs() - e.half_extents;
  const double outside = q.cwiseMax(0.0).norm();
  const double inside = std::min(q.maxCoeff(), 0.0);
  return std::abs(outside + inside);
}

const Eigen::Vector3d kGeo(500000.0, 4000000.0, 120.0);

TEST(DesignSamplingTest, GeoreferencedBoxSamplesLieOnItsFacesWithOutwardNormals) {
  bim::DesignModel design;
  design.structure.push_back(Box(kGeo + Eigen::Vector3d(3.21, -1.7, 1.5), Eigen::Vector3d(2.0, 0.1, 1.5), 23.0));
  DesignSamplingOptions options;
  options.spacing = 0.05;
  auto cloud = SampleStructure(design, options);
  ASSERT_TRUE(cloud.ok()) << cloud.error().ToString();
  // Faces: 2 x (80x60) + 2 x (4x60) + 2 x (80x4) at 5 cm.
  EXPECT_EQ(cloud->size(), 2u * 80 * 60 + 2u * 4 * 60 + 2u * 80 * 4);
  double worst = 0.0;
  for (size_t i = 0; i < cloud->size(); ++i) {
    const Eigen::Vector3d g = cloud->GlobalPosition(i);
    worst = std::max(worst, BoxSurfaceDistance(design.structure[0], g));
    const Eigen::Vector3d outward = g - design.structure[0].centre;
    EXPECT_GT(outward.dot(cloud->normals()[i].cast<double>()), 0.0);
  }
  EXPECT_LT(worst, 1e-4);  // sub-millimetre at x = 500 000 m
}

TEST(DesignSamplingTest, FacesInsideAnotherElementAreHidden) {
  bim::DesignModel design;
  // A column standing on a slab: its bottom face and the slab's top under it are hidden.
  design.structure.push_back(Box(kGeo + Eigen::Vector3d(0, 0, -0.1), Eigen::Vector3d(3, 3, 0.1), 0.0,
                                 bim::StructureKind::kSlab));
  design.structure.push_back(Box(kGeo + Eigen::Vector3d(0, 0, 1.5), Eigen::Vector3d(0.2, 0.2, 1.5), 0.0,
                                 bim::StructureKind::kColumn));
  DesignSamplingOptions options;
  options.spacing = 0.05;
  auto cloud = SampleStructure(design, options);
  ASSERT_TRUE(cloud.ok());
  size_t column_bottom = 0, slab_top_under_column = 0;
  for (size_t i = 0; i < cloud->size(); ++i) {
    const Eigen::Vector3d p = cloud->GlobalPosition(i) - kGeo;
    if (cloud->object_ids()[i] == 1 && std::abs(p.z()) < 1e-3) ++column_bottom;
    if (cloud->object_ids()[i] == 0 && std::abs(p.z()) < 1e-3 && std::abs(p.x()) < 0.15 && std::abs(p.y()) < 0.15) {
      ++slab_top_under_column;
    }
  }
  EXPECT_EQ(column_bottom, 0u);
  EXPECT_EQ(slab_top_under_column, 0u);
  EXPECT_EQ(cloud->labels()[0], static_cast<int32_t>(bim::StructureKind::kSlab));
}

TEST(DesignSamplingTest, MepSegmentsAndFittingsLieOnTheirSections) {
  bim::DesignModel design;
  bim::DesignComponent pipe;
  pipe.kind = bim::DesignKind::kPipeSegment;
  pipe.section = {bim::SectionShape::kRound, 0.06, 0.0, 0.0};
  pipe.start = kGeo + Eigen::Vector3d(0, 0, 3);
  pipe.end = kGeo + Eigen::Vector3d(4, 3, 3);
  bim::DesignComponent duct;
  duct.kind = bim::DesignKind::kDuctSegment;
  duct.section = {bim::SectionShape::kRectangular, 0.0, 0.4, 0.2};
  duct.start = kGeo + Eigen::Vector3d(0, 2, 3.2);
  duct.end = kGeo + Eigen::Vector3d(5, 2, 3.2);
  bim::DesignComponent elbow;
  elbow.kind = bim::DesignKind::kPipeFitting;
  elbow.fitting = bim::FittingKind::kElbow;
  elbow.section = pipe.section;
  elbow.start = elbow.end = kGeo + Eigen::Vector3d(6, 0, 3);
  bim::DesignComponent unknown;  // no section: left out
  unknown.start = kGeo;
  unknown.end = kGeo + Eigen::Vector3d(1, 0, 0);
  design.components = {pipe, duct, elbow, unknown};
  DesignSamplingOptions options;
  options.spacing = 0.02;
  auto cloud = SampleMepComponents(design, options);
  ASSERT_TRUE(cloud.ok()) << cloud.error().ToString();
  size_t counts[4] = {0, 0, 0, 0};
  for (size_t i = 0; i < cloud->size(); ++i) {
    const int id = cloud->object_ids()[i];
    ASSERT_GE(id, 0);
    ASSERT_LT(id, 3);
    ++counts[id];
    const Eigen::Vector3d g = cloud->GlobalPosition(i);
    if (id == 0) {
      const Eigen::Vector3d d = (pipe.end - pipe.start).normalized();
      const Eigen::Vector3d off = (g - pipe.start) - (g - pipe.start).dot(d) * d;
      EXPECT_NEAR(off.norm(), 0.06, 1e-4);
      EXPECT_NEAR(off.normalized().dot(cloud->normals()[i].cast<double>()), 1.0, 1e-5);
    } else if (id == 1) {
      const Eigen::Vector3d q = g - duct.start;
      EXPECT_TRUE(std::abs(std::abs(q.y()) - 0.2) < 1e-4 || std::abs(std::abs(q.z()) - 0.1) < 1e-4);
    } else {
      EXPECT_NEAR((g - elbow.start).norm(), 0.06, 1e-4);  // no ports: a sphere at the centre
    }
  }
  EXPECT_GT(counts[0], 0u);
  EXPECT_GT(counts[1], 0u);
  EXPECT_GT(counts[2], 0u);
}

TEST(DesignSamplingTest, BadOptionsAndElementsGiveTypedErrors) {
  bim::DesignModel design;
  design.structure.push_back(Box(kGeo, Eigen::Vector3d(1, 1, 1)));
  DesignSamplingOptions options;
  options.spacing = 0.0;
  auto bad_spacing = SampleStructure(design, options);
  ASSERT_FALSE(bad_spacing.ok());
  EXPECT_EQ(bad_spacing.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(bad_spacing.error().message.find("spacing"), std::string::npos);

  options.spacing = 0.001;
  options.max_points = 1000;
  auto too_many = SampleStructure(design, options);
  ASSERT_FALSE(too_many.ok());
  EXPECT_EQ(too_many.error().code, ErrorCode::kResourceExhausted);

  options = {};
  design.structure[0].half_extents.x() = std::nan("");
  design.structure[0].step_id = 77;
  auto nan_box = SampleStructure(design, options);
  ASSERT_FALSE(nan_box.ok());
  EXPECT_EQ(nan_box.error().code, ErrorCode::kInvalidData);
  EXPECT_NE(nan_box.error().message.find("#77"), std::string::npos);

  design.structure[0].half_extents = Eigen::Vector3d(1, 1, 1);
  design.structure[0].axes(0, 1) = 0.5;
  auto skewed = SampleStructure(design, options);
  ASSERT_FALSE(skewed.ok());
  EXPECT_EQ(skewed.error().code, ErrorCode::kInvalidData);

  auto empty = SampleStructure(bim::DesignModel{}, options);
  ASSERT_TRUE(empty.ok());
  EXPECT_TRUE(empty->empty());
}

}  // namespace
}  // namespace asbuilt::registration
