#include <algorithm>
#include <vector>

#include "core/io/base/file_writer.h"
#include "core/io/base/output_names.h"
#include "core/io/ply/ply_format.h"
#include "core/io/ply/ply_header.h"
#include "core/io/base/point_record_encoder.h"

namespace asbuilt::io {
namespace {

constexpr const char* kStage = "write ply";

std::vector<EncodedField> PlyOutputFields(const PointCloud& cloud, bool double_coordinates) {
  std::vector<EncodedField> fields;
  OutputNames names;
  auto add = [&](const char* name, ScalarType type, PointTarget target) {
    names.Reserve(name);
    fields.push_back({name, type, target, 0});
  };
  const ScalarType coord = double_coordinates ? ScalarType::kFloat64 : ScalarType::kFloat32;
  add("x", coord, PointTarget::kX);
  add("y", coord, PointTarget::kY);
  add("z", coord, PointTarget::kZ);
  if (cloud.has_normals()) {
    add("nx", ScalarType::kFloat32, PointTarget::kNormalX);
    add("ny", ScalarType::kFloat32, PointTarget::kNormalY);
    add("nz", ScalarType::kFloat32, PointTarget::kNormalZ);
  }
  if (cloud.has_colors()) {
    // uchar is what every viewer expects; ushort only when 8 bits would lose data.
    const ScalarType c = ColorsAre8Bit(cloud) ? ScalarType::kUInt8 : ScalarType::kUInt16;
    add("red", c, PointTarget::kRed);
    add("green", c, PointTarget::kGreen);
    add("blue", c, PointTarget::kBlue);
  }
  if (cloud.has_intensity()) add("intensity", ScalarType::kFloat32, PointTarget::kIntensity);
  if (cloud.has_curvature()) add("curvature", ScalarType::kFloat32, PointTarget::kCurvature);
  if (cloud.has_labels()) add("label", ScalarType::kInt32, PointTarget::kLabel);
  if (cloud.has_object_ids()) add("object_id", ScalarType::kInt32, PointTarget::kObjectId);
  for (size_t k = 0; k < cloud.extra_fields().size(); ++k) {
    const ScalarField& f = cloud.extra_fields()[k];
    // PLY has no 64-bit integer type: such fields go out as double.
    const bool wide = f.type() == ScalarType::kInt64 || f.type() == ScalarType::kUInt64;
    fields.push_back({names.Unique(f.name()), wide ? ScalarType::kFloat64 : f.type(),
                      PointTarget::kExtra, k});
  }
  return fields;
}

PlyHeader MakeHeader(const PointCloud& cloud, PlyEncoding encoding,
                     const std::vector<EncodedField>& fields) {
  PlyHeader header;
  header.encoding = encoding;
  header.comments.push_back("written by AsBuilt");
  header.coordinate_system = cloud.coordinate_system();
  header.coordinate_system.crs = OneLine(header.coordinate_system.crs);
  PlyElement vertex;
  vertex.name = "vertex";
  vertex.count = cloud.size();
  for (const auto& f : fields) vertex.properties.push_back({f.name, f.type, false, ScalarType::kUInt8});
  header.elements.push_back(std::move(vertex));
  return header;
}

}  // namespace

Status WritePly(const std::string& path, const PointCloud& cloud, const WriteOptions& options) {
  PlyEncoding encoding = PlyEncoding::kBinaryLittleEndian;
  switch (options.encoding) {
    case Encoding::kBinary: encoding = PlyEncoding::kBinaryLittleEndian; break;
    case Encoding::kBinaryBigEndian: encoding = PlyEncoding::kBinaryBigEndian; break;
    case Encoding::kAscii: encoding = PlyEncoding::kAscii; break;
    case Encoding::kBinaryCompressed:
      return MakeError(ErrorCode::kInvalidArgument,
                       path + ": PLY has no binary_compressed encoding (use binary or ascii)");
  }
  if (Status s = CheckWritable(path, cloud); !s.ok()) return s;

  const bool use_double = UseDoubleCoordinates(cloud, options.precision);
  const PointRecordEncoder encoder(cloud, PlyOutputFields(cloud, use_double),
                                   encoding == PlyEncoding::kBinaryBigEndian);
  auto created = FileWriter::Create(path);
  if (!created.ok()) return created.error();
  FileWriter& out = **created;
  out.Write(FormatPlyHeader(MakeHeader(cloud, encoding, encoder.fields())));

  if (Status s = WriteEncodedPoints(encoder, cloud.size(), encoding == PlyEncoding::kAscii, out,
                                    options.progress, kStage, path);
      !s.ok()) {
    return s;
  }
  return out.Commit();
}

}  // namespace asbuilt::io
