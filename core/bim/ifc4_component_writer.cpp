#include "core/bim/ifc4_component_writer.h"

#include <cmath>

#include "core/bim/ifc_guid.h"
#include "core/bim/step21_text.h"

namespace asbuilt::bim {
namespace {

Status Check(bool ok, const std::string& what) {
  return ok ? Status::Ok() : Status(MakeError(ErrorCode::kInvalidArgument, "IFC component: " + what));
}

Status ValidateComponent(const IfcComponent& c, const IfcProjectInfo& info) {
  if (Status s = Check(!c.faces.empty(), "no faces"); !s.ok()) return s;
  for (size_t f = 0; f < c.faces.size(); ++f) {
    if (Status s = Check(c.faces[f].size() >= 3, "face " + std::to_string(f) + " has fewer than 3 vertices"); !s.ok()) {
      return s;
    }
    for (const auto& v : c.faces[f]) {
      if (Status s = Check(v.allFinite(), "face " + std::to_string(f) + " has a non-finite vertex"); !s.ok()) return s;
    }
  }
  for (const auto& [name, value] : c.lengths) {
    if (Status s = Check(std::isfinite(value) && value >= 0, "length " + name + " is negative or not finite"); !s.ok()) {
      return s;
    }
  }
  if (Status s = Check(info.origin.allFinite(), "origin is not finite"); !s.ok()) return s;
  for (const std::string* text : {&c.id, &c.object_type, &info.project_name, &info.crs, &info.file_name}) {
    if (!EncodeStepString(*text).ok()) return MakeError(ErrorCode::kInvalidArgument, "IFC component: text is not UTF-8");
  }
  for (const auto& l : c.lengths) {
    if (!EncodeStepString(l.first).ok()) return MakeError(ErrorCode::kInvalidArgument, "IFC component: text is not UTF-8");
  }
  return Status::Ok();
}

// The DATA section as numbered instances; each helper returns the instance number.
class ComponentFile {
 public:
  ComponentFile(const IfcComponent& c, const IfcProjectInfo& info) : c_(c), info_(info) {}

  std::string Text() {
    const int storey = Spatial(Project());
    const int beam = Beam();
    Emit("IFCRELCONTAINEDINSPATIALSTRUCTURE(" + Gid("contained") + ",$,$,$,(" + N(beam) + ")," + N(storey) + ")");
    Properties(beam);
    const std::string stamp = info_.timestamp.empty() ? "1970-01-01T00:00:00" : info_.timestamp;
    return "ISO-10303-21;\nHEADER;\nFILE_DESCRIPTION(('ViewDefinition [ReferenceView_V1.2]'),'2;1');\n"
           "FILE_NAME(" + S(info_.file_name) + "," + S(stamp) + ",(''),(''),'AsBuilt','AsBuilt','');\n"
           "FILE_SCHEMA(('IFC4'));\nENDSEC;\nDATA;\n" + data_ + "ENDSEC;\nEND-ISO-10303-21;\n";
  }

 private:
  static std::string N(int id) {
    std::string s(1, '#');
    s += std::to_string(id);
    return s;
  }
  static std::string S(const std::string& text) { return EncodeStepString(text).value(); }
  static std::string P3(const Eigen::Vector3d& v) {
    std::string s = "(";  // appended: GCC 12 -O3 warns -Wrestrict on "(" + std::string
    s += FormatStepReal(v.x());
    s += ',';
    s += FormatStepReal(v.y());
    s += ',';
    s += FormatStepReal(v.z());
    s += ')';
    return s;
  }
  std::string Gid(const std::string& role) const { return S(DeterministicIfcGuid(info_.guid_key + "/component/" + role)); }
  int Emit(const std::string& entity) {
    data_ += N(next_) + "=" + entity + ";\n";
    return next_++;
  }
  int Axes(const Eigen::Vector3d& at) { return Emit("IFCAXIS2PLACEMENT3D(" + N(Emit("IFCCARTESIANPOINT(" + P3(at) + ")")) + ",$,$)"); }
  int Placement(int parent, const Eigen::Vector3d& at) {
    return Emit("IFCLOCALPLACEMENT(" + (parent > 0 ? N(parent) : std::string("$")) + "," + N(Axes(at)) + ")");
  }

  int Project() {
    const int m = Emit("IFCSIUNIT(*,.LENGTHUNIT.,$,.METRE.)");
    const int units = Emit("IFCUNITASSIGNMENT((" + N(m) + "," + N(Emit("IFCSIUNIT(*,.AREAUNIT.,$,.SQUARE_METRE.)")) + "," +
                           N(Emit("IFCSIUNIT(*,.PLANEANGLEUNIT.,$,.RADIAN.)")) + "))");
    context_ = Emit("IFCGEOMETRICREPRESENTATIONCONTEXT($,'Model',3,1.E-06," + N(Axes(Eigen::Vector3d::Zero())) + ",$)");
    body_ = Emit("IFCGEOMETRICREPRESENTATIONSUBCONTEXT('Body','Model',*,*,*,*," + N(context_) + ",$,.MODEL_VIEW.,$)");
    const int project = Emit("IFCPROJECT(" + Gid("project") + ",$," + S(info_.project_name) + ",$,$,$,$,(" +
                             N(context_) + ")," + N(units) + ")");
    if (!info_.crs.empty()) {
      const int crs = Emit("IFCPROJECTEDCRS(" + S(info_.crs) + ",$,$,$,$,$," + N(m) + ")");
      Emit("IFCMAPCONVERSION(" + N(context_) + "," + N(crs) + "," + FormatStepReal(info_.origin.x()) + "," +
           FormatStepReal(info_.origin.y()) + "," + FormatStepReal(info_.origin.z()) + ",1.,0.,1.)");
    }
    return project;
  }

  // Site (carrying the origin when there is no CRS), building, storey; returns the storey.
  int Spatial(int project) {
    const int site_at = Placement(0, info_.crs.empty() ? info_.origin : Eigen::Vector3d::Zero());
    const int site = Emit("IFCSITE(" + Gid("site") + ",$," + S(info_.site_name) + ",$,$," + N(site_at) +
                          ",$,$,.ELEMENT.,$,$,$,$,$)");
    const int building_at = Placement(site_at, Eigen::Vector3d::Zero());
    const int building = Emit("IFCBUILDING(" + Gid("building") + ",$," + S(info_.building_name) + ",$,$," +
                              N(building_at) + ",$,$,.ELEMENT.,$,$,$)");
    storey_at_ = Placement(building_at, Eigen::Vector3d::Zero());
    const int storey = Emit("IFCBUILDINGSTOREY(" + Gid("storey") + ",$," + S(info_.storey_name) + ",$,$," +
                            N(storey_at_) + ",$,$,.ELEMENT.,0.)");
    const std::pair<int, int> parent_child[] = {{project, site}, {site, building}, {building, storey}};
    for (const auto& [parent, child] : parent_child) {
      Emit("IFCRELAGGREGATES(" + Gid("aggregates/" + std::to_string(child)) + ",$,$,$," + N(parent) + ",(" + N(child) + "))");
    }
    return storey;
  }

  int Beam() {
    std::string faces;
    for (const auto& face : c_.faces) {
      std::string points;
      for (const auto& v : face) {
        if (!points.empty()) points += ',';
        points += N(Emit("IFCCARTESIANPOINT(" + P3(v - info_.origin) + ")"));
      }
      const int loop = Emit("IFCPOLYLOOP((" + points + "))");
      const int bound = Emit("IFCFACEOUTERBOUND(" + N(loop) + ",.T.)");
      if (!faces.empty()) faces += ',';
      faces += N(Emit("IFCFACE((" + N(bound) + "))"));
    }
    const int shell = Emit("IFCCONNECTEDFACESET((" + faces + "))");
    const int model = Emit("IFCFACEBASEDSURFACEMODEL((" + N(shell) + "))");
    const int rep = Emit("IFCSHAPEREPRESENTATION(" + N(body_) + ",'Body','SurfaceModel',(" + N(model) + "))");
    const int shape = Emit("IFCPRODUCTDEFINITIONSHAPE($,$,(" + N(rep) + "))");
    const int placed = Placement(storey_at_, Eigen::Vector3d::Zero());
    return Emit("IFCBEAM(" + Gid("beam/" + c_.id) + ",$," + S(c_.id) + ",$," + S(c_.object_type) + "," + N(placed) +
                "," + N(shape) + "," + S(c_.id) + ",.USERDEFINED.)");
  }

  void Properties(int beam) {
    std::string props;
    const auto add = [&](const std::string& name, const std::string& value) {
      props += (props.empty() ? "" : ",") + N(Emit("IFCPROPERTYSINGLEVALUE(" + S(name) + ",$," + value + ",$)"));
    };
    for (const auto& [name, value] : c_.lengths) add(name, "IFCLENGTHMEASURE(" + FormatStepReal(value) + ")");
    add("FaceCount", "IFCINTEGER(" + std::to_string(c_.faces.size()) + ")");
    add("Partial", c_.partial ? "IFCBOOLEAN(.T.)" : "IFCBOOLEAN(.F.)");
    const int pset = Emit("IFCPROPERTYSET(" + Gid("pset") + ",$,'Pset_AsBuiltMeasurement',$,(" + props + "))");
    Emit("IFCRELDEFINESBYPROPERTIES(" + Gid("defines") + ",$,$,$,(" + N(beam) + ")," + N(pset) + ")");
  }

  const IfcComponent& c_;
  const IfcProjectInfo& info_;
  std::string data_;
  int next_ = 1;
  int context_ = 0, body_ = 0, storey_at_ = 0;
};

}  // namespace

Result<std::string> Ifc4ComponentText(const IfcComponent& component, const IfcProjectInfo& info) {
  if (Status s = ValidateComponent(component, info); !s.ok()) return s.error();
  return ComponentFile(component, info).Text();
}

}  // namespace asbuilt::bim
