// The synthetic scene of an as-built MEP ceiling: every structural element
// as a prism (class structure), every installed component as the surfaces
// of its solid (bim/mep_component_geometry.h: cylinders, tori, cones and box
// prisms) with a reflectance of its material, every hanger box and floor
// clutter as prisms (class other). Local frame (metres from `origin`).
#pragma once

#include <vector>

#include "core/bim/scan_class.h"
#include "core/synth/mep_as_built.h"
#include "core/synth/scene.h"

namespace asbuilt::synth {

struct MepSceneIds {
  std::vector<int32_t> component_object;       // per as-built component; -1 when not installed
  std::vector<bim::ScanClass> object_class;    // per scene object
};

// kInternal when a component has no solid (a layout bug).
Result<Scene> BuildMepScene(const MepLayout& layout, const MepAsBuilt& as_built, const Eigen::Vector3d& origin,
                            uint64_t seed, MepSceneIds& ids);

// The truth class of an MEP component's points.
bim::ScanClass ScanClassOf(const bim::DesignComponent& c);

}  // namespace asbuilt::synth
