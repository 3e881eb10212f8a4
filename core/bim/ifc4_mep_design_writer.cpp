#include "core/bim/ifc4_mep_design_writer.h"

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numbers>
#include <set>
#include <tuple>

#include "core/bim/ifc_guid.h"
#include "core/bim/mep_component_geometry.h"

namespace asbuilt::bim {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using B = Ifc4TextBuilder;

constexpr double kPortMatch = 1e-3;  // connected ports must coincide within 1 mm

Error Invalid(std::string what) { return MakeError(ErrorCode::kInvalidArgument, "IFC MEP design: " + what); }

std::string Numbered(const char* prefix, size_t n) {
  char text[48];
  std::snprintf(text, sizeof text, "%s%zu", prefix, n);
  return text;
}

bool IsDuct(DesignKind k) { return k == DesignKind::kDuctSegment || k == DesignKind::kDuctFitting; }
bool IsSegment(DesignKind k) { return k == DesignKind::kPipeSegment || k == DesignKind::kDuctSegment; }

const char* EntityOf(DesignKind k) {
  switch (k) {
    case DesignKind::kPipeSegment: return "IFCPIPESEGMENT";
    case DesignKind::kPipeFitting: return "IFCPIPEFITTING";
    case DesignKind::kDuctSegment: return "IFCDUCTSEGMENT";
    case DesignKind::kDuctFitting: return "IFCDUCTFITTING";
  }
  return "IFCPIPESEGMENT";
}

const char* PredefinedOf(const DesignComponent& c) {
  if (IsSegment(c.kind)) return "RIGIDSEGMENT";
  switch (c.fitting) {
    case FittingKind::kElbow: return "BEND";
    case FittingKind::kTee: return "JUNCTION";
    case FittingKind::kReducer: return "TRANSITION";
    default: return "NOTDEFINED";
  }
}

const char* StructureEntity(StructureKind k) {
  switch (k) {
    case StructureKind::kWall: return "IFCWALL";
    case StructureKind::kColumn: return "IFCCOLUMN";
    case StructureKind::kBeam: return "IFCBEAM";
    case StructureKind::kSlab: return "IFCSLAB";
    case StructureKind::kOther: return "IFCBUILDINGELEMENTPROXY";
  }
  return "IFCBUILDINGELEMENTPROXY";
}

const char* StructurePredefined(StructureKind k) {
  switch (k) {
    case StructureKind::kWall: return "SOLIDWALL";
    case StructureKind::kColumn: return "COLUMN";
    case StructureKind::kBeam: return "BEAM";
    case StructureKind::kSlab: return "FLOOR";
    case StructureKind::kOther: return "USERDEFINED";
  }
  return "USERDEFINED";
}

const char* StructureName(StructureKind k) {
  switch (k) {
    case StructureKind::kWall: return "wall ";
    case StructureKind::kColumn: return "column ";
    case StructureKind::kBeam: return "beam ";
    case StructureKind::kSlab: return "slab ";
    case StructureKind::kOther: return "hanger ";
  }
  return "element ";
}

// "D114.3" or "600x300": the size part of a type's name, in mm.
std::string SizeLabel(const DesignSection& s) {
  char text[64];
  if (s.shape == SectionShape::kRound) {
    std::snprintf(text, sizeof text, "D%.1f", 2000.0 * s.radius);
  } else {
    std::snprintf(text, sizeof text, "%.0fx%.0f", 1000.0 * s.width, 1000.0 * s.height);
  }
  return text;
}

// Validation ------------------------------------------------------------------

Status CheckGuid(const std::string& guid, const std::string& who, std::set<std::string>& seen) {
  if (guid.empty()) return Status::Ok();
  if (!DecodeIfcGuid(guid)) return Invalid(who + ": '" + guid + "' is not a 22-character IFC GlobalId");
  if (!seen.insert(guid).second) return Invalid(who + ": GlobalId '" + guid + "' is used twice");
  return Status::Ok();
}

Status CheckStructure(const StructuralElement& e, size_t i) {
  const std::string who = Numbered("structure[", i) + "]";
  if (!e.centre.allFinite() || !e.axes.allFinite() || !e.half_extents.allFinite()) return Invalid(who + ": not finite");
  if ((e.half_extents.array() <= 0).any()) return Invalid(who + ": half extents must be > 0");
  if (!(e.axes.transpose() * e.axes).isIdentity(1e-6)) return Invalid(who + ": axes are not orthonormal");
  return Status::Ok();
}

struct Validated {
  std::vector<ComponentSolids> solids;
  std::vector<std::pair<int, int>> connection_ports;  // port index in a, in b
};

Result<std::pair<int, int>> MatchPorts(const DesignModel& d, const DesignConnection& c, size_t index) {
  const std::string who = Numbered("connection ", index);
  const int n = static_cast<int>(d.components.size());
  if (c.a < 0 || c.b < 0 || c.a >= n || c.b >= n) return Invalid(who + ": component index out of range");
  if (c.a == c.b) return Invalid(who + ": connects a component to itself");
  const auto& pa = d.components[static_cast<size_t>(c.a)].ports;
  const auto& pb = d.components[static_cast<size_t>(c.b)].ports;
  double best = std::numeric_limits<double>::infinity();
  std::pair<int, int> pair{-1, -1};
  for (size_t i = 0; i < pa.size(); ++i) {
    for (size_t j = 0; j < pb.size(); ++j) {
      const double gap = (pa[i].position - pb[j].position).norm();
      if (gap < best) {
        best = gap;
        pair = {static_cast<int>(i), static_cast<int>(j)};
      }
    }
  }
  if (!(best <= kPortMatch)) return Invalid(who + ": the two components have no ports within 1 mm of each other");
  return pair;
}

Result<Validated> Validate(const DesignModel& d, const IfcMepDesignInfo& info) {
  if (d.components.empty()) return Invalid("no components to write");
  if (Status s = CheckProjectInfo(info.project); !s) return s.error();
  Validated v;
  std::set<std::string> guids;
  for (size_t i = 0; i < d.components.size(); ++i) {
    const DesignComponent& c = d.components[i];
    const std::string who = Numbered("component ", i);
    auto solids = SolidsOf(c);
    if (!solids) return Invalid(who + ": " + solids.error().message);
    v.solids.push_back(std::move(solids).value());
    if (Status s = CheckGuid(c.guid, who, guids); !s) return s.error();
    if (Status s = B::CheckText(who + " name", c.name); !s) return s.error();
    for (const DesignPort& p : c.ports) {
      if (Status s = B::CheckText(who + " port name", p.name); !s) return s.error();
    }
    if (i < info.nominal_size.size()) {
      if (Status s = B::CheckText(who + " nominal size", info.nominal_size[i]); !s) return s.error();
    }
  }
  for (size_t i = 0; i < d.structure.size(); ++i) {
    if (Status s = CheckStructure(d.structure[i], i); !s) return s.error();
    if (Status s = CheckGuid(d.structure[i].guid, Numbered("structure[", i) + "]", guids); !s) return s.error();
  }
  for (size_t i = 0; i < d.connections.size(); ++i) {
    auto pair = MatchPorts(d, d.connections[i], i);
    if (!pair) return pair.error();
    v.connection_ports.push_back(*pair);
  }
  return v;
}

// The file ----------------------------------------------------------------------

// An element's placement: origin (local to the project origin) and axes.
struct Frame {
  Vector3d origin = Vector3d::Zero();
  Matrix3d axes = Matrix3d::Identity();  // columns x, y, z
  Vector3d ToLocal(const Vector3d& p) const { return axes.transpose() * (p - origin); }
  Vector3d DirToLocal(const Vector3d& d) const { return axes.transpose() * d; }
};

Frame MakeFrame(const Vector3d& origin, const Vector3d& z, const Vector3d& x) {
  Frame f;
  f.origin = origin;
  f.axes.col(0) = x;
  f.axes.col(1) = z.cross(x);
  f.axes.col(2) = z;
  return f;
}

class MepDesignFile {
 public:
  MepDesignFile(const DesignModel& d, const IfcMepDesignInfo& info, const Validated& v)
      : d_(d), info_(info), v_(v), b_(info.project) {}

  std::string Build(DesignModel& out) {
    out = d_;
    out.schema = "IFC4";
    out.length_unit_m = 1.0;
    b_.WriteProject();
    b_.WriteSpatialStructure();
    std::vector<int> contained;
    for (size_t i = 0; i < d_.components.size(); ++i) contained.push_back(WriteComponent(i, out.components[i]));
    WriteTypes();
    for (size_t i = 0; i < d_.connections.size(); ++i) WriteConnection(i, out);
    for (size_t i = 0; i < d_.structure.size(); ++i) contained.push_back(WriteStructure(i, out.structure[i]));
    b_.Add("IFCRELCONTAINEDINSPATIALSTRUCTURE(" + b_.Guid("contains") + ",$,$,$," + B::List(contained) + "," +
           B::Ref(b_.storey()) + ")");
    return b_.Finish();
  }

 private:
  std::string L(const Vector3d& global) const { return B::Triple(global - info_.project.origin); }
  Vector3d Local(const Vector3d& global) const { return global - info_.project.origin; }

  int Axes(const Frame& element, const Vector3d& at_local, const Vector3d& z, const Vector3d& x) {
    return b_.Placement3d(element.ToLocal(at_local), element.DirToLocal(z), element.DirToLocal(x));
  }
  int Profile2dAt(double u, double v) {
    Eigen::Vector3d p(u, v, 0.0);
    std::string text = "IFCCARTESIANPOINT((";
    text += B::Real(p.x());
    text += ',';
    text += B::Real(p.y());
    text += "))";
    return b_.Add("IFCAXIS2PLACEMENT2D(" + B::Ref(b_.Add(text)) + ",$)");
  }
  int SectionProfile(const DesignSection& s) {
    const int at = Profile2dAt(0.0, 0.0);
    if (s.shape == SectionShape::kRound) {
      return b_.Add("IFCCIRCLEPROFILEDEF(.AREA.,$," + B::Ref(at) + "," + B::Real(s.radius) + ")");
    }
    return b_.Add("IFCRECTANGLEPROFILEDEF(.AREA.,$," + B::Ref(at) + "," + B::Real(s.width) + "," +
                  B::Real(s.height) + ")");
  }

  // A straight piece as an extrusion along its axis, in the element frame.
  int StraightSolid(const Frame& f, const StraightPiece& s) {
    const Vector3d a = Local(s.start), e = Local(s.end);
    const Vector3d d = (e - a).normalized();
    const Vector3d x = s.section.shape == SectionShape::kRound ? IfcPerpendicular(d) : s.width_axis;
    const int position = Axes(f, a, d, x);
    return b_.Add("IFCEXTRUDEDAREASOLID(" + B::Ref(SectionProfile(s.section)) + "," + B::Ref(position) + "," +
                  B::Ref(b_.Direction(Vector3d::UnitZ())) + "," + B::Real((e - a).norm()) + ")");
  }

  // The tube circle at the bend's start revolved about the bend axis: local
  // Z = start tangent, X = towards the bend centre, so the axis is the line
  // x = R along local Y (= Z x X = the bend axis).
  int BendSolid(const Frame& f, const BendPiece& b) {
    const Vector3d to_centre = (b.centre - b.start).normalized();
    const int position = Axes(f, Local(b.start), b.start_tangent, to_centre);
    const int circle = b_.Add("IFCCIRCLEPROFILEDEF(.AREA.,$," + B::Ref(Profile2dAt(0.0, 0.0)) + "," +
                              B::Real(b.tube_radius) + ")");
    const int axis = b_.Add("IFCAXIS1PLACEMENT(" + B::Ref(b_.Point(Vector3d(b.bend_radius, 0.0, 0.0))) + "," +
                            B::Ref(b_.Direction(Vector3d::UnitY())) + ")");
    return b_.Add("IFCREVOLVEDAREASOLID(" + B::Ref(circle) + "," + B::Ref(position) + "," + B::Ref(axis) + "," +
                  B::Real(b.angle) + ")");
  }

  // The half-section trapezoid (axis at u = 0) revolved a full turn about
  // local Y = the reducer axis.
  int FrustumSolid(const Frame& f, const FrustumPiece& r) {
    const Vector3d a = Local(r.start), e = Local(r.end);
    const Vector3d d = (e - a).normalized();
    const Vector3d q = IfcPerpendicular(d);
    const int position = Axes(f, a, q.cross(d), q);
    const double length = (e - a).norm();
    const double pts[5][2] = {{0.0, 0.0}, {r.radius_start, 0.0}, {r.radius_end, length}, {0.0, length}, {0.0, 0.0}};
    std::vector<int> points;
    for (int k = 0; k < 4; ++k) {
      std::string text = "IFCCARTESIANPOINT((";
      text += B::Real(pts[k][0]);
      text += ',';
      text += B::Real(pts[k][1]);
      text += "))";
      points.push_back(b_.Add(text));
    }
    points.push_back(points.front());  // closed
    const int polyline = b_.Add("IFCPOLYLINE(" + B::List(points) + ")");
    const int profile = b_.Add("IFCARBITRARYCLOSEDPROFILEDEF(.AREA.,$," + B::Ref(polyline) + ")");
    const int axis = b_.Add("IFCAXIS1PLACEMENT(" + B::Ref(b_.Point(Vector3d::Zero())) + "," +
                            B::Ref(b_.Direction(Vector3d::UnitY())) + ")");
    return b_.Add("IFCREVOLVEDAREASOLID(" + B::Ref(profile) + "," + B::Ref(position) + "," + B::Ref(axis) + "," +
                  B::Real(2.0 * std::numbers::pi) + ")");
  }

  int Shape(const std::vector<int>& items) {
    const int rep = b_.Add("IFCSHAPEREPRESENTATION(" + B::Ref(b_.body_context()) + ",'Body','SweptSolid'," +
                           B::List(items) + ")");
    return b_.Add("IFCPRODUCTDEFINITIONSHAPE($,$,(" + B::Ref(rep) + "))");
  }

  // Segments: local Z along the axis (X = the duct's width axis), as the pipe
  // writer does; fittings: at their centre, world-aligned.
  Frame ElementFrame(const DesignComponent& c, const ComponentSolids& solids) const {
    if (IsSegment(c.kind) && !solids.straights.empty()) {
      const StraightPiece& s = solids.straights.front();
      const Vector3d d = (s.end - s.start).normalized();
      const Vector3d x = c.section.shape == SectionShape::kRound ? IfcPerpendicular(d) : s.width_axis;
      return MakeFrame(Local(c.start), d, x);
    }
    return MakeFrame(Local(c.start), Vector3d::UnitZ(), Vector3d::UnitX());
  }

  int WriteComponent(size_t i, DesignComponent& out) {
    const DesignComponent& c = d_.components[i];
    const ComponentSolids& solids = v_.solids[i];
    const Frame frame = ElementFrame(c, solids);
    const int placement = b_.LocalPlacement(b_.storey_placement(), b_.Placement3d(frame.origin, frame.axes.col(2),
                                                                                  frame.axes.col(0)));
    std::vector<int> items;
    for (const auto& s : solids.straights) items.push_back(StraightSolid(frame, s));
    for (const auto& bend : solids.bends) items.push_back(BendSolid(frame, bend));
    for (const auto& r : solids.frustums) items.push_back(FrustumSolid(frame, r));
    const int shape = Shape(items);
    const std::string guid = c.guid.empty() ? DeterministicIfcGuid(info_.project.guid_key + Numbered("/component/", i))
                                            : c.guid;
    const std::string name = c.name.empty() ? Numbered("component ", i) : c.name;
    const std::string entity = EntityOf(c.kind);
    const int element = b_.Add(entity + "(" + B::Quote(guid) + ",$," + B::Quote(name) + ",$,$," + B::Ref(placement) +
                               "," + B::Ref(shape) + "," + B::Quote(name) + ",." + PredefinedOf(c) + ".)");
    out.step_id = element;
    out.guid = guid;
    out.name = name;
    out.ifc_type = entity;
    WritePorts(i, frame, placement, element, out);
    typed_[TypeKey(i)].push_back(element);
    WriteOccurrencePset(i, element);
    return element;
  }

  void WritePorts(size_t i, const Frame& frame, int element_placement, int element, DesignComponent& out) {
    const DesignComponent& c = d_.components[i];
    if (c.ports.empty()) return;
    std::vector<int> ports;
    for (size_t k = 0; k < c.ports.size(); ++k) {
      const DesignPort& p = c.ports[k];
      const int axes = Axes(frame, Local(p.position), p.direction, IfcPerpendicular(p.direction));
      const int placement = b_.LocalPlacement(element_placement, axes);
      const std::string name = p.name.empty() ? Numbered("Port ", k + 1) : p.name;
      const std::string role = Numbered("port/", i) + Numbered("/", k);
      const int port = b_.Add("IFCDISTRIBUTIONPORT(" + b_.Guid(role) + ",$," + B::Quote(name) + ",$,$," +
                              B::Ref(placement) + ",$," + (k == 0 ? ".SINK." : ".SOURCE.") + "," +
                              (IsDuct(c.kind) ? ".DUCT." : ".PIPE.") + ",$)");
      out.ports[k].step_id = port;
      out.ports[k].name = name;
      ports.push_back(port);
    }
    port_ids_.push_back(ports);
    port_owner_[i] = port_ids_.size() - 1;
    b_.Add("IFCRELNESTS(" + b_.Guid(Numbered("nests/", i)) + ",$,$,$," + B::Ref(element) + "," + B::List(ports) + ")");
  }

  void WriteConnection(size_t index, DesignModel& out) {
    const DesignConnection& c = d_.connections[index];
    const auto [pa, pb] = v_.connection_ports[index];
    const int a = port_ids_[port_owner_.at(static_cast<size_t>(c.a))][static_cast<size_t>(pa)];
    const int b = port_ids_[port_owner_.at(static_cast<size_t>(c.b))][static_cast<size_t>(pb)];
    const int rel = b_.Add("IFCRELCONNECTSPORTS(" + b_.Guid(Numbered("connects/", index)) + ",$,$,$," + B::Ref(a) +
                           "," + B::Ref(b) + ",$)");
    out.connections[index].rel_step_id = rel;
    out.connections[index].source = ConnectionSource::kPorts;
  }

  // Type objects: one per entity, predefined type and size.
  using Key = std::tuple<int, int, std::string, std::string>;
  Key TypeKey(size_t i) const {
    const DesignComponent& c = d_.components[i];
    std::string size = SizeLabel(c.section);
    if (c.section2.shape != SectionShape::kUnknown) size += "-" + SizeLabel(c.section2);
    return {static_cast<int>(c.kind), static_cast<int>(c.fitting), size, Nominal(i)};
  }
  std::string Nominal(size_t i) const { return i < info_.nominal_size.size() ? info_.nominal_size[i] : std::string(); }
  double NominalDiameter(size_t i) const {
    return i < info_.nominal_diameter_m.size() ? info_.nominal_diameter_m[i] : std::numeric_limits<double>::quiet_NaN();
  }

  int Property(std::string_view name, const std::string& value) {
    return b_.Add("IFCPROPERTYSINGLEVALUE(" + B::Quote(name) + ",$," + value + ",$)");
  }
  static std::string Length(double v) { return "IFCPOSITIVELENGTHMEASURE(" + B::Real(v) + ")"; }
  static std::string Label(const std::string& v) { return "IFCLABEL(" + B::Quote(v) + ")"; }

  int Pset(const std::string& role, std::string_view name, const std::vector<int>& props) {
    return b_.Add("IFCPROPERTYSET(" + b_.Guid(role) + ",$," + B::Quote(name) + ",$," + B::List(props) + ")");
  }

  // The schema's type pset for the first occurrence of the type.
  int TypePset(size_t first, size_t type_index) {
    const DesignComponent& c = d_.components[first];
    const std::string role = Numbered("type-pset/", type_index);
    std::vector<int> props;
    const double nominal = NominalDiameter(first);
    if (c.kind == DesignKind::kPipeSegment) {
      if (std::isfinite(nominal) && nominal > 0) props.push_back(Property("NominalDiameter", Length(nominal)));
      props.push_back(Property("OuterDiameter", Length(2.0 * c.section.radius)));
      return Pset(role, "Pset_PipeSegmentTypeCommon", props);
    }
    if (c.kind == DesignKind::kDuctSegment) {
      const bool round = c.section.shape == SectionShape::kRound;
      props.push_back(Property("Shape", Label(round ? "ROUND" : "RECTANGULAR")));
      props.push_back(Property("NominalDiameterOrWidth", Length(round ? 2.0 * c.section.radius : c.section.width)));
      if (!round) props.push_back(Property("NominalHeight", Length(c.section.height)));
      return Pset(role, "Pset_DuctSegmentTypeCommon", props);
    }
    if (c.fitting == FittingKind::kElbow && c.section.shape == SectionShape::kRound) {
      props.push_back(Property("BendAngle", "IFCPLANEANGLEMEASURE(" + B::Real(v_.solids[first].bends[0].angle) + ")"));
      props.push_back(Property("BendRadius", Length(v_.solids[first].bends[0].bend_radius)));
      return Pset(role, "Pset_PipeFittingTypeBend", props);
    }
    props.push_back(Property("Reference", Label(std::get<2>(TypeKey(first)))));
    return Pset(role, c.kind == DesignKind::kPipeFitting ? "Pset_PipeFittingTypeCommon" : "Pset_DuctFittingTypeCommon",
                props);
  }

  void WriteTypes() {
    size_t index = 0;
    for (const auto& [key, elements] : typed_) {
      size_t first = 0;
      for (size_t i = 0; i < d_.components.size(); ++i) {
        if (TypeKey(i) == key) {
          first = i;
          break;
        }
      }
      const DesignComponent& c = d_.components[first];
      const int pset = TypePset(first, index);
      std::string name = std::get<2>(key);
      if (!std::get<3>(key).empty()) name = std::get<3>(key) + " " + name;
      const std::string entity = std::string(EntityOf(c.kind)) + "TYPE";
      const int type = b_.Add(entity + "(" + b_.Guid(Numbered("type/", index)) + ",$," + B::Quote(name) + ",$,$,(" +
                              B::Ref(pset) + "),$,$,$,." + PredefinedOf(c) + ".)");
      b_.Add("IFCRELDEFINESBYTYPE(" + b_.Guid(Numbered("defines-type/", index)) + ",$,$,$," + B::List(elements) + "," +
             B::Ref(type) + ")");
      ++index;
    }
  }

  void WriteOccurrencePset(size_t i, int element) {
    const DesignComponent& c = d_.components[i];
    std::vector<int> props;
    const auto section = [&](const DesignSection& s, const char* suffix) {
      if (s.shape == SectionShape::kRound) {
        props.push_back(Property(std::string("OuterDiameter") + suffix, Length(2.0 * s.radius)));
      } else if (s.shape == SectionShape::kRectangular) {
        props.push_back(Property(std::string("Width") + suffix, Length(s.width)));
        props.push_back(Property(std::string("Height") + suffix, Length(s.height)));
      }
    };
    props.push_back(Property("Section", Label(c.section.shape == SectionShape::kRound ? "ROUND" : "RECTANGULAR")));
    section(c.section, "");
    section(c.section2, "2");
    if (!Nominal(i).empty()) props.push_back(Property("NominalSize", Label(Nominal(i))));
    for (const BendPiece& bend : v_.solids[i].bends) {
      props.push_back(Property("BendRadius", Length(bend.bend_radius)));
      props.push_back(Property("BendAngle", "IFCPLANEANGLEMEASURE(" + B::Real(bend.angle) + ")"));
    }
    const std::string role = Numbered("design-pset/", i);
    const int pset = Pset(role, "Pset_AsBuiltDesign", props);
    b_.Add("IFCRELDEFINESBYPROPERTIES(" + b_.Guid(Numbered("defines-pset/", i)) + ",$,$,$,(" + B::Ref(element) + ")," +
           B::Ref(pset) + ")");
  }

  int WriteStructure(size_t i, StructuralElement& out) {
    const StructuralElement& e = d_.structure[i];
    const Vector3d z = e.axes.col(2), x = e.axes.col(0);
    const Vector3d base = Local(e.centre - e.half_extents.z() * z);
    const int placement = b_.LocalPlacement(b_.storey_placement(), b_.Placement3d(base, z, x));
    DesignSection box;
    box.shape = SectionShape::kRectangular;
    box.width = 2.0 * e.half_extents.x();
    box.height = 2.0 * e.half_extents.y();
    const int solid = b_.Add("IFCEXTRUDEDAREASOLID(" + B::Ref(SectionProfile(box)) + "," +
                             B::Ref(b_.Add("IFCAXIS2PLACEMENT3D(" + B::Ref(b_.Point(Vector3d::Zero())) + ",$,$)")) +
                             "," + B::Ref(b_.Direction(Vector3d::UnitZ())) + "," +
                             B::Real(2.0 * e.half_extents.z()) + ")");
    const int shape = Shape({solid});
    const std::string guid =
        e.guid.empty() ? DeterministicIfcGuid(info_.project.guid_key + Numbered("/structure/", i)) : e.guid;
    const std::string name = StructureName(e.kind) + std::to_string(i);
    const std::string object_type = e.kind == StructureKind::kOther ? "'hanger'" : "$";
    const int element = b_.Add(std::string(StructureEntity(e.kind)) + "(" + B::Quote(guid) + ",$," + B::Quote(name) +
                               ",$," + object_type + "," + B::Ref(placement) + "," + B::Ref(shape) + ",$,." +
                               StructurePredefined(e.kind) + ".)");
    out.step_id = element;
    out.guid = guid;
    return element;
  }

  const DesignModel& d_;
  const IfcMepDesignInfo& info_;
  const Validated& v_;
  Ifc4TextBuilder b_;
  std::map<Key, std::vector<int>> typed_;
  std::vector<std::vector<int>> port_ids_;
  std::map<size_t, size_t> port_owner_;  // component index -> port_ids_ index
};

}  // namespace

Result<std::string> WriteIfc4MepDesign(const DesignModel& design, const IfcMepDesignInfo& info,
                                       DesignModel* written) {
  auto validated = Validate(design, info);
  if (!validated) return validated.error();
  DesignModel out;
  std::string text = MepDesignFile(design, info, *validated).Build(out);
  if (written) *written = std::move(out);
  return text;
}

}  // namespace asbuilt::bim
