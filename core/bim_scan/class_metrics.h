// Per-class agreement of predicted and true per-point ScanClass labels, as
// the paper reports its segmentation (precision, recall, IoU per class and
// their mean): TP = points of the class in both, FP = predicted only, FN =
// true only. mIoU averages the IoU of the MEP classes (bim::kMepScanClasses)
// present in the truth; structure is reported on its own (it is what
// registration uses, not a component class). This is the bim_update job's
// "classes" report.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/bim/scan_class.h"
#include "core/common/error.h"

namespace asbuilt::bim_scan {

struct ClassScore {
  bim::ScanClass scan_class = bim::ScanClass::kOther;
  uint64_t true_positives = 0, false_positives = 0, false_negatives = 0;
  uint64_t truth_points = 0;  // TP + FN
  double precision = 0.0;     // TP / (TP + FP); 0 when nothing was predicted
  double recall = 0.0;        // TP / (TP + FN); 0 when the class is not in the truth
  double iou = 0.0;           // TP / (TP + FP + FN)
};

struct ClassMetrics {
  std::vector<ClassScore> classes;  // one per bim::kAllScanClasses, in that order
  double mean_iou = 0.0;            // over the MEP classes present in the truth
  int mean_iou_classes = 0;         // how many classes that mean is over
  double overall_accuracy = 0.0;    // all points, structure included
  uint64_t points = 0;

  const ClassScore& Of(bim::ScanClass c) const;
};

// kInvalidArgument when the lengths differ, kInvalidData for no points or a
// label outside the enum, kDegenerate when the truth has no MEP class.
Result<ClassMetrics> ScoreClasses(std::span<const bim::ScanClass> predicted, std::span<const bim::ScanClass> truth);

}  // namespace asbuilt::bim_scan
