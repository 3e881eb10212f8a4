#include "core/bim/ifc_design_reader.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <optional>
#include <unordered_map>

#include "core/bim/ifc_design_reader_body.h"
#include "core/bim/ifc_design_reader_frames.h"
#include "core/bim/ifc_design_reader_ports.h"

namespace asbuilt::bim {
namespace {

constexpr double kStraightAngle = 10.0 * std::numbers::pi / 180;  // ports closer to in-line than this: not an elbow
constexpr double kSizeRatio = 0.05;                                 // sections differing by more: a reducer

struct Classified {
  DesignKind kind = DesignKind::kPipeSegment;
  bool fitting = false;
};

// What an element is: its own entity (IFC4) or, for IfcFlowSegment /
// IfcFlowFitting, its type object. nullopt: not a pipe or duct.
std::optional<Classified> Classify(const std::string& type, const std::string& type_object) {
  if (type == "IFCPIPESEGMENT") return Classified{DesignKind::kPipeSegment, false};
  if (type == "IFCPIPEFITTING") return Classified{DesignKind::kPipeFitting, true};
  if (type == "IFCDUCTSEGMENT") return Classified{DesignKind::kDuctSegment, false};
  if (type == "IFCDUCTFITTING") return Classified{DesignKind::kDuctFitting, true};
  if (type == "IFCFLOWSEGMENT") {
    if (type_object == "IFCPIPESEGMENTTYPE") return Classified{DesignKind::kPipeSegment, false};
    if (type_object == "IFCDUCTSEGMENTTYPE") return Classified{DesignKind::kDuctSegment, false};
  }
  if (type == "IFCFLOWFITTING") {
    if (type_object == "IFCPIPEFITTINGTYPE") return Classified{DesignKind::kPipeFitting, true};
    if (type_object == "IFCDUCTFITTINGTYPE") return Classified{DesignKind::kDuctFitting, true};
  }
  return std::nullopt;
}

FittingKind FittingFromPredefined(const std::string& predefined, bool& declared) {
  declared = true;
  if (predefined == "BEND") return FittingKind::kElbow;
  if (predefined == "JUNCTION") return FittingKind::kTee;
  if (predefined == "TRANSITION") return FittingKind::kReducer;
  if (predefined == "CONNECTOR" || predefined == "ENTRY" || predefined == "EXIT" || predefined == "OBSTRUCTION")
    return FittingKind::kOther;
  declared = false;  // NOTDEFINED, USERDEFINED, unset: decided from ports and geometry
  return FittingKind::kOther;
}

std::string LastEnum(const Args& a) {
  for (auto it = a.rbegin(); it != a.rend(); ++it)
    if (it->kind == StepValue::Kind::kEnum) return it->text;
  return {};
}

struct TypeLinks {
  std::unordered_map<int64_t, int64_t> type_of;                  // element -> type object
  std::unordered_map<int64_t, std::vector<int64_t>> psets_of;    // element -> property sets
};

Result<TypeLinks> ReadTypeLinks(const IfcModelView& view) {
  TypeLinks links;
  for (int64_t rel : view.file().IdsOfType("IFCRELDEFINESBYTYPE")) {
    Result<const Args*> a = view.Get(rel);
    if (!a.ok()) return a.error();
    Result<std::vector<int64_t>> objects = view.RefList(rel, **a, 4);
    Result<int64_t> type = view.Ref(rel, **a, 5);
    if (!objects.ok()) return objects.error();
    if (!type.ok()) return type.error();
    for (int64_t o : *objects) links.type_of[o] = *type;
  }
  for (int64_t rel : view.file().IdsOfType("IFCRELDEFINESBYPROPERTIES")) {
    Result<const Args*> a = view.Get(rel);
    if (!a.ok()) return a.error();
    Result<std::vector<int64_t>> objects = view.RefList(rel, **a, 4);
    if (!objects.ok()) return objects.error();
    if ((*a)->size() < 6 || !(*a)->at(5).Ref()) continue;
    for (int64_t o : *objects) links.psets_of[o].push_back(*(*a)->at(5).Ref());
  }
  return links;
}

// OuterDiameter (else NominalDiameter) from the element's or its type's
// property sets, in metres; 0 when absent.
double DiameterFromProperties(const IfcModelView& view, const TypeLinks& links, int64_t element) {
  std::vector<int64_t> psets;
  if (const auto it = links.psets_of.find(element); it != links.psets_of.end()) psets = it->second;
  if (const auto t = links.type_of.find(element); t != links.type_of.end()) {
    Result<const Args*> ta = view.Get(t->second);
    if (ta.ok() && (*ta)->size() > 5)
      for (const StepValue& v : (*ta)->at(5).items)
        if (v.Ref()) psets.push_back(*v.Ref());
  }
  double outer = 0, nominal = 0;
  for (int64_t pset : psets) {
    Result<const Args*> pa = view.Get(pset);
    if (!pa.ok() || view.TypeOf(pset) != "IFCPROPERTYSET" || (*pa)->size() < 5) continue;
    for (const StepValue& ref : (*pa)->at(4).items) {
      if (!ref.Ref()) continue;
      Result<const Args*> prop = view.Get(*ref.Ref());
      if (!prop.ok() || (*prop)->size() < 3) continue;
      const std::string name = (*prop)->at(0).Text().value_or("");
      const StepValue& value = (*prop)->at(2);
      std::optional<double> number = value.Number();
      if (!number && value.kind == StepValue::Kind::kList && !value.items.empty()) number = value.items[0].Number();
      if (!number || !(*number > 0)) continue;
      if (name == "OuterDiameter") outer = *number * view.length_unit_m();
      if (name == "NominalDiameter") nominal = *number * view.length_unit_m();
    }
  }
  return outer > 0 ? outer : nominal;
}

struct Pca {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  // columns by decreasing variance
  Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();  // extents in `axes`
};

// Principal axes of points (relative to their centroid, so large map
// coordinates keep their precision) and the extents along them.
Pca PrincipalBox(const std::vector<Eigen::Vector3d>& points) {
  Pca p;
  for (const Eigen::Vector3d& q : points) p.centroid += q;
  p.centroid /= static_cast<double>(points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& q : points) cov += (q - p.centroid) * (q - p.centroid).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  for (int k = 0; k < 3; ++k) p.axes.col(k) = eig.eigenvectors().col(2 - k);
  if (p.axes.determinant() < 0) p.axes.col(2) = -p.axes.col(2);
  p.lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::max());
  p.hi = -p.lo;
  for (const Eigen::Vector3d& q : points) {
    const Eigen::Vector3d l = p.axes.transpose() * (q - p.centroid);
    p.lo = p.lo.cwiseMin(l);
    p.hi = p.hi.cwiseMax(l);
  }
  return p;
}

// A segment from its body's vertices: the principal axis, and round or
// rectangular from how the vertices fill the cross-section's box.
void SegmentFromPoints(const std::vector<Eigen::Vector3d>& points, DesignComponent& c) {
  const Pca p = PrincipalBox(points);
  const Eigen::Vector3d mid = (p.lo + p.hi) / 2;
  const Eigen::Vector3d a = p.axes.col(0);
  c.start = p.centroid + p.axes * Eigen::Vector3d(p.lo.x(), mid.y(), mid.z());
  c.end = p.centroid + p.axes * Eigen::Vector3d(p.hi.x(), mid.y(), mid.z());
  double r_max = 0;
  for (const Eigen::Vector3d& q : points) {
    const Eigen::Vector3d rel = q - c.start;
    r_max = std::max(r_max, (rel - rel.dot(a) * a).norm());
  }
  const double hu = (p.hi.y() - p.lo.y()) / 2, hv = (p.hi.z() - p.lo.z()) / 2;
  // A polygonal circle reaches its circumradius along both cross axes (a
  // 16-gon: >= 0.98 r); a rectangle's corners are beyond both half sides.
  if (std::min(hu, hv) >= 0.85 * r_max) {
    c.section.shape = SectionShape::kRound;
    c.section.radius = r_max;
  } else {
    c.section.shape = SectionShape::kRectangular;
    const bool u_horizontal = std::abs(p.axes.col(1).z()) <= std::abs(p.axes.col(2).z());
    c.section.width = 2 * (u_horizontal ? hu : hv);
    c.section.height = 2 * (u_horizontal ? hv : hu);
  }
}

void BoxOf(const BodyGeometry& body, ReaderComponent& rc) {
  if (body.points.empty()) return;
  rc.box_min = rc.box_max = body.points[0];
  for (const Eigen::Vector3d& q : body.points) {
    rc.box_min = rc.box_min.cwiseMin(q);
    rc.box_max = rc.box_max.cwiseMax(q);
  }
  rc.has_box = true;
}

const BodyExtrusion* MainExtrusion(const BodyGeometry& body) {
  const BodyExtrusion* best = nullptr;
  for (const BodyExtrusion& e : body.extrusions)
    if (best == nullptr || e.area * (e.end - e.start).norm() > best->area * (best->end - best->start).norm()) best = &e;
  return best;
}

void SegmentGeometry(const BodyGeometry& body, ReaderComponent& rc) {
  DesignComponent& c = rc.c;
  if (const BodyExtrusion* e = MainExtrusion(body)) {
    c.start = e->start;
    c.end = e->end;
    c.section = e->section;
  } else if (!body.revolutions.empty()) {
    c.start = body.revolutions[0].start;
    c.end = body.revolutions[0].end;
    c.section = body.revolutions[0].section;
  } else if (body.points.size() >= 4) {
    SegmentFromPoints(body.points, c);
  }
  rc.section_from_body = c.section.shape != SectionShape::kUnknown;
}

std::optional<Eigen::Vector3d> NearestToLines(const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>>& lines,
                                              double& residual);

void FittingGeometry(const BodyGeometry& body, ReaderComponent& rc) {
  DesignComponent& c = rc.c;
  if (!body.revolutions.empty()) {
    const BodyRevolution& r = body.revolutions[0];
    c.start = c.end = r.corner;
    c.section = r.section;
    c.bend_radius = r.bend_radius;
    c.bend_angle = r.angle;
    rc.centre_from_revolution = true;
    rc.section_from_body = c.section.shape != SectionShape::kUnknown;
    if (!rc.declared_fitting) c.fitting = FittingKind::kElbow;
    return;
  }
  if (!body.axisymmetric.empty()) {  // a reducer as a body of revolution
    const BodyAxisymmetric& a = body.axisymmetric[0];
    c.start = c.end = (a.start + a.end) / 2;
    c.section = {SectionShape::kRound, std::max(a.radius_start, a.radius_end), 0, 0};
    const double small = std::min(a.radius_start, a.radius_end);
    if (small < (1 - kSizeRatio) * c.section.radius) c.section2 = {SectionShape::kRound, small, 0, 0};
    rc.section_from_body = c.section.radius > 0;
    rc.centre_from_body = true;
    return;
  }
  if (body.extrusions.size() >= 2) {  // a tee's run and branch, a mitred elbow's legs: both sizes, axes meet
    std::vector<const BodyExtrusion*> by_size;
    for (const BodyExtrusion& e : body.extrusions) by_size.push_back(&e);
    std::sort(by_size.begin(), by_size.end(), [](auto* x, auto* y) { return SectionRadius(x->section) > SectionRadius(y->section); });
    c.section = by_size.front()->section;
    c.section2 = by_size.back()->section;
    rc.section_from_body = c.section.shape != SectionShape::kUnknown;
    std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> axes;
    for (const BodyExtrusion& e : body.extrusions) axes.emplace_back(e.start, (e.end - e.start).normalized());
    double residual = 0;
    if (const std::optional<Eigen::Vector3d> meet = NearestToLines(axes, residual); meet && residual < 1e-6) {
      c.start = c.end = *meet;
      rc.centre_from_body = true;
    }
  } else if (const BodyExtrusion* e = MainExtrusion(body)) {
    c.section = e->section;
    rc.section_from_body = c.section.shape != SectionShape::kUnknown;
    c.start = c.end = (e->start + e->end) / 2;
  }
}

// Least-squares point nearest to lines (point, unit direction); nullopt when
// the lines are (nearly) parallel.
std::optional<Eigen::Vector3d> NearestToLines(const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>>& lines,
                                              double& residual) {
  if (lines.size() < 2) return std::nullopt;
  const Eigen::Vector3d ref = lines[0].first;  // relative, for map-size coordinates
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (const auto& [p, d] : lines) {
    const Eigen::Matrix3d m = Eigen::Matrix3d::Identity() - d * d.transpose();
    A += m;
    b += m * (p - ref);
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(A);
  if (eig.eigenvalues()(0) < 1e-3 * eig.eigenvalues()(2)) return std::nullopt;
  const Eigen::Vector3d x = ref + A.ldlt().solve(b);
  residual = 0;
  for (const auto& [p, d] : lines) {
    const Eigen::Vector3d rel = x - p;
    residual = std::max(residual, (rel - rel.dot(d) * d).norm());
  }
  return x;
}

bool IsSegmentKind(DesignKind k) { return k == DesignKind::kPipeSegment || k == DesignKind::kDuctSegment; }

std::vector<std::vector<int>> Neighbours(size_t n, const std::vector<DesignConnection>& connections) {
  std::vector<std::vector<int>> nb(n);
  for (const DesignConnection& c : connections) {
    nb[static_cast<size_t>(c.a)].push_back(c.b);
    nb[static_cast<size_t>(c.b)].push_back(c.a);
  }
  return nb;
}

// After connectivity: fitting centres from the neighbouring segments' axes,
// undeclared fitting kinds from ports / neighbours, sizes from neighbours.
void CompleteFittings(std::vector<ReaderComponent>& rcs, const std::vector<DesignConnection>& connections) {
  const std::vector<std::vector<int>> nb = Neighbours(rcs.size(), connections);
  for (size_t i = 0; i < rcs.size(); ++i) {
    ReaderComponent& rc = rcs[i];
    DesignComponent& c = rc.c;
    if (IsSegmentKind(c.kind)) continue;
    std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> axes;
    // Sizes from the neighbouring segments (their bodies say them); from
    // neighbouring fittings only when no segment is attached.
    std::vector<DesignSection> sizes, fitting_sizes;
    for (int j : nb[i]) {
      const DesignComponent& n = rcs[static_cast<size_t>(j)].c;
      if (n.section.shape != SectionShape::kUnknown) (IsSegmentKind(n.kind) ? sizes : fitting_sizes).push_back(n.section);
      if (IsSegmentKind(n.kind) && (n.end - n.start).norm() > 1e-6) axes.emplace_back(n.start, (n.end - n.start).normalized());
    }
    if (sizes.empty()) sizes = fitting_sizes;
    double residual = 0;
    const std::optional<Eigen::Vector3d> meet =
        rc.centre_from_revolution || rc.centre_from_body ? std::nullopt : NearestToLines(axes, residual);
    const double r = std::max(SectionRadius(c.section), sizes.empty() ? 0.0 : SectionRadius(sizes[0]));
    if (meet && residual <= 0.5 * r + 0.01) c.start = c.end = *meet;
    if (!rc.section_from_body && !sizes.empty()) {
      std::sort(sizes.begin(), sizes.end(), [](const DesignSection& x, const DesignSection& y) { return SectionRadius(x) > SectionRadius(y); });
      c.section = sizes.front();
      if (SectionRadius(sizes.back()) < (1 - kSizeRatio) * SectionRadius(sizes.front())) c.section2 = sizes.back();
    }
    if (!rc.declared_fitting && !rc.centre_from_revolution) {
      const size_t ends = c.ports.size() >= 2 ? c.ports.size() : nb[i].size();
      if (ends == 3) {
        c.fitting = FittingKind::kTee;
      } else if (ends == 2) {
        const bool bent = axes.size() == 2 && std::abs(axes[0].second.dot(axes[1].second)) < std::cos(kStraightAngle);
        const bool reduces = c.section2.shape != SectionShape::kUnknown;
        c.fitting = bent ? FittingKind::kElbow : reduces ? FittingKind::kReducer : FittingKind::kOther;
      } else {
        c.fitting = FittingKind::kOther;
      }
    }
    // DesignComponent::section2 is a reducer's small end or a tee's branch only.
    if (c.fitting != FittingKind::kTee && c.fitting != FittingKind::kReducer) c.section2 = DesignSection{};
  }
}

// Segment ports point out of the nearer end; fitting ports away from the centre.
void PortDirections(std::vector<ReaderComponent>& rcs) {
  for (ReaderComponent& rc : rcs) {
    DesignComponent& c = rc.c;
    const Eigen::Vector3d axis = c.end - c.start;
    for (DesignPort& p : c.ports) {
      if (IsSegmentKind(c.kind) && axis.norm() > 1e-9) {
        const bool at_end = (p.position - c.end).norm() < (p.position - c.start).norm();
        p.direction = (at_end ? 1.0 : -1.0) * axis.normalized();
      } else if ((p.position - c.start).norm() > 1e-3) {
        p.direction = (p.position - c.start).normalized();
      }
    }
  }
}

std::string Format(const char* pattern, double a, double b = 0, double c = 0) {
  char text[256];
  std::snprintf(text, sizeof text, pattern, a, b, c);
  return text;
}

Status ReadComponents(const IfcModelView& view, const TypeLinks& links, std::vector<ReaderComponent>& out,
                      std::map<std::string, int>& ignored) {
  for (const StepEntity& e : view.file().entities()) {
    if (e.complex) continue;
    if (e.type != "IFCPIPESEGMENT" && e.type != "IFCPIPEFITTING" && e.type != "IFCDUCTSEGMENT" &&
        e.type != "IFCDUCTFITTING" && e.type != "IFCFLOWSEGMENT" && e.type != "IFCFLOWFITTING")
      continue;
    const auto type_it = links.type_of.find(e.id);
    const std::string& type_object = type_it == links.type_of.end() ? std::string() : view.TypeOf(type_it->second);
    const std::optional<Classified> what = Classify(e.type, type_object);
    if (!what) {
      ++ignored[e.type + (type_object.empty() ? std::string(" without a type") : " typed " + type_object)];
      continue;
    }
    Result<const Args*> a = view.Get(e.id);
    if (!a.ok()) return a.error();
    ReaderComponent rc;
    DesignComponent& c = rc.c;
    c.step_id = e.id;
    c.ifc_type = e.type;
    c.kind = what->kind;
    c.guid = (*a)->empty() ? "" : (*a)->at(0).Text().value_or("");
    c.name = (*a)->size() > 2 ? (*a)->at(2).Text().value_or("") : "";
    Eigen::Affine3d placement = Eigen::Affine3d::Identity();
    if ((*a)->size() > 5 && (*a)->at(5).Ref()) {
      Result<Eigen::Affine3d> p = view.ObjectPlacement(*(*a)->at(5).Ref());
      if (!p.ok()) return p.error();
      placement = *p;
    }
    c.start = c.end = placement.translation();
    if (what->fitting) {
      std::string predefined = (*a)->size() > 8 ? LastEnum(**a) : "";
      if ((predefined.empty() || predefined == "NOTDEFINED" || predefined == "USERDEFINED") && type_it != links.type_of.end()) {
        Result<const Args*> ta = view.Get(type_it->second);
        if (ta.ok()) predefined = LastEnum(**ta);
      }
      c.fitting = FittingFromPredefined(predefined, rc.declared_fitting);
    }
    if ((*a)->size() > 6 && (*a)->at(6).Ref()) {
      Result<BodyGeometry> body = ReadBody(view, *(*a)->at(6).Ref(), placement);
      if (!body.ok()) return body.error();
      if (what->fitting) FittingGeometry(*body, rc);
      else SegmentGeometry(*body, rc);
      BoxOf(*body, rc);
    }
    if (c.section.shape == SectionShape::kUnknown) {
      const double d = DiameterFromProperties(view, links, e.id);
      if (d > 0) {
        c.section.shape = SectionShape::kRound;
        c.section.radius = d / 2;
      }
    }
    out.push_back(std::move(rc));
  }
  return Status::Ok();
}

// Segments without usable body geometry but with two spread ports: the
// ports are the axis ends. Fittings with spread ports: their mean is the
// first guess of the centre (CompleteFittings refines it from the axes).
void GeometryFromPorts(std::vector<ReaderComponent>& rcs, int& from_ports) {
  from_ports = 0;
  for (ReaderComponent& rc : rcs) {
    DesignComponent& c = rc.c;
    if (!IsSegmentKind(c.kind) && !rc.centre_from_revolution && !rc.centre_from_body && PortsUsable(c)) {
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (const DesignPort& p : c.ports) mean += p.position - c.ports[0].position;
      c.start = c.end = c.ports[0].position + mean / static_cast<double>(c.ports.size());
    }
    if (!IsSegmentKind(c.kind) || (c.end - c.start).norm() > 0 || c.ports.size() != 2 || !PortsUsable(c)) continue;
    c.start = c.ports[0].position;
    c.end = c.ports[1].position;
    ++from_ports;
  }
}

StructureKind StructureKindOf(const std::string& type) {
  if (type.starts_with("IFCWALL")) return StructureKind::kWall;
  if (type.starts_with("IFCCOLUMN")) return StructureKind::kColumn;
  if (type.starts_with("IFCBEAM")) return StructureKind::kBeam;
  if (type.starts_with("IFCSLAB")) return StructureKind::kSlab;
  return StructureKind::kOther;
}

Status ReadStructure(const IfcModelView& view, bool coverings, std::vector<StructuralElement>& out) {
  for (const StepEntity& e : view.file().entities()) {
    const bool wanted = e.type == "IFCWALL" || e.type == "IFCWALLSTANDARDCASE" || e.type == "IFCWALLELEMENTEDCASE" ||
                        e.type == "IFCCOLUMN" || e.type == "IFCCOLUMNSTANDARDCASE" || e.type == "IFCBEAM" ||
                        e.type == "IFCBEAMSTANDARDCASE" || e.type == "IFCSLAB" || e.type == "IFCSLABSTANDARDCASE" ||
                        (coverings && e.type == "IFCCOVERING");
    if (!wanted) continue;
    Result<const Args*> a = view.Get(e.id);
    if (!a.ok()) return a.error();
    if ((*a)->size() < 7 || !(*a)->at(6).Ref()) continue;
    Eigen::Affine3d placement = Eigen::Affine3d::Identity();
    if ((*a)->at(5).Ref()) {
      Result<Eigen::Affine3d> p = view.ObjectPlacement(*(*a)->at(5).Ref());
      if (!p.ok()) return p.error();
      placement = *p;
    }
    Result<BodyGeometry> body = ReadBody(view, *(*a)->at(6).Ref(), placement);
    if (!body.ok()) return body.error();
    if (body->points.size() < 4) continue;
    StructuralElement s;
    s.step_id = e.id;
    s.guid = (*a)->at(0).Text().value_or("");
    s.kind = StructureKindOf(e.type);
    const BodyExtrusion* ex = body->extrusions.size() == 1 ? &body->extrusions[0] : nullptr;
    if (ex != nullptr && ex->section.shape == SectionShape::kRectangular) {
      // Exact box: the rectangle's axes and the extrusion direction.
      const Eigen::Vector3d along = ex->end - ex->start;
      s.axes.col(0) = ex->width_axis;
      s.axes.col(2) = along.normalized();
      s.axes.col(1) = s.axes.col(2).cross(s.axes.col(0)).normalized();
      s.centre = (ex->start + ex->end) / 2;
      s.half_extents = Eigen::Vector3d(ex->section.width / 2, ex->section.height / 2, along.norm() / 2);
    } else {
      const Pca p = PrincipalBox(body->points);
      s.axes = p.axes;
      s.centre = p.centroid + p.axes * ((p.lo + p.hi) / 2);
      s.half_extents = (p.hi - p.lo) / 2;
    }
    out.push_back(std::move(s));
  }
  return Status::Ok();
}

void ConnectivityNotes(const std::vector<ReaderComponent>& rcs, int port_connections, int skipped,
                       const AdjacencyResult& adj, std::vector<std::string>& notes) {
  size_t ports = 0, connected = 0, without_ports = 0;
  for (const ReaderComponent& rc : rcs) {
    ports += rc.c.ports.size();
    for (bool b : rc.port_connected) connected += b ? 1 : 0;
    without_ports += rc.c.ports.empty() ? 1 : 0;
  }
  if (ports == 0) {
    notes.push_back(Format("no IfcDistributionPort: %.0f connections inferred from segment/fitting ends within %.1f mm",
                           adj.added, adj.max_tolerance_m * 1000));
    return;
  }
  if (port_connections == 0) {
    notes.push_back(Format("%.0f IfcDistributionPort but no IfcRelConnectsPorts between pipe/duct elements: %.0f connections "
                           "inferred from port positions and segment ends",
                           static_cast<double>(ports), adj.added));
  } else {
    notes.push_back(Format("%.0f connections from IfcRelConnectsPorts; %.0f of the ports are unconnected",
                           port_connections, static_cast<double>(ports - connected)));
    if (adj.added > 0) {
      std::string why = without_ports > 0 ? Format("%.0f components without ports", static_cast<double>(without_ports))
                                          : std::string("free ports");
      if (without_ports > 0 && connected < ports) why += " and free ports";
      notes.push_back("partial port connections: " +
                      Format("%.0f more inferred from the ends of ", adj.added) + why +
                      Format(" within %.1f mm (largest gap %.2f mm)", adj.max_tolerance_m * 1000, adj.max_gap_m * 1000));
    }
  }
  if (without_ports > 0 && adj.added == 0)
    notes.push_back(Format("%.0f components have no ports", static_cast<double>(without_ports)));
  if (skipped > 0) notes.push_back(Format("%.0f IfcRelConnectsPorts lead to elements that are not pipes or ducts", skipped));
}

}  // namespace

Result<std::string> IfcSchemaOf(const Step21File& file) {
  std::string schema = file.schemas().empty() ? std::string() : file.schemas()[0];
  const size_t space = schema.find_first_of(" {");
  if (space != std::string::npos) schema.resize(space);
  for (char& ch : schema) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  if (schema == "IFC2X3" || schema == "IFC4") return schema;
  return MakeError(ErrorCode::kUnsupportedFormat,
                   file.name() + ": IFC schema '" + (file.schemas().empty() ? "" : file.schemas()[0]) +
                       "' is not supported (IFC2X3 and IFC4 are)");
}

Result<DesignModel> ReadIfcDesign(const Step21File& file, const IfcDesignReadOptions& options) {
  Result<std::string> schema = IfcSchemaOf(file);
  if (!schema.ok()) return schema.error();
  if (!(options.min_adjacency_tolerance_m >= 0) || !(options.adjacency_radius_fraction >= 0))
    return MakeError(ErrorCode::kInvalidArgument, "adjacency tolerances must be non-negative");
  IfcModelView view(file);
  if (Status st = view.LoadUnitsAndMap(); !st.ok()) return st.error();
  Result<TypeLinks> links = ReadTypeLinks(view);
  if (!links.ok()) return links.error();
  std::vector<ReaderComponent> rcs;
  std::map<std::string, int> ignored;
  if (Status st = ReadComponents(view, *links, rcs, ignored); !st.ok()) return st.error();
  if (rcs.empty()) {
    std::string m = file.name() + ": no pipe or duct components";
    for (const auto& [what, n] : ignored) m += Format(" (%.0f ", n) + what + ")";
    return MakeError(ErrorCode::kInvalidData, m);
  }
  std::unordered_map<int64_t, int> index;
  for (size_t i = 0; i < rcs.size(); ++i) index[rcs[i].c.step_id] = static_cast<int>(i);
  if (Status st = ReadPorts(view, index, rcs); !st.ok()) return st.error();
  int from_ports = 0;
  GeometryFromPorts(rcs, from_ports);

  DesignModel model;
  model.schema = *schema;
  model.length_unit_m = view.length_unit_m();
  int skipped = 0;
  if (Status st = ConnectByPorts(view, rcs, model.connections, skipped); !st.ok()) return st.error();
  const int port_connections = static_cast<int>(model.connections.size());
  const AdjacencyResult adj = ConnectByAdjacency(rcs, options.min_adjacency_tolerance_m,
                                                 options.adjacency_radius_fraction, model.connections);
  CompleteFittings(rcs, model.connections);
  PortDirections(rcs);
  ConnectivityNotes(rcs, port_connections, skipped, adj, model.notes);
  if (from_ports > 0) model.notes.push_back(Format("%.0f segments without body geometry: axis from their ports", from_ports));
  for (const auto& [what, n] : ignored) model.notes.push_back(Format("%.0f ", n) + what + " ignored (not a pipe or duct)");
  if (view.georeferenced()) model.notes.push_back("IfcMapConversion applied: coordinates are map coordinates");
  if (options.read_structure)
    if (Status st = ReadStructure(view, options.include_coverings, model.structure); !st.ok()) return st.error();
  for (ReaderComponent& rc : rcs) model.components.push_back(std::move(rc.c));
  return model;
}

Result<DesignModel> ReadIfcDesignFile(const std::string& path, const IfcDesignReadOptions& options) {
  Result<Step21File> file = Step21File::Read(path);
  if (!file.ok()) return file.error();
  return ReadIfcDesign(*file, options);
}

}  // namespace asbuilt::bim
