#include "core/bim/ifc_design_reader_frames.h"

#include <cmath>

namespace asbuilt::bim {
namespace {

constexpr int kMaxChain = 256;  // placement / unit nesting; deeper means a cycle

double PrefixFactor(std::string_view prefix) {
  static constexpr std::pair<std::string_view, double> kPrefixes[] = {
      {"EXA", 1e18}, {"PETA", 1e15}, {"TERA", 1e12}, {"GIGA", 1e9},  {"MEGA", 1e6},   {"KILO", 1e3},
      {"HECTO", 1e2}, {"DECA", 1e1}, {"DECI", 1e-1}, {"CENTI", 1e-2}, {"MILLI", 1e-3}, {"MICRO", 1e-6},
      {"NANO", 1e-9}, {"PICO", 1e-12}, {"FEMTO", 1e-15}, {"ATTO", 1e-18}};
  for (const auto& [name, factor] : kPrefixes)
    if (name == prefix) return factor;
  return 0.0;
}

std::string Enum(const Args& a, size_t i) {
  return i < a.size() && a[i].kind == StepValue::Kind::kEnum ? a[i].text : std::string();
}

}  // namespace

Eigen::Matrix3d FrameFromAxes(const Eigen::Vector3d& z_in, const Eigen::Vector3d& x_ref) {
  const Eigen::Vector3d z = z_in.normalized();
  Eigen::Vector3d x = x_ref - x_ref.dot(z) * z;
  if (x.norm() < 1e-12) {  // reference along Z: any perpendicular axis
    const Eigen::Vector3d other = std::abs(z.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    x = other - other.dot(z) * z;
  }
  x.normalize();
  Eigen::Matrix3d r;
  r.col(0) = x;
  r.col(1) = z.cross(x);
  r.col(2) = z;
  return r;
}

const std::string& IfcModelView::TypeOf(int64_t id) const {
  static const std::string kNone;
  const StepEntity* e = file_.Find(id);
  return e == nullptr ? kNone : e->type;
}

Error IfcModelView::Bad(int64_t id, const std::string& why) const {
  std::string m = file_.name();
  m += ": #";
  m += std::to_string(id);
  if (const StepEntity* e = file_.Find(id)) {
    m += " (";
    m += e->complex ? std::string("complex instance") : e->type;
    m += ", line ";
    m += std::to_string(file_.LineOf(e->offset));
    m += ")";
  }
  m += ": ";
  m += why;
  return MakeError(ErrorCode::kInvalidData, std::move(m));
}

Result<const Args*> IfcModelView::Get(int64_t id, std::initializer_list<std::string_view> types) const {
  const StepEntity* e = file_.Find(id);
  if (e == nullptr) return Bad(id, "referenced instance does not exist");
  if (types.size() != 0) {
    bool match = false;
    for (std::string_view t : types) match = match || e->type == t;
    if (!match) {
      std::string want;
      for (std::string_view t : types) {
        if (!want.empty()) want += " or ";
        want += t;
      }
      return Bad(id, "expected " + want);
    }
  }
  if (const auto it = args_.find(id); it != args_.end()) return &it->second;
  Result<Args> parsed = file_.Arguments(*e);
  if (!parsed.ok()) return MakeError(ErrorCode::kInvalidData, parsed.error().message);
  return &args_.emplace(id, std::move(*parsed)).first->second;
}

Result<double> IfcModelView::Number(int64_t id, const Args& a, size_t index) const {
  if (index >= a.size()) return Bad(id, "argument " + std::to_string(index + 1) + " missing");
  const std::optional<double> v = a[index].Number();
  if (!v || !std::isfinite(*v)) return Bad(id, "argument " + std::to_string(index + 1) + " is not a finite number");
  return *v;
}

Result<double> IfcModelView::Length(int64_t id, const Args& a, size_t index) const {
  Result<double> v = Number(id, a, index);
  if (!v.ok()) return v;
  return *v * length_unit_;
}

Result<int64_t> IfcModelView::Ref(int64_t id, const Args& a, size_t index) const {
  if (index >= a.size() || !a[index].Ref())
    return Bad(id, "argument " + std::to_string(index + 1) + " is not an instance reference");
  return *a[index].Ref();
}

Result<std::vector<int64_t>> IfcModelView::RefList(int64_t id, const Args& a, size_t index) const {
  std::vector<int64_t> refs;
  if (index >= a.size() || a[index].IsNull()) return refs;
  if (a[index].kind != StepValue::Kind::kList) return Bad(id, "argument " + std::to_string(index + 1) + " is not a list");
  for (const StepValue& v : a[index].items)
    if (v.Ref()) refs.push_back(*v.Ref());
  return refs;
}

Result<double> IfcModelView::UnitFactor(int64_t unit_id, int depth) const {
  if (depth > kMaxChain) return Bad(unit_id, "unit definitions form a cycle");
  Result<const Args*> u = Get(unit_id);
  if (!u.ok()) return u.error();
  const Args& a = **u;
  const std::string& type = TypeOf(unit_id);
  if (type == "IFCSIUNIT") {
    const std::string prefix = Enum(a, 2);
    if (prefix.empty()) return 1.0;
    const double f = PrefixFactor(prefix);
    if (f == 0.0) return Bad(unit_id, "unknown SI prefix ." + prefix + ".");
    return f;
  }
  if (type == "IFCCONVERSIONBASEDUNIT" || type == "IFCCONVERSIONBASEDUNITWITHOFFSET") {
    Result<int64_t> measure = Ref(unit_id, a, 3);
    if (!measure.ok()) return measure.error();
    Result<const Args*> m = Get(*measure, {"IFCMEASUREWITHUNIT"});
    if (!m.ok()) return m.error();
    Result<double> value = Number(*measure, **m, 0);
    Result<int64_t> base = Ref(*measure, **m, 1);
    if (!value.ok()) return value.error();
    if (!base.ok()) return base.error();
    Result<double> base_factor = UnitFactor(*base, depth + 1);
    if (!base_factor.ok()) return base_factor;
    if (*value <= 0) return Bad(unit_id, "conversion factor is not positive");
    return *value * *base_factor;
  }
  return Bad(unit_id, "unsupported unit kind " + type);
}

Status IfcModelView::LoadUnitsAndMap() {
  const std::vector<int64_t> projects = file_.IdsOfType("IFCPROJECT");
  if (projects.empty()) return MakeError(ErrorCode::kInvalidData, file_.name() + ": no IfcProject");
  Result<const Args*> project = Get(projects[0]);
  if (!project.ok()) return project.error();
  if ((*project)->size() > 8 && (*project)->at(8).Ref()) {
    const int64_t assignment = *(*project)->at(8).Ref();
    Result<const Args*> units = Get(assignment, {"IFCUNITASSIGNMENT"});
    if (!units.ok()) return units.error();
    Result<std::vector<int64_t>> list = RefList(assignment, **units, 0);
    if (!list.ok()) return list.error();
    for (int64_t unit : *list) {
      Result<const Args*> u = Get(unit);
      if (!u.ok()) return u.error();
      const std::string kind = Enum(**u, 1);
      if (kind != "LENGTHUNIT" && kind != "PLANEANGLEUNIT") continue;
      Result<double> f = UnitFactor(unit, 0);
      if (!f.ok()) return f.error();
      (kind == "LENGTHUNIT" ? length_unit_ : angle_unit_) = *f;
    }
  }
  return LoadMapConversion();
}

Status IfcModelView::LoadMapConversion() {
  const std::vector<int64_t> maps = file_.IdsOfType("IFCMAPCONVERSION");
  if (maps.empty()) return Status::Ok();
  const int64_t id = maps[0];
  Result<const Args*> mc = Get(id);
  if (!mc.ok()) return mc.error();
  const Args& a = **mc;
  // Eastings/Northings/height are in the target CRS's map unit, or in the
  // project's length unit when the CRS names none.
  double map_unit = length_unit_;
  if (a.size() > 1 && a[1].Ref()) {
    Result<const Args*> crs = Get(*a[1].Ref());
    if (crs.ok() && TypeOf(*a[1].Ref()) == "IFCPROJECTEDCRS" && (*crs)->size() > 6 && (*crs)->at(6).Ref()) {
      Result<double> f = UnitFactor(*(*crs)->at(6).Ref(), 0);
      if (!f.ok()) return f.error();
      map_unit = *f;
    }
  }
  Result<double> e = Number(id, a, 2), n = Number(id, a, 3), h = Number(id, a, 4);
  if (!e.ok()) return e.error();
  if (!n.ok()) return n.error();
  if (!h.ok()) return h.error();
  double abscissa = 1.0, ordinate = 0.0, scale = 1.0;
  if (a.size() > 6 && a[5].Number() && a[6].Number()) { abscissa = *a[5].Number(); ordinate = *a[6].Number(); }
  if (a.size() > 7 && a[7].Number()) scale = *a[7].Number();
  if (!(scale > 0) || std::hypot(abscissa, ordinate) == 0) return Bad(id, "degenerate scale or x axis");
  map_ = Eigen::Translation3d(*e * map_unit, *n * map_unit, *h * map_unit) *
         Eigen::AngleAxisd(std::atan2(ordinate, abscissa), Eigen::Vector3d::UnitZ()) * Eigen::Scaling(scale);
  georeferenced_ = true;
  return Status::Ok();
}

Result<Eigen::Vector3d> IfcModelView::Point(int64_t id) const {
  Result<const Args*> p = Get(id, {"IFCCARTESIANPOINT"});
  if (!p.ok()) return p.error();
  const Args& a = **p;
  if (a.empty() || a[0].kind != StepValue::Kind::kList || a[0].items.size() < 2 || a[0].items.size() > 3)
    return Bad(id, "coordinates are not a list of 2 or 3 numbers");
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < a[0].items.size(); ++i) {
    const std::optional<double> c = a[0].items[i].Number();
    if (!c || !std::isfinite(*c)) return Bad(id, "coordinate is not a finite number");
    v[static_cast<Eigen::Index>(i)] = *c * length_unit_;
  }
  return v;
}

Result<Eigen::Vector3d> IfcModelView::Direction(int64_t id) const {
  Result<const Args*> d = Get(id, {"IFCDIRECTION"});
  if (!d.ok()) return d.error();
  const Args& a = **d;
  if (a.empty() || a[0].kind != StepValue::Kind::kList || a[0].items.size() < 2 || a[0].items.size() > 3)
    return Bad(id, "direction ratios are not a list of 2 or 3 numbers");
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < a[0].items.size(); ++i) {
    const std::optional<double> c = a[0].items[i].Number();
    if (!c || !std::isfinite(*c)) return Bad(id, "direction ratio is not a finite number");
    v[static_cast<Eigen::Index>(i)] = *c;
  }
  if (v.norm() < 1e-300) return Bad(id, "zero direction");
  return v.normalized();
}

Result<Eigen::Affine3d> IfcModelView::Axis2Placement(int64_t id) const {
  Result<const Args*> p = Get(id, {"IFCAXIS2PLACEMENT3D", "IFCAXIS2PLACEMENT2D"});
  if (!p.ok()) return p.error();
  const Args& a = **p;
  const bool three_d = TypeOf(id) == "IFCAXIS2PLACEMENT3D";
  Result<int64_t> loc = Ref(id, a, 0);
  if (!loc.ok()) return loc.error();
  Result<Eigen::Vector3d> origin = Point(*loc);
  if (!origin.ok()) return origin.error();
  Eigen::Vector3d z = Eigen::Vector3d::UnitZ(), x = Eigen::Vector3d::UnitX();
  const size_t ref_index = three_d ? 2 : 1;
  if (three_d && a.size() > 1 && a[1].Ref()) {
    Result<Eigen::Vector3d> d = Direction(*a[1].Ref());
    if (!d.ok()) return d.error();
    z = *d;
  }
  if (a.size() > ref_index && a[ref_index].Ref()) {
    Result<Eigen::Vector3d> d = Direction(*a[ref_index].Ref());
    if (!d.ok()) return d.error();
    x = *d;
  }
  Eigen::Affine3d t = Eigen::Affine3d::Identity();
  t.linear() = FrameFromAxes(z, x);
  t.translation() = *origin;
  return t;
}

Result<Eigen::Affine3d> IfcModelView::TransformationOperator(int64_t id) const {
  Result<const Args*> p = Get(id, {"IFCCARTESIANTRANSFORMATIONOPERATOR3D", "IFCCARTESIANTRANSFORMATIONOPERATOR3DNONUNIFORM",
                                   "IFCCARTESIANTRANSFORMATIONOPERATOR2D", "IFCCARTESIANTRANSFORMATIONOPERATOR2DNONUNIFORM"});
  if (!p.ok()) return p.error();
  const Args& a = **p;
  const std::string& type = TypeOf(id);
  const bool three_d = type.find("3D") != std::string::npos;
  // (Axis1, Axis2, LocalOrigin, Scale [, Axis3 [, Scale2, Scale3]]) in 3D.
  Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY(), z = Eigen::Vector3d::UnitZ();
  const auto dir = [&](size_t i, Eigen::Vector3d& out) -> Status {
    if (i < a.size() && a[i].Ref()) {
      Result<Eigen::Vector3d> d = Direction(*a[i].Ref());
      if (!d.ok()) return d.error();
      out = *d;
    }
    return Status::Ok();
  };
  if (Status st = dir(0, x); !st.ok()) return st.error();
  const bool has_y = a.size() > 1 && a[1].Ref();
  if (Status st = dir(1, y); !st.ok()) return st.error();
  if (three_d) {
    if (Status st = dir(4, z); !st.ok()) return st.error();
  }
  Result<int64_t> loc = Ref(id, a, 2);
  if (!loc.ok()) return loc.error();
  Result<Eigen::Vector3d> origin = Point(*loc);
  if (!origin.ok()) return origin.error();
  double s1 = 1.0, s2 = 1.0, s3 = 1.0;
  if (a.size() > 3 && a[3].Number()) s1 = s2 = s3 = *a[3].Number();
  if (type.ends_with("NONUNIFORM")) {
    if (a.size() > 5 && a[5].Number()) s2 = *a[5].Number();
    if (three_d && a.size() > 6 && a[6].Number()) s3 = *a[6].Number();
  }
  if (!(s1 > 0 && s2 > 0 && s3 > 0)) return Bad(id, "scale is not positive");
  // IFC's BaseAxis rules: Z first (3D), X projected off it, Y completes.
  Eigen::Matrix3d r;
  if (three_d) {
    r = FrameFromAxes(z, x);
  } else {
    r = FrameFromAxes(Eigen::Vector3d::UnitZ(), x);
    if (has_y && r.col(1).dot(y) < 0) r.col(1) = -r.col(1);
  }
  Eigen::Affine3d t = Eigen::Affine3d::Identity();
  t.linear() = r * Eigen::Vector3d(s1, s2, s3).asDiagonal();
  t.translation() = *origin;
  return t;
}

Result<Eigen::Affine3d> IfcModelView::ObjectPlacement(int64_t id) const { return PlacementChain(id, 0); }

Result<Eigen::Affine3d> IfcModelView::PlacementChain(int64_t id, int depth) const {
  if (const auto it = placements_.find(id); it != placements_.end()) return it->second;
  if (depth > kMaxChain) return Bad(id, "placements form a cycle");
  Result<const Args*> p = Get(id);
  if (!p.ok()) return p.error();
  if (TypeOf(id) != "IFCLOCALPLACEMENT")
    return MakeError(ErrorCode::kUnsupportedFormat, Bad(id, "only IfcLocalPlacement is supported").message);
  const Args& a = **p;
  Result<int64_t> rel = Ref(id, a, 1);
  if (!rel.ok()) return rel.error();
  Result<Eigen::Affine3d> local = Axis2Placement(*rel);
  if (!local.ok()) return local;
  Eigen::Affine3d global = map_ * *local;
  if (!a.empty() && a[0].Ref()) {
    Result<Eigen::Affine3d> parent = PlacementChain(*a[0].Ref(), depth + 1);
    if (!parent.ok()) return parent;
    global = *parent * *local;
  }
  placements_.emplace(id, global);
  return global;
}

}  // namespace asbuilt::bim
