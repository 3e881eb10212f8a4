#include "core/bim/ifc4_pipe_writer.h"

#include <Eigen/Geometry>
#include <cmath>
#include <set>
#include <string_view>
#include <vector>

#include "core/io/base/file_writer.h"

namespace asbuilt::bim {
namespace {

Error PipeError(const IfcPipe& pipe, std::string_view reason) {
  return MakeError(ErrorCode::kInvalidArgument,
                   "IFC pipe '" + pipe.id + "': " + std::string(reason));
}

Status CheckText(std::string_view what, std::string_view text) { return Ifc4TextBuilder::CheckText(what, text); }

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
  if (Status s = CheckProjectInfo(info); !s) return s;
  std::set<std::string_view> ids;
  for (const IfcPipe& pipe : pipes) {
    if (Status s = ValidatePipe(pipe); !s) return s;
    if (!ids.insert(pipe.id).second) return PipeError(pipe, "id is used twice (GlobalIds would collide)");
  }
  return Status::Ok();
}

class Ifc4PipeFile {
 public:
  Ifc4PipeFile(std::span<const IfcPipe> pipes, const IfcProjectInfo& info) : pipes_(pipes), info_(info) {}

  std::string Build() {
    b_.WriteProject();
    b_.WriteSpatialStructure();
    std::vector<int> segments;
    for (const IfcPipe& pipe : pipes_) segments.push_back(WritePipe(pipe));
    b_.Add("IFCRELCONTAINEDINSPATIALSTRUCTURE(" + b_.Guid("contains") + ",$,$,$," + Ifc4TextBuilder::List(segments) +
           "," + Ref(b_.storey()) + ")");
    return b_.Finish();
  }

 private:
  static std::string Ref(int id) { return Ifc4TextBuilder::Ref(id); }
  static std::string Q(std::string_view text) { return Ifc4TextBuilder::Quote(text); }
  static std::string R(double v) { return Ifc4TextBuilder::Real(v); }

  int WritePipe(const IfcPipe& pipe) {
    const Eigen::Vector3d d = pipe.direction.normalized();
    // Local to the origin: computed in double, exact to ~1e-10 m at 4e6 m.
    const int axes = b_.Placement3d(pipe.start - info_.origin, d, IfcPerpendicular(d));
    const int placement = b_.LocalPlacement(b_.storey_placement(), axes);
    const int profile_axes = b_.Add("IFCAXIS2PLACEMENT2D(" + Ref(b_.Add("IFCCARTESIANPOINT((0.,0.))")) + ",$)");
    const int profile = b_.Add("IFCCIRCLEPROFILEDEF(.AREA.,$," + Ref(profile_axes) + "," + R(pipe.radius) + ")");
    const int solid_axes = b_.Add("IFCAXIS2PLACEMENT3D(" + Ref(b_.Point(Eigen::Vector3d::Zero())) + ",$,$)");
    const int solid = b_.Add("IFCEXTRUDEDAREASOLID(" + Ref(profile) + "," + Ref(solid_axes) + "," +
                             Ref(b_.Direction(Eigen::Vector3d::UnitZ())) + "," + R(pipe.length) + ")");
    const int body = b_.Add("IFCSHAPEREPRESENTATION(" + Ref(b_.body_context()) + ",'Body','SweptSolid',(" +
                            Ref(solid) + "))");
    const int shape = b_.Add("IFCPRODUCTDEFINITIONSHAPE($,$,(" + Ref(body) + "))");
    const int segment = b_.Add("IFCPIPESEGMENT(" + b_.Guid("pipe/" + pipe.id) + ",$," + Q(pipe.id) + ",$,$," +
                               Ref(placement) + "," + Ref(shape) + "," + Q(pipe.id) + ",.RIGIDSEGMENT.)");
    WriteProperties(pipe, segment);
    return segment;
  }

  int Property(std::string_view name, const std::string& value) {
    return b_.Add("IFCPROPERTYSINGLEVALUE(" + Q(name) + ",$," + value + ",$)");
  }

  void PropertySet(std::string_view name, const IfcPipe& pipe, int segment, const std::vector<int>& props) {
    if (props.empty()) return;
    const std::string role = std::string(name) + "/" + pipe.id;
    const int pset = b_.Add("IFCPROPERTYSET(" + b_.Guid("pset/" + role) + ",$," + Q(name) + ",$," +
                             Ifc4TextBuilder::List(props) + ")");
    b_.Add("IFCRELDEFINESBYPROPERTIES(" + b_.Guid("defines/" + role) + ",$,$,$,(" + Ref(segment) + ")," +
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
  Ifc4TextBuilder b_{info_};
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
