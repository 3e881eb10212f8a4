// Registration of a scan to its design model (bim_update, issue 7 step 2):
// the structure (walls, columns, beams, slabs) is built as designed, so the
// design's structure surfaces are the reference; the MEP components, which
// are what bim_update measures, lie within ~15 cm of their design and only
// help the coarse step break the symmetry of walls and column grids.
//
//   coarse: FPFH features on voxelised clouds (scan; design structure + MEP
//           samples), then Fast Global Registration (mutual + tuple-tested
//           correspondences, Geman-McClure with graduated non-convexity) or
//           RANSAC with prerejection (PCL);
//   start:  the coarse pose, FGR's wider non-convexity levels and the
//           coarse pose's half-turn twins each get an ICP trial on a subset;
//           the one ending with the most structure inliers is kept;
//   fine:   point-to-plane ICP of the scan onto the structure only, scan
//           points without a structure partner within the correspondence
//           distance trimmed, the distance halved stage by stage.
//
// Everything runs in local frames with double origins (the scan's centroid,
// the design's centre), so georeferenced coordinates keep their millimetres;
// the result maps global scan coordinates to global design coordinates.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/bim/design_model.h"
#include "core/cloud/point_cloud.h"
#include "core/common/error.h"
#include "core/common/progress.h"

namespace asbuilt::registration {

// As the proto's RegistrationMode.
enum class RegistrationMode : uint8_t {
  kFgrIcp,     // FPFH + fast global registration, then point-to-plane ICP (default)
  kRansacIcp,  // FPFH + RANSAC with prerejection, then ICP
  kIcpOnly,    // the scan is roughly registered already (initial_scan_to_design)
  kNone,       // the scan is in the design's frame: identity, evaluated only
};
std::string_view RegistrationModeName(RegistrationMode mode);  // "fgr_icp", "ransac_icp", "icp_only", "none"

// Mirrors RegistrationParams; a 0 means the default written beside it.
struct RegistrationOptions {
  RegistrationMode mode = RegistrationMode::kFgrIcp;

  // Coarse step.
  double feature_voxel_size = 0.0;   // m; 0 = derived from the data: 0.05 m, coarser until the scan's
                                     // voxels and the design's surface cells are at most max_feature_points
  size_t max_feature_points = 20000; // [100, 10'000'000]
  double normal_radius = 0.0;        // m; 0 = 2 x feature voxel
  double feature_radius = 0.0;       // m; FPFH radius; 0 = 5 x feature voxel
  double max_correspondence_distance = 0.0;  // m; global step; 0 = 1.5 x feature voxel
  uint32_t global_iterations = 0;    // 0 = 64 (FGR) or 100000 (RANSAC); ..10'000'000
  bool coarse_with_mep = true;       // add the design's MEP samples to the coarse target
  double fgr_tuple_scale = 0.95;     // FGR tuple test tau, (0, 1)
  size_t fgr_max_tuples = 1000;      // FGR tuples kept, [1, 1'000'000]

  // Fine step (structure only).
  double icp_max_correspondence_distance = 0.0;  // m; first ICP stage; 0 = 0.3
  double icp_min_correspondence_distance = 0.02; // m; last ICP stage (inlier distance of the final RMSE)
  uint32_t icp_max_iterations = 0;   // per stage; 0 = 50; range 1..10000
  double icp_relative_rmse = 0.0;    // convergence of a stage; 0 = 1e-6; range (0, 1)
  double icp_voxel_size = 0.04;      // m; scan down-sampling for ICP, [0.001, 1]
  double design_spacing = 0.05;      // m; structure samples for ICP (exact normals), [0.001, 1]
  size_t max_icp_points = 400000;    // scan voxels kept for ICP (evenly strided beyond)

  // ICP_ONLY's start (global scan -> global design); NONE ignores it.
  Eigen::Isometry3d initial_scan_to_design = Eigen::Isometry3d::Identity();
  // Below this share of the ICP points within the last ICP distance of the
  // structure, the scan does not overlap the design (kFailedPrecondition).
  double min_overlap_fraction = 0.1;  // [0, 1]
  uint64_t seed = 1;                  // tuple test / RANSAC sampling
  int threads = 0;                    // 0 = all cores
};

struct RegistrationStep {
  std::string method;          // "fgr (fpfh)", "ransac prerejective (fpfh)", "point-to-plane icp", ...
  double rmse = 0.0;           // m, point-to-plane RMS of the scan's ICP points onto the structure (inliers)
  double fitness = 0.0;        // inliers / ICP points, at `distance`
  size_t correspondences = 0;  // inliers at `distance`
  double distance = 0.0;       // m, the correspondence distance of rmse and fitness
  int iterations = 0;
  double seconds = 0.0;        // coarse: features, global step and the ICP trials of the candidate starts
};

struct RegistrationReport {
  Eigen::Isometry3d scan_to_design = Eigen::Isometry3d::Identity();  // global scan -> global design
  Eigen::Isometry3d coarse_scan_to_design = Eigen::Isometry3d::Identity();  // the same after the coarse step
  RegistrationMode mode = RegistrationMode::kFgrIcp;
  std::string method;           // e.g. "fgr+icp"
  RegistrationStep coarse;      // after FGR / RANSAC / the initial pose
  RegistrationStep fine;        // after ICP (equal to coarse for NONE)
  // Coarse details.
  double feature_voxel_size = 0.0;
  size_t scan_feature_points = 0;
  size_t design_feature_points = 0;
  size_t feature_matches = 0;   // mutual FPFH matches (FGR)
  size_t tuple_matches = 0;     // after the tuple test (FGR)
  size_t global_inliers = 0;    // FGR: matches within the global distance; RANSAC: its inliers
  // Data used.
  size_t scan_points = 0;       // finite scan points
  size_t skipped_non_finite = 0;
  size_t icp_points = 0;        // scan voxels in ICP
  size_t design_structure_points = 0;
  size_t design_mep_points = 0; // in the coarse target
  double seconds_prepare = 0.0;
  double seconds_features = 0.0;
  double seconds_total = 0.0;
  std::vector<std::string> notes;
};

// Errors: kInvalidArgument naming an absurd option; kInvalidData for an
// empty scan or one without finite points (non-finite points are skipped
// and counted otherwise) or a malformed design element; kFailedPrecondition
// for a design without structure (all modes but NONE) and for a scan that
// does not overlap the design ("scan does not overlap the design: X % of
// points within Y m"); kDegenerate when features or structure cannot fix a
// pose; kCancelled.
Result<RegistrationReport> RegisterScanToDesign(const PointCloud& scan, const bim::DesignModel& design,
                                                const RegistrationOptions& options,
                                                const Progress& progress = {});

}  // namespace asbuilt::registration
