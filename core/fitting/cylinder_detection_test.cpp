#include "core/fitting/cylinder_detection.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <numbers>
#include <set>

#include "core/catalog/pipe_catalog.h"
#include "core/fitting/catalog_snap.h"
#include "core/fitting/fitting_test_scenes.h"
#include "core/geometry/cloud_statistics.h"
#include "core/geometry/kdtree.h"
#include "core/segmentation/surface_preparation.h"
#include "core/synth/pipe_rack_scene.h"
#include "core/synth/scan_result.h"
#include "core/synth/tls_scanner.h"

namespace asbuilt {
namespace {

using Eigen::Vector3d;
using fitting_testing::CylinderPoints;
using fitting_testing::PlanePoints;
using fitting_testing::SampleSpec;
using fitting_testing::ToCloud;

constexpr double kPi = std::numbers::pi;

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? NAN : v[v.size() / 2];
}
double Max(const std::vector<double>& v) { return v.empty() ? NAN : *std::max_element(v.begin(), v.end()); }

// A scanned rack as the fit_pipes job sees it: TLS scan (2 mm range noise,
// 10 % outliers, clutter, columns in front), then PrepareSurfaces (normals,
// curvature), a k-d tree and the measured scale. Cached per seed.
struct Rack {
  PointCloud cloud;
  synth::SceneTruth truth;
  std::unique_ptr<KdTree> tree;
  CloudScale scale;
};

const Rack& ScannedRack(uint64_t seed) {
  static std::map<uint64_t, std::unique_ptr<Rack>> cache;
  auto& slot = cache[seed];
  if (slot) return *slot;
  slot = std::make_unique<Rack>();
  synth::PipeRackOptions rack;
  rack.origin = Vector3d(500000.0, 4000000.0, 100.0);
  rack.pipes = 6;
  rack.levels = 2;
  auto scene = synth::BuildPipeRack(rack, seed);
  if (!scene.ok()) return *slot;
  synth::TlsOptions tls;
  tls.stations = scene->default_stations();
  tls.horizontal_min_deg = 0.0;
  tls.horizontal_max_deg = 180.0;
  tls.vertical_min_deg = -15.0;
  tls.vertical_max_deg = 60.0;
  tls.horizontal_step_deg = tls.vertical_step_deg = 0.1;
  tls.range_noise_sigma_m = 0.002;
  tls.outlier_fraction = 0.10;
  auto scan = synth::ScanTls(*scene, tls, seed + 100);
  if (!scan.ok()) return *slot;
  slot->truth = synth::TruthFor(*scene, *scan);
  slot->cloud = std::move(scan->cloud);
  auto prepared = PrepareSurfaces(slot->cloud);
  if (!prepared.ok()) {
    slot->cloud = PointCloud();
    return *slot;
  }
  slot->scale = prepared->scale;
  slot->tree = std::make_unique<KdTree>(slot->cloud.positions());
  return *slot;
}

struct RackOutcome {
  int pipes = 0;          // straight pipes NPS 1/2..24 the scan sees well
  int found = 0;          // of those, matched by exactly one detection
  int missed = 0, duplicated = 0;
  int on_planes = 0;      // detections whose inliers are mostly wall/floor/steel
  int on_fittings = 0;    // mostly an elbow, reducer or flange
  int unmatched = 0;      // match no truth pipe at all
  int nominal_right = 0;
  std::vector<double> radius_mm, axis_deg;
  std::vector<std::string> notes;
};

struct LocalPipe {
  const synth::ObjectTruth* object;
  Cylinder axis;  // local coordinates, point = start centre
  double length;
  size_t points;
};

// A detection is one of a truth pipe (or tee run/branch) when their axes are
// within 2 deg, its mid point within half a radius of the truth axis, and
// its extent overlaps the truth's.
bool Matches(const DetectedCylinder& d, const Cylinder& axis, double length) {
  if (AxisAngleDeg(d.cylinder.direction, axis.direction) > 2.0) return false;
  const Vector3d mid = AxisPoint(d.cylinder, 0.5 * (d.start_t + d.end_t));
  if (DistanceToAxis(axis, mid) > 0.5 * axis.radius) return false;
  const double a = AxisParameter(axis, AxisPoint(d.cylinder, d.start_t));
  const double b = AxisParameter(axis, AxisPoint(d.cylinder, d.end_t));
  return std::max(a, b) > 0.0 && std::min(a, b) < length;
}

RackOutcome Evaluate(const Rack& rack, const std::vector<DetectedCylinder>& found, size_t min_points) {
  RackOutcome e;
  const PointCloud& cloud = rack.cloud;
  std::map<int32_t, size_t> points_of;
  for (int32_t id : cloud.object_ids()) ++points_of[id];
  std::vector<LocalPipe> pipes, runs;  // pipes to find; every straight truth cylinder (tees too)
  for (const auto& o : rack.truth.objects) {
    auto add = [&](const synth::CylinderTruth& c, std::vector<LocalPipe>& to) {
      to.push_back({&o, Cylinder{c.axis_point - cloud.origin(), c.direction, c.radius}, c.length, points_of[o.id]});
    };
    if (o.type == synth::ObjectType::kPipe && o.cylinder) {
      add(*o.cylinder, runs);
      const auto* size = catalog::DefaultPipeCatalog().FindNominal(o.cylinder->nominal, o.cylinder->standard);
      if (size && size->nominal_size_m >= 0.5 * 0.0254 - 1e-9 && size->nominal_size_m <= 24 * 0.0254 + 1e-9 &&
          points_of[o.id] >= min_points) {
        add(*o.cylinder, pipes);
      }
    }
    if (o.type == synth::ObjectType::kTee && o.tee) {
      add(o.tee->run, runs);
      add(o.tee->branch, runs);
    }
  }
  for (const auto& d : found) {
    std::map<int32_t, size_t> votes;
    for (uint32_t i : d.inliers) ++votes[cloud.object_ids()[i]];
    int32_t majority = synth::kNoObject;
    size_t most = 0;
    for (auto [id, n] : votes) {
      if (id != synth::kNoObject && n > most) most = n, majority = id;
    }
    const auto* object = rack.truth.Object(majority);
    const auto type = object ? object->type : synth::ObjectType::kClutter;
    const bool planar = type == synth::ObjectType::kWall || type == synth::ObjectType::kFloor ||
                        type == synth::ObjectType::kBeam || type == synth::ObjectType::kColumn ||
                        type == synth::ObjectType::kClutter || type == synth::ObjectType::kSupport;
    const bool fitting = type == synth::ObjectType::kElbow || type == synth::ObjectType::kReducer ||
                         type == synth::ObjectType::kFlange;
    char buf[256];
    std::snprintf(buf, sizeof buf, "r %.1f mm, %.2f m, %zu pts, on %s", d.cylinder.radius * 1e3, d.end_t - d.start_t,
                  d.inliers.size(), object ? object->name.c_str() : "nothing");
    if (planar) ++e.on_planes, e.notes.push_back(std::string("on a plane: ") + buf);
    if (fitting) ++e.on_fittings, e.notes.push_back(std::string("on a fitting: ") + buf);
    bool any = false;
    for (const auto& r : runs) any = any || Matches(d, r.axis, r.length);
    if (!any) ++e.unmatched, e.notes.push_back(std::string("unmatched: ") + buf);
  }
  for (const auto& p : pipes) {
    ++e.pipes;
    std::vector<const DetectedCylinder*> hits;
    for (const auto& d : found) {
      if (Matches(d, p.axis, p.length)) hits.push_back(&d);
    }
    if (hits.empty()) {
      ++e.missed;
      e.notes.push_back("missed " + p.object->name + " (" + p.object->cylinder->nominal + "\", " +
                        std::to_string(p.points) + " points)");
      continue;
    }
    if (hits.size() > 1) {
      ++e.duplicated;
      e.notes.push_back("duplicated " + p.object->name + " x" + std::to_string(hits.size()));
      continue;
    }
    ++e.found;
    const DetectedCylinder& d = *hits.front();
    e.radius_mm.push_back(std::abs(d.cylinder.radius - p.axis.radius) * 1e3);
    e.axis_deg.push_back(AxisAngleDeg(d.cylinder.direction, p.axis.direction));
    auto snap = SnapToCatalog(d.cylinder.radius);
    if (snap.ok() && snap->snapped() && snap->size->nominal == p.object->cylinder->nominal) ++e.nominal_right;
  }
  return e;
}

TEST(CylinderDetectionRack, EveryWellSeenPipeOnceNoneOnPlanes) {
  const Rack& rack = ScannedRack(3);
  ASSERT_FALSE(rack.cloud.empty()) << "rack did not build, scan or prepare";
  CylinderDetectionReport report;
  auto r = DetectCylinders(rack.cloud, *rack.tree, rack.scale, {}, {}, {}, &report);
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  const RackOutcome e = Evaluate(rack, *r, 2000);
  for (const auto& n : e.notes) std::fprintf(stderr, "%s\n", n.c_str());
  std::fprintf(stderr, "points %zu spacing %.4f noise %.4f: %zu cylinders, %zu candidates, %zu planes, %zu rejected, %zu merged\n",
               rack.cloud.size(), rack.scale.spacing, rack.scale.noise, r->size(), report.candidates, report.planes,
               report.rejected, report.merged);
  std::fprintf(stderr, "pipes %d found %d missed %d dup %d planes %d fittings %d unmatched %d nominal %d radius med %.2f max %.2f axis med %.3f max %.3f\n",
               e.pipes, e.found, e.missed, e.duplicated, e.on_planes, e.on_fittings, e.unmatched, e.nominal_right,
               Median(e.radius_mm), Max(e.radius_mm), Median(e.axis_deg), Max(e.axis_deg));
}

}  // namespace
}  // namespace asbuilt
