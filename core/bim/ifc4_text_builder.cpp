#include "core/bim/ifc4_text_builder.h"

#include "core/bim/ifc_guid.h"
#include "core/bim/step21_text.h"

namespace asbuilt::bim {

Status CheckProjectInfo(const IfcProjectInfo& info) {
  if (!info.origin.allFinite()) return MakeError(ErrorCode::kInvalidArgument, "IFC: origin is not finite");
  for (std::string_view text : {std::string_view(info.project_name), std::string_view(info.site_name),
                                std::string_view(info.building_name), std::string_view(info.storey_name),
                                std::string_view(info.crs), std::string_view(info.timestamp),
                                std::string_view(info.file_name), std::string_view(info.guid_key)}) {
    if (Status s = Ifc4TextBuilder::CheckText("IFC project info", text); !s) return s;
  }
  return Status::Ok();
}

int Ifc4TextBuilder::Add(std::string_view entity) {
  data_ += Ref(next_);
  data_ += '=';
  data_ += entity;
  data_ += ";\n";
  return next_++;
}

// Appends instead of "#" + to_string: GCC 12 -O3 warns falsely (-Wrestrict)
// about a literal + std::string temporary.
std::string Ifc4TextBuilder::Ref(int id) {
  std::string out(1, '#');
  out += std::to_string(id);
  return out;
}

std::string Ifc4TextBuilder::List(const std::vector<int>& ids) {
  std::string out = "(";
  for (size_t i = 0; i < ids.size(); ++i) {
    if (i) out += ',';
    out += Ref(ids[i]);
  }
  return out + ")";
}

std::string Ifc4TextBuilder::Real(double v) { return FormatStepReal(v); }

std::string Ifc4TextBuilder::Triple(const Eigen::Vector3d& v) {
  std::string out = "(";
  out += Real(v.x());
  out += ',';
  out += Real(v.y());
  out += ',';
  out += Real(v.z());
  out += ')';
  return out;
}

std::string Ifc4TextBuilder::Quote(std::string_view text) { return EncodeStepString(text).value(); }

Status Ifc4TextBuilder::CheckText(std::string_view what, std::string_view text) {
  auto encoded = EncodeStepString(text);
  if (!encoded) return MakeError(ErrorCode::kInvalidArgument, std::string(what) + ": " + encoded.error().message);
  return Status::Ok();
}

std::string Ifc4TextBuilder::Guid(std::string_view role) const {
  return Quote(DeterministicIfcGuid(info_.guid_key + "/" + std::string(role)));
}

int Ifc4TextBuilder::Point(const Eigen::Vector3d& p) { return Add("IFCCARTESIANPOINT(" + Triple(p) + ")"); }

int Ifc4TextBuilder::Direction(const Eigen::Vector3d& d) { return Add("IFCDIRECTION(" + Triple(d) + ")"); }

int Ifc4TextBuilder::Placement3d(const Eigen::Vector3d& location, const Eigen::Vector3d& z,
                                 const Eigen::Vector3d& x) {
  return Add("IFCAXIS2PLACEMENT3D(" + Ref(Point(location)) + "," + Ref(Direction(z)) + "," + Ref(Direction(x)) + ")");
}

int Ifc4TextBuilder::LocalPlacement(int parent, int axes) {
  return Add("IFCLOCALPLACEMENT(" + (parent ? Ref(parent) : std::string("$")) + "," + Ref(axes) + ")");
}

void Ifc4TextBuilder::WriteProject() {
  metre_ = Add("IFCSIUNIT(*,.LENGTHUNIT.,$,.METRE.)");
  const int area = Add("IFCSIUNIT(*,.AREAUNIT.,$,.SQUARE_METRE.)");
  const int volume = Add("IFCSIUNIT(*,.VOLUMEUNIT.,$,.CUBIC_METRE.)");
  const int radian = Add("IFCSIUNIT(*,.PLANEANGLEUNIT.,$,.RADIAN.)");
  const int units = Add("IFCUNITASSIGNMENT(" + List({metre_, area, volume, radian}) + ")");
  const int world = Placement3d(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX());
  context_ = Add("IFCGEOMETRICREPRESENTATIONCONTEXT($,'Model',3,1.E-06," + Ref(world) + ",$)");
  body_context_ =
      Add("IFCGEOMETRICREPRESENTATIONSUBCONTEXT('Body','Model',*,*,*,*," + Ref(context_) + ",$,.MODEL_VIEW.,$)");
  project_ = Add("IFCPROJECT(" + Guid("project") + ",$," + Quote(info_.project_name) + ",$,$,$,$,(" + Ref(context_) +
                 ")," + Ref(units) + ")");
  if (!info_.crs.empty()) {
    const int crs = Add("IFCPROJECTEDCRS(" + Quote(info_.crs) + ",$,$,$,$,$," + Ref(metre_) + ")");
    Add("IFCMAPCONVERSION(" + Ref(context_) + "," + Ref(crs) + "," + Real(info_.origin.x()) + "," +
        Real(info_.origin.y()) + "," + Real(info_.origin.z()) + ",1.,0.,1.)");
  }
}

void Ifc4TextBuilder::WriteSpatialStructure() {
  // Without a CRS the site carries the offset; with one, IfcMapConversion does.
  const Eigen::Vector3d site_at = info_.crs.empty() ? info_.origin : Eigen::Vector3d::Zero();
  const auto identity_at = [&](const Eigen::Vector3d& p) {
    return Placement3d(p, Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX());
  };
  const int site_placement = LocalPlacement(0, identity_at(site_at));
  const int site = Add("IFCSITE(" + Guid("site") + ",$," + Quote(info_.site_name) + ",$,$," + Ref(site_placement) +
                       ",$,$,.ELEMENT.,$,$,$,$,$)");
  const int building_placement = LocalPlacement(site_placement, identity_at(Eigen::Vector3d::Zero()));
  const int building = Add("IFCBUILDING(" + Guid("building") + ",$," + Quote(info_.building_name) + ",$,$," +
                           Ref(building_placement) + ",$,$,.ELEMENT.,$,$,$)");
  storey_placement_ = LocalPlacement(building_placement, identity_at(Eigen::Vector3d::Zero()));
  storey_ = Add("IFCBUILDINGSTOREY(" + Guid("storey") + ",$," + Quote(info_.storey_name) + ",$,$," +
                Ref(storey_placement_) + ",$,$,.ELEMENT.,0.)");
  Add("IFCRELAGGREGATES(" + Guid("project-site") + ",$,$,$," + Ref(project_) + ",(" + Ref(site) + "))");
  Add("IFCRELAGGREGATES(" + Guid("site-building") + ",$,$,$," + Ref(site) + ",(" + Ref(building) + "))");
  Add("IFCRELAGGREGATES(" + Guid("building-storey") + ",$,$,$," + Ref(building) + ",(" + Ref(storey_) + "))");
}

std::string Ifc4TextBuilder::Finish() const {
  const std::string stamp = info_.timestamp.empty() ? "1970-01-01T00:00:00" : info_.timestamp;
  std::string out =
      "ISO-10303-21;\nHEADER;\n"
      "FILE_DESCRIPTION(('ViewDefinition [ReferenceView_V1.2]'),'2;1');\n"
      "FILE_NAME(";
  out += Quote(info_.file_name);
  out += ',';
  out += Quote(stamp);
  out += ",(''),(''),'AsBuilt','AsBuilt','');\nFILE_SCHEMA(('IFC4'));\nENDSEC;\nDATA;\n";
  out += data_;
  out += "ENDSEC;\nEND-ISO-10303-21;\n";
  return out;
}

Eigen::Vector3d IfcPerpendicular(const Eigen::Vector3d& d) {
  Eigen::Vector3d::Index axis = 0;
  d.cwiseAbs().minCoeff(&axis);
  const Eigen::Vector3d e = Eigen::Vector3d::Unit(axis);
  return (e - e.dot(d) * d).normalized();
}

}  // namespace asbuilt::bim
