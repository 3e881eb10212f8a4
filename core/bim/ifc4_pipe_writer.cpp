#include "core/bim/ifc4_pipe_writer.h"

#include <Eigen/Geometry>
#include <cmath>
#include <set>
#include <string_view>
#include <vector>

#include "core/bim/ifc_guid.h"
#include "core/bim/step21_text.h"
#include "core/io/base/file_writer.h"

namespace asbuilt::bim {
namespace {

Error PipeError(const IfcPipe& pipe, std::string_view reason) {
  return MakeError(ErrorCode::kInvalidArgument,
                   "IFC pipe '" + pipe.id + "': " + std::string(reason));
}

Status CheckText(std::string_view what, std::string_view text) {
  auto encoded = EncodeStepString(text);
  if (!encoded) return MakeError(ErrorCode::kInvalidArgument, std::string(what) + ": " + encoded.error().message);
  return Status::Ok();
}

Status ValidatePipe(const IfcPipe& pipe) {
  if (pipe.id.empty()) return PipeError(pipe, "has no id");
  if (Status s = CheckText("IFC pipe id", pipe.id); !s) return s;
  if (!pipe.start.allFinite()) return PipeError(pipe, "start is not finite");
  if (!pipe.direction.allFinite() || pipe.direction.norm() < 1e-12)
    return PipeError(pipe, "direction is zero or not finite");
  if (!std::isfinite(pipe.radius) || pipe.radius <= 0) return PipeError(pipe, "radius must be finite and > 0");
  if (!std::isfinite(pipe.length) || pipe.length <= 0) return PipeError(pipe, "length must be finite and > 0");
  if (Status s = CheckText("IFC pipe '" + pipe.id + "' standard", pipe.standard); !s) return s;
  if (Status s = CheckText("IFC pipe '" + pipe.id + "' nominal size", pipe.nominal_size); !s) return s;
  return Status::Ok();
}

Status Validate(std::span<const IfcPipe> pipes, const IfcProjectInfo& info) {
  if (pipes.empty()) return MakeError(ErrorCode::kInvalidArgument, "IFC: no pipes to write");
  if (!info.origin.allFinite()) return MakeError(ErrorCode::kInvalidArgument, "IFC: origin is not finite");
  for (std::string_view text : {std::string_view(info.project_name), std::string_view(info.site_name),
                                std::string_view(info.building_name), std::string_view(info.storey_name),
                                std::string_view(info.crs), std::string_view(info.timestamp),
                                std::string_view(info.file_name)})
    if (Status s = CheckText("IFC project info", text); !s) return s;
  std::set<std::string_view> ids;
  for (const IfcPipe& pipe : pipes) {
    if (Status s = ValidatePipe(pipe); !s) return s;
    if (!ids.insert(pipe.id).second) return PipeError(pipe, "id is used twice (GlobalIds would collide)");
  }
  return Status::Ok();
}

std::string Q(std::string_view text) { return EncodeStepString(text).value(); }  // validated before
std::string R(double v) { return FormatStepReal(v); }
// Appends instead of "#" + to_string: GCC 12 -O3 warns falsely (-Wrestrict)
// about a literal + std::string temporary.
std::string Ref(int id) {
  std::string out(1, '#');
  out += std::to_string(id);
  return out;
}
std::string Triple(const Eigen::Vector3d& v) { return "(" + R(v.x()) + "," + R(v.y()) + "," + R(v.z()) + ")"; }

// Numbered entity lines of the DATA section.
class DataSection {
 public:
  int Add(std::string_view entity) {
    text_ += Ref(next_);
    text_ += '=';
    text_ += entity;
    text_ += ";\n";
    return next_++;
  }
  const std::string& text() const { return text_; }

 private:
  std::string text_;
  int next_ = 1;
};

// A unit vector perpendicular to d, from the world axis least aligned with
// it, so the pipe's local X is deterministic.
Eigen::Vector3d Perpendicular(const Eigen::Vector3d& d) {
  Eigen::Vector3d::Index axis = 0;
  d.cwiseAbs().minCoeff(&axis);
  const Eigen::Vector3d e = Eigen::Vector3d::Unit(axis);
  return (e - e.dot(d) * d).normalized();
}

class Ifc4PipeFile {
 public:
  Ifc4PipeFile(std::span<const IfcPipe> pipes, const IfcProjectInfo& info) : pipes_(pipes), info_(info) {}

  std::string Build() {
    WriteContextAndUnits();
    WriteSpatialStructure();
    std::vector<int> segments;
    for (const IfcPipe& pipe : pipes_) segments.push_back(WritePipe(pipe));
    data_.Add("IFCRELCONTAINEDINSPATIALSTRUCTURE(" + Guid("contains") + ",$,$,$," + List(segments) + "," +
              Ref(storey_) + ")");
    return Header() + "DATA;\n" + data_.text() + "ENDSEC;\nEND-ISO-10303-21;\n";
  }

 private:
  std::string Guid(std::string_view role) const { return Q(DeterministicIfcGuid(info_.guid_key + "/" + std::string(role))); }
  static std::string List(const std::vector<int>& ids) {
    std::string out = "(";
    for (size_t i = 0; i < ids.size(); ++i) {
      if (i) out += ',';
      out += Ref(ids[i]);
    }
    return out + ")";
  }
  int Point(const Eigen::Vector3d& p) { return data_.Add("IFCCARTESIANPOINT(" + Triple(p) + ")"); }
  int Direction(const Eigen::Vector3d& d) { return data_.Add("IFCDIRECTION(" + Triple(d) + ")"); }
  int Placement3d(const Eigen::Vector3d& location, const Eigen::Vector3d& z, const Eigen::Vector3d& x) {
    return data_.Add("IFCAXIS2PLACEMENT3D(" + Ref(Point(location)) + "," + Ref(Direction(z)) + "," +
                     Ref(Direction(x)) + ")");
  }
  int LocalPlacement(int parent, int axes) {
    return data_.Add("IFCLOCALPLACEMENT(" + (parent ? Ref(parent) : std::string("$")) + "," + Ref(axes) + ")");
  }

  std::string Header() const {
    const std::string stamp = info_.timestamp.empty() ? "1970-01-01T00:00:00" : info_.timestamp;
    return "ISO-10303-21;\nHEADER;\n"
           "FILE_DESCRIPTION(('ViewDefinition [ReferenceView_V1.2]'),'2;1');\n"
           "FILE_NAME(" + Q(info_.file_name) + "," + Q(stamp) + ",(''),(''),'AsBuilt','AsBuilt','');\n"
           "FILE_SCHEMA(('IFC4'));\nENDSEC;\n";
  }

  void WriteContextAndUnits() {
    const int metre = data_.Add("IFCSIUNIT(*,.LENGTHUNIT.,$,.METRE.)");
    const int area = data_.Add("IFCSIUNIT(*,.AREAUNIT.,$,.SQUARE_METRE.)");
    const int volume = data_.Add("IFCSIUNIT(*,.VOLUMEUNIT.,$,.CUBIC_METRE.)");
    const int radian = data_.Add("IFCSIUNIT(*,.PLANEANGLEUNIT.,$,.RADIAN.)");
    units_ = data_.Add("IFCUNITASSIGNMENT(" + List({metre, area, volume, radian}) + ")");
    const int world = Placement3d(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX());
    context_ = data_.Add("IFCGEOMETRICREPRESENTATIONCONTEXT($,'Model',3,1.E-06," + Ref(world) + ",$)");
    body_context_ = data_.Add("IFCGEOMETRICREPRESENTATIONSUBCONTEXT('Body','Model',*,*,*,*," + Ref(context_) +
                              ",$,.MODEL_VIEW.,$)");
    project_ = data_.Add("IFCPROJECT(" + Guid("project") + ",$," + Q(info_.project_name) + ",$,$,$,$,(" +
                         Ref(context_) + ")," + Ref(units_) + ")");
    if (!info_.crs.empty()) {
      const int crs = data_.Add("IFCPROJECTEDCRS(" + Q(info_.crs) + ",$,$,$,$,$," + Ref(metre) + ")");
      data_.Add("IFCMAPCONVERSION(" + Ref(context_) + "," + Ref(crs) + "," + R(info_.origin.x()) + "," +
                R(info_.origin.y()) + "," + R(info_.origin.z()) + ",1.,0.,1.)");
    }
  }

  void WriteSpatialStructure() {
    // Without a CRS the site carries the offset; with one, IfcMapConversion does.
    const Eigen::Vector3d site_at = info_.crs.empty() ? info_.origin : Eigen::Vector3d::Zero();
    const auto identity_at = [&](const Eigen::Vector3d& p) {
      return Placement3d(p, Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX());
    };
    site_placement_ = LocalPlacement(0, identity_at(site_at));
    const int site = data_.Add("IFCSITE(" + Guid("site") + ",$," + Q(info_.site_name) + ",$,$," +
                               Ref(site_placement_) + ",$,$,.ELEMENT.,$,$,$,$,$)");
    const int building_placement = LocalPlacement(site_placement_, identity_at(Eigen::Vector3d::Zero()));
    const int building = data_.Add("IFCBUILDING(" + Guid("building") + ",$," + Q(info_.building_name) + ",$,$," +
                                   Ref(building_placement) + ",$,$,.ELEMENT.,$,$,$)");
    storey_placement_ = LocalPlacement(building_placement, identity_at(Eigen::Vector3d::Zero()));
    storey_ = data_.Add("IFCBUILDINGSTOREY(" + Guid("storey") + ",$," + Q(info_.storey_name) + ",$,$," +
                        Ref(storey_placement_) + ",$,$,.ELEMENT.,0.)");
    data_.Add("IFCRELAGGREGATES(" + Guid("project-site") + ",$,$,$," + Ref(project_) + ",(" + Ref(site) + "))");
    data_.Add("IFCRELAGGREGATES(" + Guid("site-building") + ",$,$,$," + Ref(site) + ",(" + Ref(building) + "))");
    data_.Add("IFCRELAGGREGATES(" + Guid("building-storey") + ",$,$,$," + Ref(building) + ",(" + Ref(storey_) + "))");
  }

  int WritePipe(const IfcPipe& pipe) {
    const Eigen::Vector3d d = pipe.direction.normalized();
    // Local to the origin: computed in double, exact to ~1e-10 m at 4e6 m.
    const int axes = Placement3d(pipe.start - info_.origin, d, Perpendicular(d));
    const int placement = LocalPlacement(storey_placement_, axes);
    const int profile_axes = data_.Add("IFCAXIS2PLACEMENT2D(" + Ref(data_.Add("IFCCARTESIANPOINT((0.,0.))")) + ",$)");
    const int profile = data_.Add("IFCCIRCLEPROFILEDEF(.AREA.,$," + Ref(profile_axes) + "," + R(pipe.radius) + ")");
    const int solid_axes = data_.Add("IFCAXIS2PLACEMENT3D(" + Ref(Point(Eigen::Vector3d::Zero())) + ",$,$)");
    const int solid = data_.Add("IFCEXTRUDEDAREASOLID(" + Ref(profile) + "," + Ref(solid_axes) + "," +
                                Ref(Direction(Eigen::Vector3d::UnitZ())) + "," + R(pipe.length) + ")");
    const int body = data_.Add("IFCSHAPEREPRESENTATION(" + Ref(body_context_) + ",'Body','SweptSolid',(" +
                               Ref(solid) + "))");
    const int shape = data_.Add("IFCPRODUCTDEFINITIONSHAPE($,$,(" + Ref(body) + "))");
    const int segment = data_.Add("IFCPIPESEGMENT(" + Guid("pipe/" + pipe.id) + ",$," + Q(pipe.id) + ",$,$," +
                                  Ref(placement) + "," + Ref(shape) + "," + Q(pipe.id) + ",.RIGIDSEGMENT.)");
    WriteProperties(pipe, segment);
    return segment;
  }

  int Property(std::string_view name, const std::string& value) {
    return data_.Add("IFCPROPERTYSINGLEVALUE(" + Q(name) + ",$," + value + ",$)");
  }

  void PropertySet(std::string_view name, const IfcPipe& pipe, int segment, const std::vector<int>& props) {
    if (props.empty()) return;
    const std::string role = std::string(name) + "/" + pipe.id;
    const int pset = data_.Add("IFCPROPERTYSET(" + Guid("pset/" + role) + ",$," + Q(name) + ",$," + List(props) + ")");
    data_.Add("IFCRELDEFINESBYPROPERTIES(" + Guid("defines/" + role) + ",$,$,$,(" + Ref(segment) + ")," +
              Ref(pset) + ")");
  }

  void WriteProperties(const IfcPipe& pipe, int segment) {
    const auto length = [](double v) { return "IFCPOSITIVELENGTHMEASURE(" + R(v) + ")"; };
    const auto positive = [](double v) { return std::isfinite(v) && v > 0; };
    std::vector<int> common;
    if (positive(pipe.nominal_diameter_m)) common.push_back(Property("NominalDiameter", length(pipe.nominal_diameter_m)));
    if (positive(pipe.outside_diameter_m)) common.push_back(Property("OuterDiameter", length(pipe.outside_diameter_m)));
    PropertySet("Pset_PipeSegmentTypeCommon", pipe, segment, common);

    std::vector<int> fit{Property("FittedRadius", length(pipe.radius))};
    if (std::isfinite(pipe.rms_m) && pipe.rms_m >= 0)
      fit.push_back(Property("Rms", "IFCLENGTHMEASURE(" + R(pipe.rms_m) + ")"));
    if (std::isfinite(pipe.max_deviation_m) && pipe.max_deviation_m >= 0)
      fit.push_back(Property("MaxDeviation", "IFCLENGTHMEASURE(" + R(pipe.max_deviation_m) + ")"));
    if (pipe.inliers >= 0) fit.push_back(Property("Inliers", "IFCINTEGER(" + std::to_string(pipe.inliers) + ")"));
    if (!pipe.standard.empty()) fit.push_back(Property("Standard", "IFCLABEL(" + Q(pipe.standard) + ")"));
    if (!pipe.nominal_size.empty()) fit.push_back(Property("NominalSize", "IFCLABEL(" + Q(pipe.nominal_size) + ")"));
    PropertySet("Pset_AsBuiltFit", pipe, segment, fit);
  }

  std::span<const IfcPipe> pipes_;
  const IfcProjectInfo& info_;
  DataSection data_;
  int units_ = 0, context_ = 0, body_context_ = 0, project_ = 0;
  int site_placement_ = 0, storey_placement_ = 0, storey_ = 0;
};

}  // namespace

Result<std::string> Ifc4PipesText(std::span<const IfcPipe> pipes, const IfcProjectInfo& info) {
  if (Status s = Validate(pipes, info); !s) return s.error();
  return Ifc4PipeFile(pipes, info).Build();
}

Status WriteIfc4Pipes(const std::string& path, std::span<const IfcPipe> pipes, const IfcProjectInfo& info) {
  auto text = Ifc4PipesText(pipes, info);
  if (!text) return text.error();
  auto writer = io::FileWriter::Create(path);
  if (!writer) return writer.error();
  (*writer)->Write(*text);
  return (*writer)->Commit();
}

}  // namespace asbuilt::bim
