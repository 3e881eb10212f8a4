// The as-designed MEP model that bim_update works on: what the IFC reader
// (ifc_design_reader.h) interprets out of an IFC2X3 / IFC4 file, and what
// the synthetic MEP ceiling generator reports as its design truth.
//
// Plain data, global coordinates in metres (the file's length unit and
// every placement already applied; a georeferenced model keeps its large
// coordinates here as doubles). Each element remembers the STEP instance
// it came from, so the updater can rewrite exactly that entity and keep
// everything else byte for byte.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace asbuilt::bim {

enum class DesignKind : uint8_t {
  kPipeSegment,   // IfcPipeSegment, IFC2X3 IfcFlowSegment typed as a pipe
  kPipeFitting,   // IfcPipeFitting, IFC2X3 IfcFlowFitting typed as a pipe fitting
  kDuctSegment,   // IfcDuctSegment (IFC2X3: IfcFlowSegment with an IfcDuctSegmentType)
  kDuctFitting,   // IfcDuctFitting (IFC2X3: IfcFlowFitting with an IfcDuctFittingType)
};

enum class FittingKind : uint8_t {
  kNone,     // a segment
  kElbow,    // bend (PredefinedType BEND), horizontal or vertical
  kTee,      // junction with three ports
  kReducer,  // transition between two sizes
  kOther,    // cross, cap, valve-like or undeclared fittings
};

enum class SectionShape : uint8_t { kUnknown, kRound, kRectangular };

struct DesignSection {
  SectionShape shape = SectionShape::kUnknown;
  double radius = 0.0;  // m, outside radius of a round section
  double width = 0.0;   // m, rectangular: along the section's horizontal axis
  double height = 0.0;  // m, rectangular: along the section's vertical axis
};

struct DesignPort {
  int64_t step_id = 0;                    // #id of the IfcDistributionPort
  std::string name;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // global, m
  Eigen::Vector3d direction = Eigen::Vector3d::Zero(); // outward flow axis where known, else zero
};

struct DesignComponent {
  int64_t step_id = 0;      // #id of the element's entity
  std::string guid;         // IfcRoot.GlobalId (22 characters)
  std::string name;         // IfcRoot.Name (may be empty)
  std::string ifc_type;     // entity name as in the file, upper case ("IFCFLOWSEGMENT")
  DesignKind kind = DesignKind::kPipeSegment;
  FittingKind fitting = FittingKind::kNone;
  DesignSection section;    // main (largest) section
  DesignSection section2;   // reducer's small end / tee's branch; kUnknown otherwise
  // Segments: the axis from start to end (global). Fittings: start = end =
  // the fitting's centre (for an elbow the intersection of its port axes).
  Eigen::Vector3d start = Eigen::Vector3d::Zero();
  Eigen::Vector3d end = Eigen::Vector3d::Zero();
  double bend_radius = 0.0;  // elbows: centre-line bend radius where the file gives it, else 0
  double bend_angle = 0.0;   // elbows: radians where known, else 0
  std::vector<DesignPort> ports;
};

enum class ConnectionSource : uint8_t {
  kPorts,     // IfcRelConnectsPorts between ports of the two elements
  kGeometry,  // inferred: segment/fitting ends within a tolerance (no or partial ports)
};

struct DesignConnection {
  int a = 0;  // indices into DesignModel::components
  int b = 0;
  ConnectionSource source = ConnectionSource::kPorts;
  int64_t rel_step_id = 0;  // #id of the IfcRelConnectsPorts, 0 when inferred
};

enum class StructureKind : uint8_t { kWall, kColumn, kBeam, kSlab, kOther };

// A wall, column, beam or slab as an oriented box (enough to sample the
// surfaces a scanner sees for registration).
struct StructuralElement {
  int64_t step_id = 0;
  std::string guid;
  StructureKind kind = StructureKind::kWall;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();   // global, m
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity(); // columns: the box's unit axes
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();
};

struct DesignModel {
  std::string schema;              // "IFC2X3" or "IFC4" (as the file's FILE_SCHEMA says)
  double length_unit_m = 1.0;      // the file's length unit in metres (0.001 for mm)
  std::vector<DesignComponent> components;
  std::vector<DesignConnection> connections;
  std::vector<StructuralElement> structure;
  // How connections were found: all from ports, all geometric, or mixed
  // (partial port connections completed geometrically). Human-readable
  // notes for the report ("12 of 14 fittings have no connected ports:
  // adjacency inferred from segment ends within 5 mm").
  std::vector<std::string> notes;
};

}  // namespace asbuilt::bim
