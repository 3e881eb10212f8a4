// The connectivity half of the IFC reader: ports of every component
// (IfcRelConnectsPortToElement, IfcRelNests), IfcRelConnectsPorts between
// them, and geometric adjacency for free ends. Internal to ifc_design_reader*.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/bim/design_model.h"
#include "core/bim/ifc_design_reader_frames.h"

namespace asbuilt::bim {

// A component while it is being read: the contract's record plus what the
// connectivity needs.
struct ReaderComponent {
  DesignComponent c;
  std::vector<bool> port_connected;  // parallel to c.ports
  Eigen::Vector3d box_min = Eigen::Vector3d::Zero();  // body's global AABB (when has_box)
  Eigen::Vector3d box_max = Eigen::Vector3d::Zero();
  bool has_box = false;
  bool centre_from_revolution = false;  // fittings: corner exact from a revolved body
  bool centre_from_body = false;        // fittings: centre from the body's axes (tee, mitre, reducer)
  bool declared_fitting = false;        // PredefinedType said what it is
  bool section_from_body = false;
};

// Ports per component (positions global). `index` maps element #id -> component.
Status ReadPorts(const IfcModelView& view, const std::unordered_map<int64_t, int>& index,
                 std::vector<ReaderComponent>& components);

// IfcRelConnectsPorts whose two ports belong to two components -> kPorts
// connections (marks those ports connected). Counts the others in `skipped`.
Status ConnectByPorts(const IfcModelView& view, std::vector<ReaderComponent>& components,
                      std::vector<DesignConnection>& out, int& skipped);

struct AdjacencyResult {
  int added = 0;
  double max_tolerance_m = 0.0;
  double max_gap_m = 0.0;
};

// Free ends (unconnected ports; segment ends and fitting bodies of
// components without usable ports) within tolerance -> kGeometry connections,
// closest first, each free end used once.
AdjacencyResult ConnectByAdjacency(const std::vector<ReaderComponent>& components, double min_tolerance,
                                   double radius_fraction, std::vector<DesignConnection>& connections);

// Ports spread out (not all at one point): their positions say where the ends are.
bool PortsUsable(const DesignComponent& c);

double SectionRadius(const DesignSection& s);

}  // namespace asbuilt::bim
