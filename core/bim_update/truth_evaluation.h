// How close a bim_update result is to a generated floor's truth: the
// acceptance measures of issue 7 in one place, for the pipeline test and
// the benchmark (bench/bim_update_bench.cpp).
// - registration: the displacement the found scan_to_design makes at the
//   scanner stations against the true one;
// - matching: of the installed design segments (and fittings), how many got
//   an as-built position, and how many of those lie within 5 cm of the
//   truth (a wrong match lands farther);
// - end points: what the updated model holds for each matched segment
//   (corrected, or the design's when confirmed) against its true as-built
//   ends, mean and median per axis;
// - missing / extra: the truth's missing segments reported missing, its
//   extra segments found as extra;
// - classes: per-class precision / recall / IoU and the mIoU of the
//   preprocessed points (their truth carried in the labels channel).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/bim_scan/class_metrics.h"
#include "core/bim_update/bim_update_result.h"
#include "core/synth/mep_ceiling_scene.h"

namespace asbuilt::bim {

struct TruthEvaluation {
  double registration_error_m = 0.0;  // worst displacement at the stations
  int installed_segments = 0, matched_segments = 0, wrong_segments = 0;
  int installed_fittings = 0, placed_fittings = 0;
  Eigen::Vector3d mean_end_error = Eigen::Vector3d::Zero();    // m per axis, |error|
  Eigen::Vector3d median_end_error = Eigen::Vector3d::Zero();
  double fitting_mean_error_m = 0.0;  // centre distance of placed fittings
  int missing_truth = 0, missing_reported = 0, missing_reported_wrongly = 0;
  int extra_truth = 0, extra_found = 0;
  bim_scan::ClassMetrics classes;
  std::vector<std::string> unmatched;  // GUIDs of installed segments with no as-built position
  std::vector<std::string> wrong;      // GUIDs of segments placed more than 5 cm from the truth
};

// `result.scan.labels()` must hold the truth classes of its points (set on
// the scan before the run; the voxel grid keeps each voxel's majority).
TruthEvaluation EvaluateAgainstTruth(const BimUpdateResult& result, const synth::MepCeilingScene& scene);

}  // namespace asbuilt::bim
