#include "core/bim_scan/instance_components.h"

#include <algorithm>
#include <cmath>

#include "core/bim_scan/duct_pieces.h"
#include "core/bim_scan/pipe_pieces.h"
#include "core/bim_scan/point_labels.h"
#include "core/geometry/kdtree.h"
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
  out.pieces = DetectDuctPieces(cloud, scale, prep->regions.regions, DuctSearch{});
  const std::vector<uint32_t> region = OutsideDucts(cloud, out.pieces, tol);
  if (!progress.Update("components", 0.35)) {
    return MakeError(ErrorCode::kCancelled, "mep extraction: cancelled in an instance");
  }
  const KdTree tree(cloud.positions());
  PipeSearch search{priors.min_pipe_radius, priors.max_pipe_radius, threads};
  auto pipes = DetectPipePieces(cloud, tree, scale, region, search, progress.Sub(0.35, 1.0));
  if (!pipes.ok()) return pipes.error();
  out.pieces.insert(out.pieces.end(), pipes->begin(), pipes->end());
  for (StraightPiece& p : out.pieces) p.instance = instance;
  return out;
}

}  // namespace asbuilt::bim_scan
