#include "core/bim/ifc_design_reader_body.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace asbuilt::bim {
namespace {

constexpr int kMaxDepth = 32;      // mapped items inside mapped items
constexpr int kCircleSamples = 16;  // outline samples of a round profile

// A profile in its solid's XY plane (the profile's own Position applied).
struct Profile {
  DesignSection section;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d x_axis = Eigen::Vector3d::UnitX();
  std::vector<Eigen::Vector3d> outline;
  double area = 0.0;
};

// A mapped item's operator may scale (uniformly, as far as sizes go).
double ScaleOf(const Eigen::Affine3d& t) { return t.linear().col(0).norm(); }

DesignSection Scaled(DesignSection s, double f) {
  s.radius *= f;
  s.width *= f;
  s.height *= f;
  return s;
}

bool IsOneOf(const std::string& type, std::initializer_list<std::string_view> names) {
  for (std::string_view n : names)
    if (type == n) return true;
  return false;
}

class BodyWalker {
 public:
  BodyWalker(const IfcModelView& view, BodyGeometry& out) : v_(view), out_(out) {}

  Status Item(int64_t id, const Eigen::Affine3d& t, int depth) {
    if (depth > kMaxDepth) return v_.Bad(id, "mapped items nested too deep (a cycle?)");
    const std::string& type = v_.TypeOf(id);
    if (type == "IFCEXTRUDEDAREASOLID" || type == "IFCEXTRUDEDAREASOLIDTAPERED") return Extrusion(id, t);
    if (type == "IFCREVOLVEDAREASOLID" || type == "IFCREVOLVEDAREASOLIDTAPERED") return Revolution(id, t);
    if (type == "IFCMAPPEDITEM") return Mapped(id, t, depth);
    if (type == "IFCSWEPTDISKSOLID" || type == "IFCSWEPTDISKSOLIDPOLYGONAL") return SweptDisk(id, t);
    if (IsOneOf(type, {"IFCBOOLEANRESULT", "IFCBOOLEANCLIPPINGRESULT"})) return FirstOperand(id, t, depth);
    if (type == "IFCBOUNDINGBOX") return Box(id, t);
    if (IsOneOf(type, {"IFCFACETEDBREP", "IFCFACETEDBREPWITHVOIDS", "IFCSHELLBASEDSURFACEMODEL",
                       "IFCFACEBASEDSURFACEMODEL", "IFCCLOSEDSHELL", "IFCOPENSHELL", "IFCCONNECTEDFACESET",
                       "IFCTRIANGULATEDFACESET", "IFCPOLYGONALFACESET"}))
      return Mesh(id, t);
    ++out_.uninterpreted_items;
    return Status::Ok();
  }

 private:
  const IfcModelView& v_;
  BodyGeometry& out_;

  Result<const Args*> Get(int64_t id) const { return v_.Get(id); }

  Status Mapped(int64_t id, const Eigen::Affine3d& t, int depth) {
    Result<const Args*> a = Get(id);
    if (!a.ok()) return a.error();
    Result<int64_t> source = v_.Ref(id, **a, 0), target = v_.Ref(id, **a, 1);
    if (!source.ok()) return source.error();
    if (!target.ok()) return target.error();
    Result<const Args*> map = v_.Get(*source, {"IFCREPRESENTATIONMAP"});
    if (!map.ok()) return map.error();
    Result<int64_t> origin_id = v_.Ref(*source, **map, 0), rep = v_.Ref(*source, **map, 1);
    if (!origin_id.ok()) return origin_id.error();
    if (!rep.ok()) return rep.error();
    Result<Eigen::Affine3d> origin = v_.Axis2Placement(*origin_id);
    if (!origin.ok()) return origin.error();
    Result<Eigen::Affine3d> op = v_.TransformationOperator(*target);
    if (!op.ok()) return op.error();
    // IFC: the map's items, placed by MappingOrigin, then moved by MappingTarget.
    const Eigen::Affine3d placed = t * *op * *origin;
    Result<const Args*> shape = v_.Get(*rep, {"IFCSHAPEREPRESENTATION"});
    if (!shape.ok()) return shape.error();
    Result<std::vector<int64_t>> items = v_.RefList(*rep, **shape, 3);
    if (!items.ok()) return items.error();
    for (int64_t item : *items)
      if (Status st = Item(item, placed, depth + 1); !st.ok()) return st;
    return Status::Ok();
  }

  Status FirstOperand(int64_t id, const Eigen::Affine3d& t, int depth) {
    Result<const Args*> a = Get(id);
    if (!a.ok()) return a.error();
    Result<int64_t> first = v_.Ref(id, **a, 1);
    if (!first.ok()) return first.error();
    return Item(*first, t, depth + 1);  // clipping only trims ends: the operand's axis stands
  }

  Result<Profile> ReadProfile(int64_t id) const {
    Result<const Args*> pa = Get(id);
    if (!pa.ok()) return pa.error();
    const Args& a = **pa;
    const std::string& type = v_.TypeOf(id);
    Profile p;
    Eigen::Affine3d pos = Eigen::Affine3d::Identity();
    const bool parametric = IsOneOf(type, {"IFCCIRCLEPROFILEDEF", "IFCCIRCLEHOLLOWPROFILEDEF", "IFCRECTANGLEPROFILEDEF",
                                           "IFCRECTANGLEHOLLOWPROFILEDEF", "IFCROUNDEDRECTANGLEPROFILEDEF"});
    if (parametric && a.size() > 2 && a[2].Ref()) {
      Result<Eigen::Affine3d> placed = v_.Axis2Placement(*a[2].Ref());
      if (!placed.ok()) return placed.error();
      pos = *placed;
    }
    p.centre = pos.translation();
    p.x_axis = pos.linear().col(0);
    if (type == "IFCCIRCLEPROFILEDEF" || type == "IFCCIRCLEHOLLOWPROFILEDEF") {
      Result<double> r = v_.Length(id, a, 3);
      if (!r.ok()) return r.error();
      if (!(*r > 0)) return v_.Bad(id, "radius is not positive");
      p.section.shape = SectionShape::kRound;
      p.section.radius = *r;
      p.area = 4 * *r * *r;
      for (int k = 0; k < kCircleSamples; ++k) {
        const double phi = 2 * std::numbers::pi * k / kCircleSamples;
        p.outline.push_back(pos * Eigen::Vector3d(*r * std::cos(phi), *r * std::sin(phi), 0));
      }
      return p;
    }
    if (IsOneOf(type, {"IFCRECTANGLEPROFILEDEF", "IFCRECTANGLEHOLLOWPROFILEDEF", "IFCROUNDEDRECTANGLEPROFILEDEF"})) {
      Result<double> w = v_.Length(id, a, 3), h = v_.Length(id, a, 4);
      if (!w.ok()) return w.error();
      if (!h.ok()) return h.error();
      if (!(*w > 0 && *h > 0)) return v_.Bad(id, "rectangle dimensions are not positive");
      p.section.shape = SectionShape::kRectangular;
      p.section.width = *w;
      p.section.height = *h;
      p.area = *w * *h;
      for (const auto& [sx, sy] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}})
        p.outline.push_back(pos * Eigen::Vector3d(sx * *w / 2, sy * *h / 2, 0));
      return p;
    }
    if (type == "IFCARBITRARYCLOSEDPROFILEDEF" || type == "IFCARBITRARYPROFILEDEFWITHVOIDS") {
      Result<int64_t> curve = v_.Ref(id, a, 2);
      if (!curve.ok()) return curve.error();
      if (Status st = CurvePoints(*curve, p.outline); !st.ok()) return st.error();
      if (p.outline.empty()) return p;
      Eigen::Vector3d lo = p.outline[0], hi = p.outline[0];
      for (const Eigen::Vector3d& q : p.outline) { lo = lo.cwiseMin(q); hi = hi.cwiseMax(q); }
      p.centre = (lo + hi) / 2;
      p.area = (hi - lo).x() * (hi - lo).y();
      return p;
    }
    return p;  // other profiles: unknown section, no outline
  }

  // IfcPolyline / IfcIndexedPolyCurve points (2D or 3D), metres.
  Status CurvePoints(int64_t id, std::vector<Eigen::Vector3d>& out) const {
    Result<const Args*> a = Get(id);
    if (!a.ok()) return a.error();
    const std::string& type = v_.TypeOf(id);
    if (type == "IFCPOLYLINE") {
      Result<std::vector<int64_t>> pts = v_.RefList(id, **a, 0);
      if (!pts.ok()) return pts.error();
      for (int64_t p : *pts) {
        Result<Eigen::Vector3d> q = v_.Point(p);
        if (!q.ok()) return q.error();
        out.push_back(*q);
      }
    } else if (type == "IFCINDEXEDPOLYCURVE") {
      Result<int64_t> list = v_.Ref(id, **a, 0);
      if (!list.ok()) return list.error();
      return PointList(*list, Eigen::Affine3d::Identity(), out);
    }
    return Status::Ok();
  }

  // IfcCartesianPointList2D/3D coordinates.
  Status PointList(int64_t id, const Eigen::Affine3d& t, std::vector<Eigen::Vector3d>& out) const {
    Result<const Args*> a = v_.Get(id, {"IFCCARTESIANPOINTLIST3D", "IFCCARTESIANPOINTLIST2D"});
    if (!a.ok()) return a.error();
    if ((*a)->empty() || (*a)->at(0).kind != StepValue::Kind::kList) return v_.Bad(id, "CoordList is not a list");
    for (const StepValue& row : (*a)->at(0).items) {
      Eigen::Vector3d q = Eigen::Vector3d::Zero();
      if (row.kind != StepValue::Kind::kList || row.items.size() < 2 || row.items.size() > 3)
        return v_.Bad(id, "a coordinate row is not 2 or 3 numbers");
      for (size_t k = 0; k < row.items.size(); ++k) {
        const std::optional<double> c = row.items[k].Number();
        if (!c || !std::isfinite(*c)) return v_.Bad(id, "a coordinate is not a finite number");
        q[static_cast<Eigen::Index>(k)] = *c * v_.length_unit_m();
      }
      out.push_back(t * q);
    }
    return Status::Ok();
  }

  Status Extrusion(int64_t id, const Eigen::Affine3d& t) {
    Result<const Args*> pa = Get(id);
    if (!pa.ok()) return pa.error();
    const Args& a = **pa;
    Result<int64_t> area = v_.Ref(id, a, 0), dir_id = v_.Ref(id, a, 2);
    if (!area.ok()) return area.error();
    if (!dir_id.ok()) return dir_id.error();
    Eigen::Affine3d solid = t;
    if (a.size() > 1 && a[1].Ref()) {
      Result<Eigen::Affine3d> pos = v_.Axis2Placement(*a[1].Ref());
      if (!pos.ok()) return pos.error();
      solid = t * *pos;
    }
    Result<Eigen::Vector3d> dir = v_.Direction(*dir_id);
    if (!dir.ok()) return dir.error();
    Result<double> depth = v_.Length(id, a, 3);
    if (!depth.ok()) return depth.error();
    if (!(*depth > 0)) return v_.Bad(id, "extrusion depth is not positive");
    Result<Profile> profile = ReadProfile(*area);
    if (!profile.ok()) return profile.error();
    const Eigen::Vector3d step = *dir * *depth;
    BodyExtrusion e;
    e.start = solid * profile->centre;
    e.end = solid * (profile->centre + step);
    e.section = Scaled(profile->section, ScaleOf(solid));
    e.area = profile->area * ScaleOf(solid) * ScaleOf(solid);
    e.width_axis = (solid.linear() * profile->x_axis).normalized();
    if (e.section.shape == SectionShape::kRectangular) OrientWidthHorizontally(e, solid.linear() * step);
    for (const Eigen::Vector3d& q : profile->outline) {
      out_.points.push_back(solid * q);
      out_.points.push_back(solid * (q + step));
    }
    out_.extrusions.push_back(e);
    return Status::Ok();
  }

  // DesignSection: width along the more horizontal cross-section axis.
  static void OrientWidthHorizontally(BodyExtrusion& e, const Eigen::Vector3d& axis) {
    const Eigen::Vector3d height_axis = axis.normalized().cross(e.width_axis).normalized();
    if (std::abs(e.width_axis.z()) > std::abs(height_axis.z()) + 1e-9) {
      std::swap(e.section.width, e.section.height);
      e.width_axis = height_axis;
    }
  }

  Status Revolution(int64_t id, const Eigen::Affine3d& t) {
    Result<const Args*> pa = Get(id);
    if (!pa.ok()) return pa.error();
    const Args& a = **pa;
    Result<int64_t> area = v_.Ref(id, a, 0), axis_id = v_.Ref(id, a, 2);
    if (!area.ok()) return area.error();
    if (!axis_id.ok()) return axis_id.error();
    Eigen::Affine3d solid = t;
    if (a.size() > 1 && a[1].Ref()) {
      Result<Eigen::Affine3d> pos = v_.Axis2Placement(*a[1].Ref());
      if (!pos.ok()) return pos.error();
      solid = t * *pos;
    }
    Result<const Args*> ax = v_.Get(*axis_id, {"IFCAXIS1PLACEMENT"});
    if (!ax.ok()) return ax.error();
    Result<int64_t> loc = v_.Ref(*axis_id, **ax, 0);
    if (!loc.ok()) return loc.error();
    Result<Eigen::Vector3d> a0 = v_.Point(*loc);
    if (!a0.ok()) return a0.error();
    Eigen::Vector3d u = Eigen::Vector3d::UnitZ();
    if ((*ax)->size() > 1 && (*ax)->at(1).Ref()) {
      Result<Eigen::Vector3d> d = v_.Direction(*(*ax)->at(1).Ref());
      if (!d.ok()) return d.error();
      u = *d;
    }
    Result<double> angle = v_.Number(id, a, 3);
    if (!angle.ok()) return angle.error();
    const double theta = *angle * v_.angle_unit_rad();
    if (!(std::abs(theta) > 0) || std::abs(theta) > 2 * std::numbers::pi + 1e-9)
      return v_.Bad(id, "revolution angle is zero or beyond a full turn");
    Result<Profile> profile = ReadProfile(*area);
    if (!profile.ok()) return profile.error();
    if (std::abs(theta) >= 2 * std::numbers::pi - 1e-6) return FullTurn(*profile, solid, *a0, u);
    // In the solid's frame: the profile centre swept about the axis line.
    const Eigen::Vector3d r0 = profile->centre - *a0 - (profile->centre - *a0).dot(u) * u;
    const double bend_radius = r0.norm();
    if (bend_radius < 1e-9) return v_.Bad(id, "profile centre lies on the revolution axis");
    const Eigen::AngleAxisd rot(theta, u);
    const Eigen::Vector3d c0 = profile->centre, c1 = *a0 + rot * (profile->centre - *a0);
    const Eigen::Vector3d t0 = u.cross(r0).normalized() * (theta > 0 ? 1 : -1), t1 = rot * t0;
    BodyRevolution r;
    r.start = solid * c0;
    r.end = solid * c1;
    const Eigen::Vector3d foot = *a0 + (c0 - *a0).dot(u) * u;  // the bend's centre on the axis
    r.corner = solid * TangentCorner(c0, t0, c1, t1, foot, bend_radius, theta, u, r0);
    r.section = Scaled(profile->section, ScaleOf(solid));
    r.bend_radius = bend_radius * ScaleOf(solid);
    r.angle = std::abs(theta);
    for (int k = 0; k <= 8; ++k) {
      const Eigen::AngleAxisd step(theta * k / 8, u);
      for (const Eigen::Vector3d& q : profile->outline) out_.points.push_back(solid * (*a0 + step * (q - *a0)));
    }
    out_.revolutions.push_back(r);
    return Status::Ok();
  }

  Status FullTurn(const Profile& profile, const Eigen::Affine3d& solid, const Eigen::Vector3d& a0, const Eigen::Vector3d& u) {
    if (profile.outline.empty()) {
      ++out_.uninterpreted_items;
      return Status::Ok();
    }
    double lo = std::numeric_limits<double>::max(), hi = -lo;
    for (const Eigen::Vector3d& q : profile.outline) {
      lo = std::min(lo, (q - a0).dot(u));
      hi = std::max(hi, (q - a0).dot(u));
    }
    const double span = hi - lo;
    BodyAxisymmetric body;
    for (const Eigen::Vector3d& q : profile.outline) {
      const double t = (q - a0).dot(u);
      const double radial = ((q - a0) - t * u).norm() * ScaleOf(solid);
      if (t - lo <= 1e-6 * std::max(span, 1e-9)) body.radius_start = std::max(body.radius_start, radial);
      if (hi - t <= 1e-6 * std::max(span, 1e-9)) body.radius_end = std::max(body.radius_end, radial);
      for (int k = 0; k < 8; ++k)
        out_.points.push_back(solid * (a0 + Eigen::AngleAxisd(std::numbers::pi * k / 4, u) * (q - a0)));
    }
    body.start = solid * (a0 + lo * u);
    body.end = solid * (a0 + hi * u);
    out_.axisymmetric.push_back(body);
    return Status::Ok();
  }

  // Where the start and end tangent lines meet (the elbow's corner); for a
  // 180 degree (or wider) bend they do not: the arc's midpoint instead.
  static Eigen::Vector3d TangentCorner(const Eigen::Vector3d& c0, const Eigen::Vector3d& t0, const Eigen::Vector3d& c1,
                                       const Eigen::Vector3d& t1, const Eigen::Vector3d& centre, double radius,
                                       double theta, const Eigen::Vector3d& u, const Eigen::Vector3d& r0) {
    if (std::abs(theta) < std::numbers::pi - 1e-6) {
      // c0 + s t0 = c1 - s t1 with s = R tan(theta/2) for a circular arc.
      const double s = radius * std::tan(std::abs(theta) / 2);
      const Eigen::Vector3d a = c0 + s * t0, b = c1 - s * t1;
      return (a + b) / 2;
    }
    return centre + Eigen::AngleAxisd(theta / 2, u) * r0;
  }

  Status SweptDisk(int64_t id, const Eigen::Affine3d& t) {
    Result<const Args*> pa = Get(id);
    if (!pa.ok()) return pa.error();
    Result<int64_t> directrix = v_.Ref(id, **pa, 0);
    if (!directrix.ok()) return directrix.error();
    Result<double> radius = v_.Length(id, **pa, 1);
    if (!radius.ok()) return radius.error();
    std::vector<Eigen::Vector3d> pts;
    if (Status st = CurvePoints(*directrix, pts); !st.ok()) return st;
    for (Eigen::Vector3d& q : pts) q = t * q;
    for (const Eigen::Vector3d& q : pts) out_.points.push_back(q);
    if (pts.size() != 2 || !(*radius > 0)) {
      ++out_.uninterpreted_items;  // a bent directrix: its vertices only
      return Status::Ok();
    }
    BodyExtrusion e;
    e.start = pts[0];
    e.end = pts[1];
    e.section.shape = SectionShape::kRound;
    e.section.radius = *radius * ScaleOf(t);
    e.area = 4 * e.section.radius * e.section.radius;
    out_.extrusions.push_back(e);
    return Status::Ok();
  }

  Status Box(int64_t id, const Eigen::Affine3d& t) {
    Result<const Args*> pa = Get(id);
    if (!pa.ok()) return pa.error();
    Result<int64_t> corner_id = v_.Ref(id, **pa, 0);
    if (!corner_id.ok()) return corner_id.error();
    Result<Eigen::Vector3d> corner = v_.Point(*corner_id);
    if (!corner.ok()) return corner.error();
    Result<double> x = v_.Length(id, **pa, 1), y = v_.Length(id, **pa, 2), z = v_.Length(id, **pa, 3);
    if (!x.ok()) return x.error();
    if (!y.ok()) return y.error();
    if (!z.ok()) return z.error();
    for (int k = 0; k < 8; ++k)
      out_.points.push_back(t * (*corner + Eigen::Vector3d((k & 1) * *x, (k >> 1 & 1) * *y, (k >> 2 & 1) * *z)));
    return Status::Ok();
  }

  // Every IfcCartesianPoint reachable from a faceted / surface / tessellated
  // item (each point once), transformed.
  Status Mesh(int64_t id, const Eigen::Affine3d& t) {
    std::vector<int64_t> stack{id};
    std::vector<int64_t> point_ids;
    size_t visited = 0;
    while (!stack.empty()) {
      const int64_t cur = stack.back();
      stack.pop_back();
      if (++visited > 50'000'000) return v_.Bad(id, "mesh too large");
      const std::string& type = v_.TypeOf(cur);
      if (type == "IFCCARTESIANPOINT") { point_ids.push_back(cur); continue; }
      if (type == "IFCCARTESIANPOINTLIST3D") {
        if (Status st = PointList(cur, t, out_.points); !st.ok()) return st;
        continue;
      }
      if (!IsOneOf(type, {"IFCFACETEDBREP", "IFCFACETEDBREPWITHVOIDS", "IFCSHELLBASEDSURFACEMODEL",
                          "IFCFACEBASEDSURFACEMODEL", "IFCCLOSEDSHELL", "IFCOPENSHELL", "IFCCONNECTEDFACESET", "IFCFACE",
                          "IFCFACEOUTERBOUND", "IFCFACEBOUND", "IFCPOLYLOOP", "IFCTRIANGULATEDFACESET",
                          "IFCPOLYGONALFACESET"}))
        continue;
      Result<const Args*> a = Get(cur);
      if (!a.ok()) return a.error();
      const bool tessellated = type == "IFCTRIANGULATEDFACESET" || type == "IFCPOLYGONALFACESET";
      for (size_t i = 0; i < (tessellated ? std::min<size_t>(1, (*a)->size()) : (*a)->size()); ++i) {
        const StepValue& arg = (*a)->at(i);
        if (arg.Ref()) stack.push_back(*arg.Ref());
        for (const StepValue& item : arg.items)
          if (item.Ref()) stack.push_back(*item.Ref());
      }
    }
    std::sort(point_ids.begin(), point_ids.end());
    point_ids.erase(std::unique(point_ids.begin(), point_ids.end()), point_ids.end());
    for (int64_t p : point_ids) {
      Result<Eigen::Vector3d> q = v_.Point(p);
      if (!q.ok()) return q.error();
      out_.points.push_back(t * *q);
    }
    return Status::Ok();
  }
};

bool IsBodyRepresentation(const std::string& identifier, const std::string& type) {
  if (identifier == "Body" || identifier == "Facetation") return true;
  if (IsOneOf(identifier, {"Axis", "FootPrint", "Annotation", "Profile", "Box", "Reference", "Clearance", "Lighting"}))
    return false;
  return type != "BoundingBox" && type != "Curve2D" && type != "Curve3D" && type != "GeometricCurveSet" &&
         type != "Annotation2D";
}

}  // namespace

Result<BodyGeometry> ReadBody(const IfcModelView& view, int64_t product_shape, const Eigen::Affine3d& object) {
  BodyGeometry body;
  Result<const Args*> shape = view.Get(product_shape, {"IFCPRODUCTDEFINITIONSHAPE"});
  if (!shape.ok()) return shape.error();
  Result<std::vector<int64_t>> reps = view.RefList(product_shape, **shape, 2);
  if (!reps.ok()) return reps.error();
  BodyWalker walker(view, body);
  for (const bool body_pass : {true, false}) {
    for (int64_t rep : *reps) {
      Result<const Args*> r = view.Get(rep);
      if (!r.ok()) return r.error();
      if (view.TypeOf(rep) != "IFCSHAPEREPRESENTATION") continue;
      const std::string identifier = (*r)->size() > 1 ? (*r)->at(1).Text().value_or("") : "";
      const std::string type = (*r)->size() > 2 ? (*r)->at(2).Text().value_or("") : "";
      if (IsBodyRepresentation(identifier, type) != body_pass) continue;
      if (!body_pass && type != "BoundingBox" && identifier != "Box") continue;
      Result<std::vector<int64_t>> items = view.RefList(rep, **r, 3);
      if (!items.ok()) return items.error();
      for (int64_t item : *items)
        if (Status st = walker.Item(item, object, 0); !st.ok()) return st.error();
    }
    if (!body.empty()) break;
  }
  return body;
}

}  // namespace asbuilt::bim
