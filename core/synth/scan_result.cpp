#include "core/synth/scan_result.h"

#include "core/synth/scene.h"

namespace asbuilt::synth {

SceneTruth TruthFor(const Scene& scene, const ScanResult& scan) {
  SceneTruth truth = scene.Truth();
  std::vector<uint64_t> counts(truth.objects.size(), 0);
  for (int32_t id : scan.cloud.object_ids()) {
    if (id >= 0 && static_cast<size_t>(id) < counts.size()) ++counts[static_cast<size_t>(id)];
  }
  for (size_t i = 0; i < truth.objects.size(); ++i) truth.objects[i].point_count = counts[i];
  truth.acquisition = scan.acquisition;
  return truth;
}

}  // namespace asbuilt::synth
