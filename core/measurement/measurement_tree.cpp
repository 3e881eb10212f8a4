#include "core/measurement/measurement_tree.h"

#include <algorithm>

namespace asbuilt {

LineId MakeLineId(int a, int b) { return a < b ? LineId{a, b} : LineId{b, a}; }

CornerId MakeCornerId(int a, int b, int c) {
  std::array<int, 3> v = {a, b, c};
  std::sort(v.begin(), v.end());
  return {v[0], v[1], v[2]};
}

// Appended, not "{" + std::to_string(...): GCC 12 at -O3 warns -Wrestrict on that.
std::string ToString(const LineId& id) {
  std::string s = "{";
  s += std::to_string(id.i);
  s += ',';
  s += std::to_string(id.j);
  s += '}';
  return s;
}
std::string ToString(const CornerId& id) {
  std::string s = "{";
  s += std::to_string(id.i);
  s += ',';
  s += std::to_string(id.j);
  s += ',';
  s += std::to_string(id.k);
  s += '}';
  return s;
}

int MeasurementTree::AddPlane(PlaneNode plane) {
  plane.id = static_cast<int>(planes_.size());
  plane.lines.clear();
  planes_.push_back(std::move(plane));
  return planes_.back().id;
}

Status MeasurementTree::AddLine(LineNode line) {
  if (line.id.i >= line.id.j || !FindPlane(line.id.i) || !FindPlane(line.id.j)) {
    return MakeError(ErrorCode::kInvalidArgument, "measurement tree: line " + ToString(line.id) + " needs two known planes");
  }
  if (FindLine(line.id)) return MakeError(ErrorCode::kInvalidArgument, "measurement tree: line " + ToString(line.id) + " exists");
  line.corners.clear();
  FindPlane(line.id.i)->lines.push_back(line.id);
  FindPlane(line.id.j)->lines.push_back(line.id);
  lines_.push_back(std::move(line));
  return Status::Ok();
}

Status MeasurementTree::AddCorner(CornerNode corner) {
  const CornerId& c = corner.id;
  const LineId parents[3] = {{c.i, c.j}, {c.i, c.k}, {c.j, c.k}};
  for (const LineId& l : parents) {
    if (!FindLine(l)) {
      return MakeError(ErrorCode::kInvalidArgument,
                       "measurement tree: corner " + ToString(c) + " needs line " + ToString(l));
    }
  }
  if (FindCorner(c)) return MakeError(ErrorCode::kInvalidArgument, "measurement tree: corner " + ToString(c) + " exists");
  for (const LineId& l : parents) {
    LineNode* line = FindLine(l);
    line->corners.push_back(c);
    // Keep the children ordered along the line.
    std::sort(line->corners.begin(), line->corners.end(), [&](const CornerId& a, const CornerId& b) {
      const auto* ca = a == c ? &corner : FindCorner(a);
      const auto* cb = b == c ? &corner : FindCorner(b);
      return line->direction.dot(ca->position - line->point) < line->direction.dot(cb->position - line->point);
    });
  }
  corners_.push_back(std::move(corner));
  return Status::Ok();
}

const PlaneNode* MeasurementTree::FindPlane(int id) const {
  return id >= 0 && static_cast<size_t>(id) < planes_.size() ? &planes_[static_cast<size_t>(id)] : nullptr;
}
PlaneNode* MeasurementTree::FindPlane(int id) {
  return id >= 0 && static_cast<size_t>(id) < planes_.size() ? &planes_[static_cast<size_t>(id)] : nullptr;
}
const LineNode* MeasurementTree::FindLine(const LineId& id) const {
  auto it = std::find_if(lines_.begin(), lines_.end(), [&](const LineNode& l) { return l.id == id; });
  return it == lines_.end() ? nullptr : &*it;
}
LineNode* MeasurementTree::FindLine(const LineId& id) {
  auto it = std::find_if(lines_.begin(), lines_.end(), [&](const LineNode& l) { return l.id == id; });
  return it == lines_.end() ? nullptr : &*it;
}
const CornerNode* MeasurementTree::FindCorner(const CornerId& id) const {
  auto it = std::find_if(corners_.begin(), corners_.end(), [&](const CornerNode& c) { return c.id == id; });
  return it == corners_.end() ? nullptr : &*it;
}

void MeasurementTree::RemoveCorner(const CornerId& id) {
  for (auto& line : lines_) std::erase(line.corners, id);
  for (auto& edge : edges_) {
    if (edge.start_corner == id) edge.start_corner.reset();
    if (edge.end_corner == id) edge.end_corner.reset();
  }
  std::erase_if(corners_, [&](const CornerNode& c) { return c.id == id; });
}

void MeasurementTree::RemoveLine(const LineId& id) {
  const LineNode* line = FindLine(id);
  if (!line) return;
  const std::vector<CornerId> corners = line->corners;
  for (const CornerId& c : corners) RemoveCorner(c);
  std::erase_if(edges_, [&](const EdgeNode& e) { return e.line == id; });
  for (auto& plane : planes_) std::erase(plane.lines, id);
  std::erase_if(lines_, [&](const LineNode& l) { return l.id == id; });
}

}  // namespace asbuilt
