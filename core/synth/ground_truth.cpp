#include "core/synth/ground_truth.h"

namespace asbuilt::synth {

const FaceTruth* ObjectTruth::Face(int face_id) const {
  for (const auto& f : faces) {
    if (f.id == face_id) return &f;
  }
  return nullptr;
}

const ObjectTruth* SceneTruth::Object(int32_t id) const {
  for (const auto& o : objects) {
    if (o.id == id) return &o;
  }
  return nullptr;
}

}  // namespace asbuilt::synth
