// A synthetic scene: objects made of surface primitives, each with its
// ground truth, in a local frame (metres from origin()), plus the BVH the
// scanner and the photogrammetric sampler cast rays against.
//
// Build it (AddObject/AddSurface), then Finalize() once; after that it is
// read-only and safe to query from many threads.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/synth/bvh.h"
#include "core/synth/ground_truth.h"
#include "core/synth/material.h"
#include "core/synth/surface.h"

namespace asbuilt::synth {

struct SceneObject {
  ObjectTruth truth;  // local frame; Scene::Truth() converts to global
  Material material;
  std::vector<std::shared_ptr<const Surface>> surfaces;
};

struct SceneHit {
  double t = 0.0;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  int32_t object_id = kNoObject;
  int surface = 0;  // index in the object's surfaces
  int part = 0;     // the primitive's part (prism face, cylinder cap...)
};

class Scene {
 public:
  Scene(std::string name, uint64_t seed, const Eigen::Vector3d& origin);

  const std::string& name() const { return name_; }
  uint64_t seed() const { return seed_; }
  const Eigen::Vector3d& origin() const { return origin_; }
  // Height of the ground/floor plane in the local frame.
  double ground_z() const { return ground_z_; }
  void set_ground_z(double z) { ground_z_ = z; }

  // Returns the new object's id (its index in objects()).
  int32_t AddObject(ObjectType type, std::string name, Material material, std::string line = {});
  SceneObject& object(int32_t id) { return objects_[static_cast<size_t>(id)]; }
  const SceneObject& object(int32_t id) const { return objects_[static_cast<size_t>(id)]; }
  const std::vector<SceneObject>& objects() const { return objects_; }
  void AddSurface(int32_t id, std::shared_ptr<const Surface> surface);
  // Records that two objects are joined (both directions).
  void Connect(int32_t a, int32_t b);

  // Builds the BVH and the objects' bounds. Call once, after the last Add.
  void Finalize();
  bool finalized() const { return finalized_; }

  std::optional<SceneHit> Intersect(const Ray& ray) const;
  bool Occluded(const Ray& ray) const;
  Eigen::AlignedBox3d bounds() const { return bounds_; }  // local
  size_t primitive_count() const { return primitives_.size(); }

  // Where a survey would put scanners / cameras (local frame).
  std::vector<Eigen::Vector3d>& default_stations() { return default_stations_; }
  const std::vector<Eigen::Vector3d>& default_stations() const { return default_stations_; }

  // Ground truth in global coordinates (points + origin, plane d shifted).
  SceneTruth Truth() const;

 private:
  struct Primitive {
    const Surface* surface;
    int32_t object;
    int index;
  };

  std::string name_;
  uint64_t seed_;
  Eigen::Vector3d origin_;
  double ground_z_ = 0.0;
  std::vector<SceneObject> objects_;
  std::vector<Primitive> primitives_;
  Bvh bvh_;
  Eigen::AlignedBox3d bounds_;
  bool finalized_ = false;
  std::vector<Eigen::Vector3d> default_stations_;
};

}  // namespace asbuilt::synth
