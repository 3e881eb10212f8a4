#include "core/bim_scan/instance_components.h"

#include <algorithm>
#include <cmath>

#include "core/bim_scan/duct_pieces.h"
#include "core/bim_scan/pipe_pieces.h"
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
    bool on_duct = false;
    for (const StraightPiece& d : ducts) {
      if (OnPieceSurface(d, p, tol)) {
        on_duct = true;
        break;
      }
    }
    if (!on_duct) region.push_back(i);
  }
  return region;
}

InstanceComponents AllOther(size_t n) {
  InstanceComponents out;
  out.labels.point_class.assign(n, bim::ScanClass::kOther);
  return out;
}

}  // namespace

Result<InstanceComponents> ExtractInstance(const PointCloud& scan, std::span<const uint32_t> indices,
                                           const MepPriors& priors, int threads, const Progress& progress) {
  if (indices.size() < kMinInstancePoints) return AllOther(indices.size());
  PointCloud cloud = scan.EmptyLike();
  cloud.positions().reserve(indices.size());
  for (const uint32_t i : indices) cloud.positions().push_back(scan.positions()[i]);

  SurfacePreparationOptions prep_options;
  prep_options.regions.threads = threads;
  prep_options.regions.min_region_size = 30;
  auto prep = PrepareSurfaces(cloud, prep_options, progress.Sub(0.0, 0.3));
  if (!prep.ok()) {
    if (prep.error().code == ErrorCode::kCancelled) return prep.error();
    return AllOther(indices.size());  // too few or degenerate points: nothing to fit
  }
  const CloudScale scale = prep->scale;
  const double tol = std::max(4.0 * scale.noise, 0.006);

  InstanceComponents out;
  out.noise = scale.noise;
  out.pieces = DetectDuctPieces(cloud, scale, prep->regions.regions, DuctSearch{});
  const std::vector<uint32_t> region = OutsideDucts(cloud, out.pieces, tol);
  if (!progress.Update("components", 0.35)) {
    return MakeError(ErrorCode::kCancelled, "mep extraction: cancelled in an instance");
  }
  const KdTree tree(cloud.positions());
  PipeSearch search{priors.min_pipe_radius, priors.max_pipe_radius, threads};
  auto pipes = DetectPipePieces(cloud, tree, scale, region, search, progress.Sub(0.35, 0.95));
  if (!pipes.ok()) return pipes.error();
  out.pieces.insert(out.pieces.end(), pipes->begin(), pipes->end());
  out.junctions = FindJunctions(out.pieces, priors, tol);
  out.labels = LabelInstance(cloud, out.pieces, out.junctions, tol);
  return out;
}

}  // namespace asbuilt::bim_scan
