#include "core/synth/mep_scan.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/synth/tls_scanner.h"

namespace asbuilt::synth {

namespace {

using Eigen::Vector3d;

constexpr double kProbeStepDeg = 2.0;
constexpr double kStationHeight = 1.5;  // tripod; lower under a low MEP zone

bool StationClear(const MepLayout& layout, const Vector3d& at) {
  const auto near = [&](const Eigen::AlignedBox3d& b) {
    return at.x() > b.min().x() - 0.5 && at.x() < b.max().x() + 0.5 && at.y() > b.min().y() - 0.5 &&
           at.y() < b.max().y() + 0.5 && b.min().z() < at.z() && b.max().z() > 0.05;
  };
  if (std::any_of(layout.obstacles.begin(), layout.obstacles.end(), near)) return false;
  return std::none_of(layout.clutter.begin(), layout.clutter.end(),
                      [&](const bim::StructuralElement& e) { return near(BoxOf(e)); });
}

TlsOptions ScannerOptions(const MepCeilingOptions& o, std::vector<Vector3d> stations, double step_deg) {
  TlsOptions t;
  t.stations = std::move(stations);
  t.horizontal_step_deg = t.vertical_step_deg = step_deg;
  t.range_noise_sigma_m = o.noise_m;
  t.outlier_fraction = o.outlier_fraction;
  t.max_range_m = 250.0;
  return t;
}

}  // namespace

std::vector<Vector3d> MepStations(const MepLayout& layout, int count, Rng& rng) {
  const double w = layout.width - 1.6, d = layout.depth - 1.6;
  const int columns = std::max(1, static_cast<int>(std::lround(std::sqrt(count * w / d))));
  const int rows = (count + columns - 1) / columns;
  std::vector<Vector3d> stations;
  const int cells = columns * rows;
  const double height = std::max(0.5, std::min(kStationHeight, layout.zone_bottom - 0.4));
  for (int k = 0; k < count; ++k) {
    // Spread the stations evenly over the cells when they do not fill them.
    const int cell = static_cast<int>(static_cast<int64_t>(k) * cells / count);
    const int row = cell / columns;
    const int column = (row % 2 == 0) ? cell % columns : columns - 1 - cell % columns;
    const double cw = w / columns, ch = d / rows;
    Vector3d at(0.8 + (column + 0.5) * cw, 0.8 + (row + 0.5) * ch, height);
    for (int attempt = 0; attempt < 50; ++attempt) {
      const double spread = attempt < 25 ? 0.3 : 0.5;
      const Vector3d tried(0.8 + (column + 0.5 + rng.Uniform(-spread, spread)) * cw,
                           0.8 + (row + 0.5 + rng.Uniform(-spread, spread)) * ch,
                           height + rng.Uniform(-0.05, 0.05));
      if (StationClear(layout, tried)) {
        at = tried;
        break;
      }
    }
    stations.push_back(at);
  }
  return stations;
}

Eigen::Isometry3d MepDesignToScan(const MepCeilingOptions& o) {
  const Eigen::Matrix3d r = Eigen::AngleAxisd(o.scan_yaw_deg * std::numbers::pi / 180.0, Vector3d::UnitZ())
                                .toRotationMatrix();
  // p_scan = origin + offset + R (p_design - origin)
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = r;
  t.translation() = o.origin + o.scan_offset - r * o.origin;
  return t;
}

Result<MepScan> ScanMepScene(const Scene& scene, const MepLayout& layout, const MepSceneIds& ids,
                             const MepCeilingOptions& o, uint64_t seed, const Progress& progress) {
  Rng rng(DeriveSeed(seed, 0x5747ULL));
  const std::vector<Vector3d> stations = MepStations(layout, o.stations, rng);
  // The probe: the share of beams that come back in this room.
  auto probe = ScanTls(scene, ScannerOptions(o, stations, kProbeStepDeg), DeriveSeed(seed, 1));
  if (!probe) return probe.error();
  const double returns = std::max(0.05, static_cast<double>(probe->stats.points) / std::max<uint64_t>(1, probe->stats.rays));
  const double rays_per_station = static_cast<double>(o.target_points) / returns / stations.size();
  // A full turn by the elevation span, in steps of `step` both ways.
  const double grid_deg2 = 360.0 * 150.0;
  const double step = std::clamp(std::sqrt(grid_deg2 / rays_per_station), 0.005, 10.0);
  TlsOptions options = ScannerOptions(o, stations, step);
  options.progress = progress;
  auto scan = ScanTls(scene, options, DeriveSeed(seed, 2));
  if (!scan) return scan.error();

  MepScan out;
  out.step_deg = step;
  out.stats = scan->stats;
  for (const Vector3d& s : stations) out.stations.push_back(o.origin + s);
  const Eigen::Isometry3d design_to_scan = MepDesignToScan(o);
  out.scan_to_design = design_to_scan.inverse();
  // Scanner frame: origin + offset, local = R * design local (the scene is
  // built at the design origin; rotated in double, then stored as floats).
  const Eigen::Matrix3d r = design_to_scan.linear();
  PointCloud& scanned = scan->cloud;
  out.cloud = PointCloud(o.origin + o.scan_offset);
  out.cloud.positions() = std::move(scanned.positions());
  for (auto& p : out.cloud.positions()) p = (r * p.cast<double>()).cast<float>();
  out.cloud.labels() = std::move(scanned.labels());
  out.cloud.object_ids() = std::move(scanned.object_ids());
  out.cloud.intensity() = std::move(scanned.intensity());
  out.classes.resize(out.cloud.size());
  auto& labels = out.cloud.labels();
  const auto& objects = out.cloud.object_ids();
  for (size_t i = 0; i < out.cloud.size(); ++i) {
    const int32_t id = objects[i];
    out.classes[i] = id >= 0 && static_cast<size_t>(id) < ids.object_class.size() ? ids.object_class[static_cast<size_t>(id)]
                                                                                : bim::ScanClass::kOther;
    labels[i] = static_cast<int32_t>(out.classes[i]);
  }
  return out;
}

}  // namespace asbuilt::synth
