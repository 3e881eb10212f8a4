// The designed floor of the MEP ceiling generator, in the scene's LOCAL
// frame (metres from MepCeilingOptions::origin; floor at z = 0, x along the
// floor's width, y along its depth): the structure, the MEP runs as design
// components with ports and connections, hangers and floor clutter, and the
// boxes every run occupies (for the as-built deviations' clearance checks).
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "core/bim/design_model.h"

namespace asbuilt::synth {

struct MepRun {
  std::string name;               // "P-02", "D-01"
  bool duct = false;
  std::vector<int> components;    // indices into MepLayout::design.components, in routing order
  std::vector<int> main_line;     // the main's components from its start to its end
};

// A hanger holding one horizontal segment: a threaded rod from the top of a
// pipe, or a trapeze (strut under the duct, a rod each side) for a duct, up
// to the slab soffit or the beam above.
struct MepHanger {
  int component = 0;              // the segment it holds
  double along = 0.0;             // distance from the segment's start
};

struct MepLayout {
  double width = 0.0, depth = 0.0, storey_height = 0.0;
  double beam_depth = 0.45;
  double zone_bottom = 0.0, zone_top = 0.0;  // the band the designed MEP occupies (z)
  // Clear gaps kept while routing, so the as-built shifts cannot make runs
  // touch each other (2 x max shift + 5 cm) or the structure (max shift + 5 cm).
  double run_clearance = 0.35, structure_clearance = 0.2;
  bim::DesignModel design;                   // local frame; structure without hangers
  std::vector<std::string> nominal;          // per component ("NPS 4", "600x300")
  std::vector<double> nominal_diameter_m;    // per component, NaN for ducts
  std::vector<int> component_run;            // per component
  std::vector<Eigen::AlignedBox3d> component_box;  // per component, tight
  std::vector<MepRun> runs;
  std::vector<MepHanger> hangers;
  std::vector<bim::StructuralElement> clutter;     // floor clutter (not designed)
  std::vector<Eigen::AlignedBox3d> obstacles;      // structure boxes (walls, columns, core, beams)
};

// A port at `at` with the outward unit direction `outward`.
bim::DesignPort MakePort(const Eigen::Vector3d& at, const Eigen::Vector3d& outward);

// Moves a component (start, end, ports) by `by`.
void TranslateComponent(bim::DesignComponent& c, const Eigen::Vector3d& by);

// Axis-aligned box of a structural element.
Eigen::AlignedBox3d BoxOf(const bim::StructuralElement& e);
// An axis-aligned structural box from its bounds.
bim::StructuralElement AxisBox(bim::StructureKind kind, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi);

// The ceiling height above (x, y): the slab soffit, or the bottom of a beam
// over that point.
double CeilingAt(const MepLayout& layout, double x, double y);

// The boxes of a hanger holding `segment` (its geometry as given, design or
// as built) at `along` from its start, up to the ceiling: kOther elements.
std::vector<bim::StructuralElement> HangerBoxes(const MepLayout& layout, const bim::DesignComponent& segment,
                                                double along);

}  // namespace asbuilt::synth
