#include "core/bim_scan/mep_extraction.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

#include "core/bim_scan/class_metrics.h"
#include "core/bim_scan/mep_test_scene.h"

namespace asbuilt::bim_scan {
namespace {

using testing::MepTestScan;

const MepTestScan& Scan() {
  static const MepTestScan scan = [] {
    auto s = testing::BuildMepTestScan();
    EXPECT_TRUE(s.ok()) << s.error().ToString();
    return s.ok() ? std::move(s).value() : MepTestScan{};
  }();
  return scan;
}

TEST(MepExtraction, Explore) {
  const MepTestScan& s = Scan();
  MepExtractionReport rep;
  auto model = ExtractMepComponents(s.scan, s.design, {}, {}, &rep);
  ASSERT_TRUE(model.ok()) << model.error().ToString();
  auto m = ScoreClasses(model->point_class, s.truth);
  ASSERT_TRUE(m.ok());
  std::printf("points %zu structure %zu instances %zu spacing %.4f noise %.4f eps %.4f\n", s.scan.size(),
              rep.structure_points, rep.instances, rep.spacing_m, rep.noise_m, rep.eps_m);
  for (const ClassScore& c : m->classes) {
    std::printf("%-10s truth %7llu P %.3f R %.3f IoU %.3f\n", std::string(bim::ScanClassName(c.scan_class)).c_str(),
                static_cast<unsigned long long>(c.truth_points), c.precision, c.recall, c.iou);
  }
  std::printf("mIoU %.3f\n", m->mean_iou);
  std::map<std::pair<int,int>, int> dbg;
  for (size_t i = 0; i < s.truth.size(); ++i) {
    const Eigen::Vector3d p = s.scan.GlobalPosition(i) - testing::kTestOrigin;
    if (s.truth[i] == bim::ScanClass::kElbow && p.y() > 3.5) dbg[{model->instance[i], static_cast<int>(model->point_class[i])}]++;
  }
  for (auto& [k, v] : dbg) std::printf("duct elbow truth: inst %d class %d : %d\n", k.first, k.second, v);
  for (const auto& seg : model->segments) {
    const Eigen::Vector3d a = seg.start - testing::kTestOrigin, b = seg.end - testing::kTestOrigin;
    std::printf("seg %s r %.4f w %.4f h %.4f  (%.3f %.3f %.3f) -> (%.3f %.3f %.3f) inl %lld inst %d\n",
                seg.kind == bim::DesignKind::kDuctSegment ? "duct" : "pipe", seg.section.radius, seg.section.width,
                seg.section.height, a.x(), a.y(), a.z(), b.x(), b.y(), b.z(), static_cast<long long>(seg.inliers),
                seg.instance);
  }
  for (const auto& f : model->fittings) {
    const Eigen::Vector3d c = f.centre - testing::kTestOrigin;
    std::printf("fit %d (%.3f %.3f %.3f) segs", static_cast<int>(f.kind), c.x(), c.y(), c.z());
    for (int k : f.segments) std::printf(" %d", k);
    std::printf(" pts %lld\n", static_cast<long long>(f.points));
  }
}

}  // namespace
}  // namespace asbuilt::bim_scan
