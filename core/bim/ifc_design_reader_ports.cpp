#include "core/bim/ifc_design_reader_ports.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <utility>

namespace asbuilt::bim {
namespace {

constexpr double kPortSpread = 1e-3;  // m: ports closer than this all sit at one point

Status AddPort(const IfcModelView& view, int64_t port, ReaderComponent& rc) {
  for (const DesignPort& p : rc.c.ports)
    if (p.step_id == port) return Status::Ok();  // listed by both IfcRelNests and IfcRelConnectsPortToElement
  Result<const Args*> a = view.Get(port);
  if (!a.ok()) return a.error();
  DesignPort p;
  p.step_id = port;
  if ((*a)->size() > 2) p.name = (*a)->at(2).Text().value_or("");
  p.position = rc.c.start;  // without a placement: the element's own origin
  if ((*a)->size() > 5 && (*a)->at(5).Ref()) {
    Result<Eigen::Affine3d> placed = view.ObjectPlacement(*(*a)->at(5).Ref());
    if (!placed.ok()) return placed.error();
    p.position = placed->translation();
  }
  rc.c.ports.push_back(std::move(p));
  rc.port_connected.push_back(false);
  return Status::Ok();
}

struct FreeEnd {
  int component = 0;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  bool box = false;        // a fitting hub (no usable ports): any number of connections
  bool free_port = false;  // an unconnected port (not just a body end)
};

double PointBoxDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  return (p - p.cwiseMax(lo).cwiseMin(hi)).norm();
}

bool IsSegment(const DesignComponent& c) {
  return c.kind == DesignKind::kPipeSegment || c.kind == DesignKind::kDuctSegment;
}

// Free ends of one component, and how many more connections it can take.
// Ports spread at the ends: the unconnected ones. Otherwise (no ports, or
// all at one point, as DDS-CAD writes logical flow ports) the body's ends:
// a segment's two axis ends, a fitting's body box.
void CollectFreeEnds(const ReaderComponent& rc, int index, int existing, std::vector<FreeEnd>& ends, int& capacity) {
  const DesignComponent& c = rc.c;
  if (PortsUsable(c)) {
    capacity = 0;
    for (size_t k = 0; k < c.ports.size(); ++k) {
      if (rc.port_connected[k]) continue;
      ends.push_back({index, c.ports[k].position, false, true});
      ++capacity;
    }
    return;
  }
  capacity = IsSegment(c) ? 2 - existing : std::numeric_limits<int>::max();
  if (capacity <= 0) return;
  if (IsSegment(c)) {
    ends.push_back({index, c.start, false, false});
    ends.push_back({index, c.end, false, false});
  } else {
    // A fitting without usable ports is a hub: its body box (or, without a
    // body, its centre) takes any number of ends.
    ends.push_back({index, rc.has_box ? Eigen::Vector3d((rc.box_min + rc.box_max) / 2) : c.start, true, false});
  }
}

}  // namespace

double SectionRadius(const DesignSection& s) {
  if (s.shape == SectionShape::kRound) return s.radius;
  if (s.shape == SectionShape::kRectangular) return std::max(s.width, s.height) / 2;
  return 0.0;
}

bool PortsUsable(const DesignComponent& c) {
  if (c.ports.size() < 2) return false;
  for (const DesignPort& p : c.ports)
    if ((p.position - c.ports[0].position).norm() > kPortSpread) return true;
  return false;
}

Status ReadPorts(const IfcModelView& view, const std::unordered_map<int64_t, int>& index,
                 std::vector<ReaderComponent>& components) {
  const auto component_of = [&](int64_t element) -> ReaderComponent* {
    const auto it = index.find(element);
    return it == index.end() ? nullptr : &components[static_cast<size_t>(it->second)];
  };
  for (int64_t rel : view.file().IdsOfType("IFCRELCONNECTSPORTTOELEMENT")) {
    Result<const Args*> a = view.Get(rel);
    if (!a.ok()) return a.error();
    Result<int64_t> port = view.Ref(rel, **a, 4), element = view.Ref(rel, **a, 5);
    if (!port.ok()) return port.error();
    if (!element.ok()) return element.error();
    if (ReaderComponent* rc = component_of(*element))
      if (Status st = AddPort(view, *port, *rc); !st.ok()) return st;
  }
  for (int64_t rel : view.file().IdsOfType("IFCRELNESTS")) {
    Result<const Args*> a = view.Get(rel);
    if (!a.ok()) return a.error();
    Result<int64_t> host = view.Ref(rel, **a, 4);
    if (!host.ok()) return host.error();
    ReaderComponent* rc = component_of(*host);
    if (rc == nullptr) continue;
    Result<std::vector<int64_t>> nested = view.RefList(rel, **a, 5);
    if (!nested.ok()) return nested.error();
    for (int64_t port : *nested)
      if (view.TypeOf(port) == "IFCDISTRIBUTIONPORT")
        if (Status st = AddPort(view, port, *rc); !st.ok()) return st;
  }
  return Status::Ok();
}

Status ConnectByPorts(const IfcModelView& view, std::vector<ReaderComponent>& components,
                      std::vector<DesignConnection>& out, int& skipped) {
  std::unordered_map<int64_t, std::pair<int, size_t>> owner;  // port -> (component, port index)
  for (size_t i = 0; i < components.size(); ++i)
    for (size_t k = 0; k < components[i].c.ports.size(); ++k)
      owner[components[i].c.ports[k].step_id] = {static_cast<int>(i), k};
  skipped = 0;
  for (int64_t rel : view.file().IdsOfType("IFCRELCONNECTSPORTS")) {
    Result<const Args*> a = view.Get(rel);
    if (!a.ok()) return a.error();
    Result<int64_t> p1 = view.Ref(rel, **a, 4), p2 = view.Ref(rel, **a, 5);
    if (!p1.ok()) return p1.error();
    if (!p2.ok()) return p2.error();
    const auto o1 = owner.find(*p1), o2 = owner.find(*p2);
    if (o1 == owner.end() || o2 == owner.end() || o1->second.first == o2->second.first) {
      ++skipped;  // a terminal, a device, or a port of no pipe element
      continue;
    }
    components[static_cast<size_t>(o1->second.first)].port_connected[o1->second.second] = true;
    components[static_cast<size_t>(o2->second.first)].port_connected[o2->second.second] = true;
    out.push_back({o1->second.first, o2->second.first, ConnectionSource::kPorts, rel});
  }
  return Status::Ok();
}

AdjacencyResult ConnectByAdjacency(const std::vector<ReaderComponent>& components, double min_tolerance,
                                   double radius_fraction, std::vector<DesignConnection>& connections) {
  std::vector<int> degree(components.size(), 0);
  std::set<std::pair<int, int>> linked;
  for (const DesignConnection& c : connections) {
    ++degree[static_cast<size_t>(c.a)];
    ++degree[static_cast<size_t>(c.b)];
    linked.insert(std::minmax(c.a, c.b));
  }
  std::vector<FreeEnd> ends;
  std::vector<int> capacity(components.size(), 0);
  for (size_t i = 0; i < components.size(); ++i)
    CollectFreeEnds(components[i], static_cast<int>(i), degree[i], ends, capacity[i]);

  struct Candidate { double gap; size_t e1, e2; double tolerance; bool hub; };
  std::vector<Candidate> candidates;
  for (size_t i = 0; i < ends.size(); ++i) {
    for (size_t j = i + 1; j < ends.size(); ++j) {
      const FreeEnd& a = ends[i];
      const FreeEnd& b = ends[j];
      if (a.component == b.component || (a.box && b.box)) continue;  // boxes touching say too little
      const ReaderComponent& ca = components[static_cast<size_t>(a.component)];
      const ReaderComponent& cb = components[static_cast<size_t>(b.component)];
      // Two elements whose ports the file describes are connected only
      // where it says so, unless one of the ends is a port left open.
      if (!ca.c.ports.empty() && !cb.c.ports.empty() && !a.free_port && !b.free_port) continue;
      const double r = std::max(std::max(SectionRadius(ca.c.section), SectionRadius(cb.c.section)),
                                std::max(SectionRadius(ca.c.section2), SectionRadius(cb.c.section2)));
      const double tolerance = std::max(min_tolerance, radius_fraction * r);
      const auto hub_gap = [](const Eigen::Vector3d& p, const ReaderComponent& hub) {
        return hub.has_box ? PointBoxDistance(p, hub.box_min, hub.box_max) : (p - hub.c.start).norm();
      };
      double gap = 0;
      if (a.box) gap = hub_gap(b.point, ca);
      else if (b.box) gap = hub_gap(a.point, cb);
      else gap = (a.point - b.point).norm();
      if (gap <= tolerance) candidates.push_back({gap, i, j, tolerance, a.box || b.box});
    }
  }
  // Ends touching a fitting go to the fitting before two segments are
  // joined directly; within each group the closest first.
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& x, const Candidate& y) {
    if (x.hub != y.hub) return x.hub;
    return x.gap != y.gap ? x.gap < y.gap : std::pair(x.e1, x.e2) < std::pair(y.e1, y.e2);
  });
  AdjacencyResult result;
  std::vector<bool> used(ends.size(), false);
  for (const Candidate& cand : candidates) {
    const FreeEnd& a = ends[cand.e1];
    const FreeEnd& b = ends[cand.e2];
    if ((!a.box && used[cand.e1]) || (!b.box && used[cand.e2])) continue;
    const auto key = std::minmax(a.component, b.component);
    if (linked.count(key) != 0) continue;
    if (capacity[static_cast<size_t>(a.component)] <= 0 || capacity[static_cast<size_t>(b.component)] <= 0) continue;
    used[cand.e1] = used[cand.e2] = true;
    --capacity[static_cast<size_t>(a.component)];
    --capacity[static_cast<size_t>(b.component)];
    linked.insert(key);
    connections.push_back({a.component, b.component, ConnectionSource::kGeometry, 0});
    ++result.added;
    result.max_gap_m = std::max(result.max_gap_m, cand.gap);
    result.max_tolerance_m = std::max(result.max_tolerance_m, cand.tolerance);
  }
  return result;
}

}  // namespace asbuilt::bim
