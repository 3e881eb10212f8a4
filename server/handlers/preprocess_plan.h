// PreprocessParams (job_params.proto) -> the core preprocessing options,
// with the proto's "0 = default" rules applied, and the output format.
#pragma once

#include <string>

#include "core/common/error.h"
#include "core/geometry/preprocess_pipeline.h"

namespace asbuilt::v1 {
class PreprocessParams;  // asbuilt/v1/job_params.pb.h
}

namespace asbuilt::handlers {

inline constexpr int kDefaultOutlierK = 20;
inline constexpr double kDefaultOutlierStdRatio = 2.0;
inline constexpr int kDefaultNormalK = 30;

struct PreprocessPlan {
  PreprocessOptions options;
  std::string extension;     // "ply", "las" or "pcd"
  std::string normals_mode;  // "none", "auto", "knn", "radius"
};

// kInvalidArgument naming the field (params.preprocess...) for an enum
// value this server does not know; ranges are job_validation's business
// (and the core functions check theirs again).
Result<PreprocessPlan> PlanPreprocess(const v1::PreprocessParams& params, int threads);

}  // namespace asbuilt::handlers
