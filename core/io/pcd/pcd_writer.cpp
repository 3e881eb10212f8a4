#include <algorithm>
#include <vector>

#include "core/io/base/endian.h"
#include "core/io/base/file_writer.h"
#include "core/io/pcd/lzf.h"
#include "core/io/pcd/pcd_format.h"
#include "core/io/pcd/pcd_header.h"
#include "core/io/base/output_names.h"
#include "core/io/base/point_record_encoder.h"

namespace asbuilt::io {
namespace {

constexpr const char* kStage = "write pcd";

std::vector<EncodedField> PcdOutputFields(const PointCloud& cloud, bool double_coordinates, PcdData data) {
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
    add("normal_x", ScalarType::kFloat32, PointTarget::kNormalX);
    add("normal_y", ScalarType::kFloat32, PointTarget::kNormalY);
    add("normal_z", ScalarType::kFloat32, PointTarget::kNormalZ);
  }
  if (cloud.has_curvature()) add("curvature", ScalarType::kFloat32, PointTarget::kCurvature);
  // PCL packs colour into the bits of a float ("rgb", F 4); in ascii it
  // declares it U 4 and prints the integer, which is what its reader expects.
  if (cloud.has_colors()) {
    add("rgb", data == PcdData::kAscii ? ScalarType::kUInt32 : ScalarType::kFloat32, PointTarget::kPackedRgb);
  }
  if (cloud.has_intensity()) add("intensity", ScalarType::kFloat32, PointTarget::kIntensity);
  if (cloud.has_labels()) add("label", ScalarType::kUInt32, PointTarget::kLabel);
  if (cloud.has_object_ids()) add("object_id", ScalarType::kInt32, PointTarget::kObjectId);
  for (size_t k = 0; k < cloud.extra_fields().size(); ++k) {
    const ScalarField& f = cloud.extra_fields()[k];
    fields.push_back({names.Unique(f.name() == "_" ? "field" : f.name()), f.type(), PointTarget::kExtra, k});
  }
  return fields;
}

PcdHeader MakeHeader(const PointCloud& cloud, PcdData data, const std::vector<EncodedField>& fields) {
  PcdHeader header;
  header.comments.push_back("written by AsBuilt");
  if (cloud.has_colors()) {
    header.comments.push_back("colour: 16-bit channels reduced to 8 bits (packed rgb, PCL style)");
  }
  header.coordinate_system = cloud.coordinate_system();
  header.coordinate_system.crs = OneLine(header.coordinate_system.crs);
  size_t offset = 0;
  for (const auto& f : fields) {
    PcdField pf;
    pf.name = f.name;
    PcdTypeOf(f.type, pf.type, pf.size);
    pf.scalar_type = f.type;
    pf.offset = offset;
    offset += pf.size;
    header.fields.push_back(std::move(pf));
  }
  header.point_size = offset;
  header.width = cloud.size();
  header.height = 1;
  header.points = cloud.size();
  header.data = data;
  return header;
}

Status Cancelled(const std::string& path) {
  return MakeError(ErrorCode::kCancelled, path + ": writing cancelled");
}

// binary_compressed: all of field 0, then all of field 1, ..., LZF-compressed
// as one block behind its two uint32 sizes.
Status WriteCompressed(const std::string& path, const PointRecordEncoder& encoder, size_t n,
                       const WriteOptions& options, FileWriter& out) {
  const uint64_t total = uint64_t{n} * encoder.record_size();
  if (total > UINT32_MAX) {
    return MakeError(ErrorCode::kInvalidArgument,
                     path + ": " + std::to_string(total) +
                         " bytes of point data exceed binary_compressed's 4 GiB limit (use binary)");
  }
  std::vector<uint8_t> columns(static_cast<size_t>(total));
  for (size_t j = 0; j < encoder.fields().size(); ++j) {
    encoder.EncodeColumn(j, 0, n, columns.data() + n * encoder.field_offset(j));
    if (!options.progress.Update(kStage, 0.5 * static_cast<double>(j + 1) / encoder.fields().size())) {
      return Cancelled(path);
    }
  }
  const std::vector<uint8_t> packed = LzfCompress(columns);
  uint8_t sizes[8];
  StoreLE<uint32_t>(sizes, static_cast<uint32_t>(packed.size()));
  StoreLE<uint32_t>(sizes + 4, static_cast<uint32_t>(total));
  out.Write(sizes, 8);
  out.Write(packed.data(), packed.size());
  return Status::Ok();
}

}  // namespace

Status WritePcd(const std::string& path, const PointCloud& cloud, const WriteOptions& options) {
  PcdData data = PcdData::kBinary;
  switch (options.encoding) {
    case Encoding::kBinary: data = PcdData::kBinary; break;
    case Encoding::kAscii: data = PcdData::kAscii; break;
    case Encoding::kBinaryCompressed: data = PcdData::kBinaryCompressed; break;
    case Encoding::kBinaryBigEndian:
      return MakeError(ErrorCode::kInvalidArgument,
                       path + ": PCD is always little endian (use binary, ascii or binary_compressed)");
  }
  if (Status s = CheckWritable(path, cloud); !s.ok()) return s;
  const bool use_double = UseDoubleCoordinates(cloud, options.precision);
  const PointRecordEncoder encoder(cloud, PcdOutputFields(cloud, use_double, data), false);
  auto created = FileWriter::Create(path);
  if (!created.ok()) return created.error();
  FileWriter& out = **created;
  out.Write(FormatPcdHeader(MakeHeader(cloud, data, encoder.fields())));

  const size_t n = cloud.size();
  if (data == PcdData::kBinaryCompressed) {
    if (Status s = WriteCompressed(path, encoder, n, options, out); !s.ok()) return s;
  } else if (Status s = WriteEncodedPoints(encoder, n, data == PcdData::kAscii, out, options.progress,
                                           kStage, path);
             !s.ok()) {
    return s;
  }
  return out.Commit();
}

}  // namespace asbuilt::io
