#include "core/bim_scan/instance_components.h"

#include <algorithm>
#include <cmath>

#include "core/bim_scan/duct_pieces.h"
#include "core/bim_scan/pipe_pieces.h"
#include "core/bim_scan/point_labels.h"
#include "core/bim_scan/sparse_pipes.h"
#include "core/geometry/kdtree.h"
#include "core/segmentation/plane_fit.h"
#include "core/segmentation/surface_preparation.h"

namespace asbuilt::bim_scan {

namespace {

constexpr size_t kMinInstancePoints = 40;

// The instance points no duct took: the cylinder search's region.
std::vector<uint32_t> OutsideDucts(const PointCloud& cloud, const std::vector<StraightPiece>& ducts, double tol) {
  std::vector<uint32_t> region;
  region.reserve(cloud.size());
  for (uint32_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d p = cloud.positions()[i].cast<double>();
    const bool on_duct =
        std::any_of(ducts.begin(), ducts.end(), [&](const StraightPiece& d) { return OnPieceSurface(d, p, tol); });
    if (!on_duct) region.push_back(i);
  }
  return region;
}

// Regions on large planes: flat within the noise and wider than any duct
// face in both directions (3 m x 1.5 m at least).
std::vector<uint8_t> LargePlanes(const PointCloud& cloud, const std::vector<std::vector<uint32_t>>& regions,
                                 double noise, double max_duct_side) {
  std::vector<uint8_t> large(regions.size(), 0);
  const double min_long = std::max(3.0, 1.2 * max_duct_side), min_short = std::max(1.5, 1.2 * max_duct_side);
  for (size_t r = 0; r < regions.size(); ++r) {
    if (regions[r].size() < 1000) continue;
    auto fit = FitPlaneLeastSquares(cloud.positions(), regions[r]);
    if (!fit.ok() || fit->rms > std::max(3.0 * noise, 0.003)) continue;
    large[r] = std::sqrt(12.0 * fit->spread1) >= min_long && std::sqrt(12.0 * fit->spread2) >= min_short;
  }
  return large;
}

}  // namespace

PointCloud InstanceCloud(const PointCloud& scan, std::span<const uint32_t> indices) {
  PointCloud cloud = scan.EmptyLike();
  cloud.positions().reserve(indices.size());
  for (const uint32_t i : indices) cloud.positions().push_back(scan.positions()[i]);
  return cloud;
}

Result<InstancePieces> ExtractInstancePieces(const PointCloud& scan, std::span<const uint32_t> indices, int instance,
                                             const MepPriors& priors, int threads, const Progress& progress) {
  InstancePieces out;
  if (indices.size() < kMinInstancePoints) return out;
  PointCloud cloud = InstanceCloud(scan, indices);
  SurfacePreparationOptions prep_options;
  prep_options.regions.threads = threads;
  prep_options.regions.min_region_size = 30;
  auto prep = PrepareSurfaces(cloud, prep_options, progress.Sub(0.0, 0.3));
  if (!prep.ok()) {
    if (prep.error().code == ErrorCode::kCancelled) return prep.error();
    return out;  // too few or degenerate points: nothing to fit
  }
  const CloudScale scale = prep->scale;
  out.noise = scale.noise;
  const double tol = std::max(4.0 * scale.noise, 0.006);
  const auto& regions = prep->regions.regions;
  const std::vector<uint8_t> large = LargePlanes(cloud, regions, scale.noise, priors.max_duct_side);
  std::vector<std::vector<uint32_t>> faces;
  std::vector<uint8_t> on_structure(cloud.size(), 0);
  for (size_t r = 0; r < regions.size(); ++r) {
    if (!large[r]) {
      faces.push_back(regions[r]);
      continue;
    }
    for (const uint32_t i : regions[r]) {
      on_structure[i] = 1;
      out.structure.push_back(indices[i]);
    }
  }
  out.pieces = DetectDuctPieces(cloud, scale, faces, DuctSearch{priors.min_duct_side, priors.max_duct_side, priors.duct_sections});
  std::vector<uint32_t> region = OutsideDucts(cloud, out.pieces, tol);
  std::erase_if(region, [&](uint32_t i) { return on_structure[i] != 0; });
  if (!progress.Update("components", 0.35)) {
    return MakeError(ErrorCode::kCancelled, "mep extraction: cancelled in an instance");
  }
  const KdTree tree(cloud.positions());
  PipeSearch search{priors.min_pipe_radius, priors.max_pipe_radius, threads};
  auto pipes = DetectPipePieces(cloud, tree, scale, region, search, progress.Sub(0.35, 1.0));
  if (!pipes.ok()) return pipes.error();
  out.pieces.insert(out.pieces.end(), pipes->begin(), pipes->end());
  // What the cylinder detection left: small pipes seen by few points.
  std::erase_if(region, [&](uint32_t i) {
    const Eigen::Vector3d p = cloud.positions()[i].cast<double>();
    return std::any_of(pipes->begin(), pipes->end(), [&](const StraightPiece& q) { return OnPieceSurface(q, p, tol); });
  });
  for (StraightPiece& p : SparsePipePieces(cloud, region, scale, search)) out.pieces.push_back(std::move(p));
  for (StraightPiece& p : out.pieces) p.instance = instance;
  return out;
}

}  // namespace asbuilt::bim_scan
