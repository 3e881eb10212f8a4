#include "core/bim_scan/class_metrics.h"

#include <array>
#include <string>

namespace asbuilt::bim_scan {

namespace {

constexpr size_t kClasses = std::size(bim::kAllScanClasses);

double Ratio(uint64_t num, uint64_t den) {
  return den == 0 ? 0.0 : static_cast<double>(num) / static_cast<double>(den);
}

bool IsMep(bim::ScanClass c) {
  for (const bim::ScanClass m : bim::kMepScanClasses) {
    if (m == c) return true;
  }
  return false;
}

}  // namespace

const ClassScore& ClassMetrics::Of(bim::ScanClass c) const { return classes[static_cast<size_t>(c)]; }

Result<ClassMetrics> ScoreClasses(std::span<const bim::ScanClass> predicted, std::span<const bim::ScanClass> truth) {
  if (predicted.size() != truth.size()) {
    return MakeError(ErrorCode::kInvalidArgument, "class metrics: " + std::to_string(predicted.size()) +
                                                      " predicted labels for " + std::to_string(truth.size()) +
                                                      " true ones");
  }
  if (truth.empty()) return MakeError(ErrorCode::kInvalidData, "class metrics: no points");
  std::array<uint64_t, kClasses> tp{}, fp{}, fn{};
  uint64_t correct = 0;
  for (size_t i = 0; i < truth.size(); ++i) {
    const auto p = static_cast<size_t>(predicted[i]), t = static_cast<size_t>(truth[i]);
    if (p >= kClasses || t >= kClasses) {
      return MakeError(ErrorCode::kInvalidData, "class metrics: point " + std::to_string(i) +
                                                    " has a label outside the scan classes");
    }
    if (p == t) {
      ++tp[t];
      ++correct;
    } else {
      ++fp[p];
      ++fn[t];
    }
  }
  ClassMetrics m;
  m.points = truth.size();
  m.overall_accuracy = Ratio(correct, truth.size());
  double sum = 0.0;
  for (size_t c = 0; c < kClasses; ++c) {
    ClassScore s;
    s.scan_class = bim::kAllScanClasses[c];
    s.true_positives = tp[c];
    s.false_positives = fp[c];
    s.false_negatives = fn[c];
    s.truth_points = tp[c] + fn[c];
    s.precision = Ratio(tp[c], tp[c] + fp[c]);
    s.recall = Ratio(tp[c], tp[c] + fn[c]);
    s.iou = Ratio(tp[c], tp[c] + fp[c] + fn[c]);
    if (IsMep(s.scan_class) && s.truth_points > 0) {
      sum += s.iou;
      ++m.mean_iou_classes;
    }
    m.classes.push_back(s);
  }
  if (m.mean_iou_classes == 0) {
    return MakeError(ErrorCode::kDegenerate, "class metrics: the truth has no MEP class (only structure)");
  }
  m.mean_iou = sum / m.mean_iou_classes;
  return m;
}

}  // namespace asbuilt::bim_scan
