// The "measurement tree" of the paper (section 2.4.1): a component (root)
// whose children are its planes (ID n), whose children are the lines where
// two adjacent planes meet (ID {i, j}, i < j, a child of both planes), whose
// children are the corners where three planes meet (ID {i, j, k}, a child of
// the lines {i, j}, {i, k} and {j, k}). Each line also carries the real
// edges on it: segments between two of its corners, or, where a corner is
// missing (an unseen bottom face), bounded by where the planes' points end
// and marked open.
//
// Geometry is in the component's local frame (global = origin + local).
#pragma once

#include <Eigen/Core>
#include <array>
#include <compare>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/common/error.h"
#include "core/segmentation/plane_fit.h"

namespace asbuilt {

struct LineId {
  int i = 0, j = 0;  // i < j
  auto operator<=>(const LineId&) const = default;
};
struct CornerId {
  int i = 0, j = 0, k = 0;  // i < j < k
  auto operator<=>(const CornerId&) const = default;
};
LineId MakeLineId(int a, int b);
CornerId MakeCornerId(int a, int b, int c);
std::string ToString(const LineId& id);    // "{1,4}"
std::string ToString(const CornerId& id);  // "{1,4,7}"

struct PlaneNode {
  int id = 0;
  std::vector<uint32_t> points;   // the fit's points (indices into the component cloud), ascending
  std::vector<uint32_t> support;  // points on the plane incl. those near its edges, ascending
  PlaneFit plane;                 // normal pointing out of the solid
  double area = 0.0;              // m^2 covered by the support (holes excluded)
  std::vector<LineId> lines;      // children
};

struct LineNode {
  LineId id;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();      // the infinite line: point + t * direction
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();  // unit
  double support_begin = 0.0, support_end = 0.0;  // t range where points of both planes lie near it
  bool reentrant = false;         // concave edge (interior angle over 180 degrees)
  double interior_angle_deg = 0.0;
  std::vector<CornerId> corners;  // children, ascending along the line
};

struct CornerNode {
  CornerId id;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
};

// A real edge: the part of a line between two corners, or, open, between a
// corner (or nothing) and the end of the planes' points.
struct EdgeNode {
  LineId line;
  Eigen::Vector3d start = Eigen::Vector3d::Zero(), end = Eigen::Vector3d::Zero();
  std::optional<CornerId> start_corner, end_corner;
  double start_t = 0.0, end_t = 0.0;  // along the line
  bool open() const { return !start_corner || !end_corner; }
  double length() const { return (end - start).norm(); }
};

class MeasurementTree {
 public:
  MeasurementTree() = default;
  explicit MeasurementTree(const Eigen::Vector3d& origin) : origin_(origin) {}

  const Eigen::Vector3d& origin() const { return origin_; }
  Eigen::Vector3d Global(const Eigen::Vector3d& local) const { return origin_ + local; }

  const std::vector<PlaneNode>& planes() const { return planes_; }
  const std::vector<LineNode>& lines() const { return lines_; }
  const std::vector<CornerNode>& corners() const { return corners_; }
  const std::vector<EdgeNode>& edges() const { return edges_; }
  std::vector<EdgeNode>& edges() { return edges_; }

  // Create: the new node's ID is the next integer (planes) or its parents'.
  int AddPlane(PlaneNode plane);
  // kInvalidArgument for an unknown plane or an existing line.
  Status AddLine(LineNode line);
  // kInvalidArgument unless the three lines exist and the corner does not.
  Status AddCorner(CornerNode corner);
  void AddEdge(EdgeNode edge) { edges_.push_back(std::move(edge)); }

  // Read.
  const PlaneNode* FindPlane(int id) const;
  PlaneNode* FindPlane(int id);
  const LineNode* FindLine(const LineId& id) const;
  LineNode* FindLine(const LineId& id);
  const CornerNode* FindCorner(const CornerId& id) const;

  // Delete: a line takes its corners and edges with it; a corner is removed
  // from its lines and its edges become open.
  void RemoveLine(const LineId& id);
  void RemoveCorner(const CornerId& id);

  // A tree that does not close (open edges, missing faces) says why.
  bool partial() const { return !partial_reasons_.empty(); }
  const std::vector<std::string>& partial_reasons() const { return partial_reasons_; }
  void MarkPartial(std::string reason) { partial_reasons_.push_back(std::move(reason)); }

 private:
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  std::vector<PlaneNode> planes_;
  std::vector<LineNode> lines_;
  std::vector<CornerNode> corners_;
  std::vector<EdgeNode> edges_;
  std::vector<std::string> partial_reasons_;
};

}  // namespace asbuilt
