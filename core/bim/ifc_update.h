// What bim_update changes in the design IFC: one entry per design component
// it has a verdict on, plus the as-built components the design lacks. The
// updater (ifc_update_writer.h) applies these to the original file and
// keeps every other entity as it was.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "core/bim/design_model.h"

namespace asbuilt::bim {

enum class UpdateStatus : uint8_t {
  kConfirmed,  // matched; as built within tolerance of the design: geometry kept
  kCorrected,  // matched; placement / length / size rewritten to the as-built values
  kMissing,    // in the design, not found in the scan: kept, flagged
  kExtra,      // found in the scan, not in the design: added, flagged
};

inline const char* UpdateStatusName(UpdateStatus s) {
  switch (s) {
    case UpdateStatus::kConfirmed: return "confirmed";
    case UpdateStatus::kCorrected: return "corrected";
    case UpdateStatus::kMissing: return "missing";
    case UpdateStatus::kExtra: return "extra";
  }
  return "missing";
}

struct ComponentUpdate {
  UpdateStatus status = UpdateStatus::kConfirmed;
  int64_t design_step_id = 0;  // the design element's #id; 0 for kExtra
  std::string guid;            // design GUID; for kExtra a new one chosen by the caller
  DesignKind kind = DesignKind::kPipeSegment;
  FittingKind fitting = FittingKind::kNone;
  // As-built geometry, global metres in the design's frame (kCorrected,
  // kExtra). Segments: axis start/end; fittings: start = end = centre.
  Eigen::Vector3d start = Eigen::Vector3d::Zero();
  Eigen::Vector3d end = Eigen::Vector3d::Zero();
  DesignSection section;
  Eigen::Vector3d width_axis = Eigen::Vector3d::Zero();  // rectangular ducts
  double deviation = 0.0;   // m, largest end-point distance design -> as built
  double confidence = 0.0;  // [0, 1] match confidence
};

}  // namespace asbuilt::bim
