#include "core/synth/scene.h"

#include <algorithm>
#include <cassert>

namespace asbuilt::synth {

Scene::Scene(std::string name, uint64_t seed, const Eigen::Vector3d& origin)
    : name_(std::move(name)), seed_(seed), origin_(origin) {}

int32_t Scene::AddObject(ObjectType type, std::string name, Material material, std::string line) {
  assert(!finalized_);
  SceneObject object;
  object.truth.id = static_cast<int32_t>(objects_.size());
  object.truth.type = type;
  object.truth.name = std::move(name);
  object.truth.line = std::move(line);
  object.truth.material = material.name;
  object.material = std::move(material);
  objects_.push_back(std::move(object));
  return objects_.back().truth.id;
}

void Scene::AddSurface(int32_t id, std::shared_ptr<const Surface> surface) {
  assert(!finalized_);
  object(id).surfaces.push_back(std::move(surface));
}

void Scene::Connect(int32_t a, int32_t b) {
  object(a).truth.connected_to.push_back(b);
  object(b).truth.connected_to.push_back(a);
}

void Scene::Finalize() {
  primitives_.clear();
  std::vector<Eigen::AlignedBox3d> boxes;
  bounds_.setEmpty();
  for (auto& obj : objects_) {
    obj.truth.bounds = Bounds3d{};
    for (size_t i = 0; i < obj.surfaces.size(); ++i) {
      const Eigen::AlignedBox3d box = obj.surfaces[i]->Bounds();
      primitives_.push_back({obj.surfaces[i].get(), obj.truth.id, static_cast<int>(i)});
      boxes.push_back(box);
      bounds_.extend(box);
      obj.truth.bounds.Extend(box.min());
      obj.truth.bounds.Extend(box.max());
    }
  }
  bvh_.Build(boxes);
  finalized_ = true;
}

std::optional<SceneHit> Scene::Intersect(const Ray& ray) const {
  assert(finalized_);
  std::optional<SceneHit> best;
  bvh_.Traverse(ray, [&](uint32_t index, double& t_max) {
    const Primitive& p = primitives_[index];
    Ray clipped = ray;
    clipped.t_max = t_max;
    if (auto hit = p.surface->Intersect(clipped)) {
      t_max = hit->t;
      best = SceneHit{hit->t, hit->normal, p.object, p.index, hit->part};
    }
    return false;
  });
  return best;
}

bool Scene::Occluded(const Ray& ray) const {
  assert(finalized_);
  bool occluded = false;
  bvh_.Traverse(ray, [&](uint32_t index, double& t_max) {
    Ray clipped = ray;
    clipped.t_max = t_max;
    occluded = primitives_[index].surface->Intersect(clipped).has_value();
    return occluded;
  });
  return occluded;
}

namespace {
void ShiftBounds(Bounds3d& b, const Eigen::Vector3d& o) {
  if (b.empty()) return;
  b.min += o;
  b.max += o;
}

ObjectTruth ToGlobal(ObjectTruth t, const Eigen::Vector3d& o) {
  ShiftBounds(t.bounds, o);
  if (t.cylinder) t.cylinder->axis_point += o;
  if (t.elbow) {
    t.elbow->centre += o;
    t.elbow->start_point += o;
    t.elbow->end_point += o;
  }
  if (t.tee) {
    t.tee->run.axis_point += o;
    t.tee->branch.axis_point += o;
  }
  if (t.reducer) t.reducer->axis_point += o;
  if (t.flange) t.flange->axis_point += o;
  if (t.prism) t.prism->base += o;
  for (auto& f : t.faces) {
    f.d -= f.normal.dot(o);
    for (auto& v : f.vertices) v += o;
  }
  for (auto& e : t.edges) {
    e.start += o;
    e.end += o;
  }
  for (auto& c : t.corners) c.position += o;
  return t;
}
}  // namespace

SceneTruth Scene::Truth() const {
  SceneTruth truth;
  truth.scene = name_;
  truth.seed = seed_;
  truth.origin = origin_;
  truth.ground_z = origin_.z() + ground_z_;
  for (const auto& obj : objects_) truth.objects.push_back(ToGlobal(obj.truth, origin_));
  return truth;
}

}  // namespace asbuilt::synth
