#include "core/io/las/las_writer.h"

#include <ctime>
#include <limits>
#include <set>

#include "core/io/base/file_writer.h"
#include "core/io/las/las_crs.h"
#include "core/io/las/las_extra_bytes.h"
#include "core/io/las/las_fields.h"
#include "core/io/las/las_format.h"
#include "core/io/las/las_header.h"
#include "core/io/las/las_point_encoder.h"
#include "core/io/las/las_point_layout.h"
#include "core/io/las/las_vlr.h"

namespace asbuilt::io {

namespace las {

namespace {

constexpr size_t kExtraBytesNameSize = 32;
constexpr size_t kRecordsPerBatch = 16384;

Error Invalid(const std::string& path, const std::string& reason) {
  return MakeError(ErrorCode::kInvalidArgument, path + ": " + reason);
}

// Channels without a LAS field, then every extra field the record does not
// hold itself, as extra bytes.
Result<std::vector<ExtraBytesSource>> CollectExtraBytes(const PointCloud& cloud,
                                                        const std::string& path) {
  std::vector<ExtraBytesSource> out;
  if (cloud.has_normals()) {
    const auto* base = reinterpret_cast<const uint8_t*>(cloud.normals().data());
    for (int k = 0; k < 3; ++k) {
      out.push_back({std::string(kNormalNames[k]), base + 4 * k, 12, ScalarType::kFloat32});
    }
  }
  if (cloud.has_curvature()) {
    out.push_back({std::string(kCurvatureName),
                   reinterpret_cast<const uint8_t*>(cloud.curvature().data()), 4,
                   ScalarType::kFloat32});
  }
  if (cloud.has_object_ids()) {
    out.push_back({std::string(kObjectIdName),
                   reinterpret_cast<const uint8_t*>(cloud.object_ids().data()), 4,
                   ScalarType::kInt32});
  }
  for (const auto& f : cloud.extra_fields()) {
    if (IsLasRecordField(f.name())) continue;
    out.push_back({f.name().substr(0, kExtraBytesNameSize), f.RawAt(0), f.element_size(),
                   f.type()});
  }
  std::set<std::string> names;
  for (const auto& e : out) {
    if (!names.insert(e.name).second) {
      return Invalid(path, "two fields are named \"" + e.name +
                               "\" in the 32 bytes a LAS extra-bytes name holds");
    }
  }
  return out;
}

std::vector<uint8_t> ExtraBytesPayload(const std::vector<ExtraBytesSource>& extra) {
  std::vector<ExtraBytesDescriptor> descriptors;
  for (const auto& e : extra) {
    ExtraBytesDescriptor d;
    d.data_type = LasDataTypeFrom(e.type);
    d.name = e.name;
    d.description = "AsBuilt field";
    descriptors.push_back(std::move(d));
  }
  return SerializeExtraBytesVlr(descriptors);
}

struct PointSummary {
  std::array<int32_t, 3> min{}, max{};
  std::array<uint64_t, 15> by_return{};
};

PointSummary Summarize(const PointCloud& cloud, const LasPointEncoder& encoder) {
  PointSummary s;
  s.min.fill(std::numeric_limits<int32_t>::max());
  s.max.fill(std::numeric_limits<int32_t>::min());
  const ScalarField* returns = cloud.FindField(kReturnNumber.name);
  for (size_t i = 0; i < cloud.size(); ++i) {
    const auto q = encoder.Quantize(i);
    for (int a = 0; a < 3; ++a) {
      s.min[a] = std::min(s.min[a], q[a]);
      s.max[a] = std::max(s.max[a], q[a]);
    }
    const int r = returns ? static_cast<int>(RoundClamp<uint8_t>(returns->Get(i))) : 1;
    if (r >= 1 && r <= 15) ++s.by_return[r - 1];
  }
  return s;
}

LasHeader MakeHeader(const LasWritePlan& plan, const LasPointLayout& layout, size_t n,
                     const PointSummary& summary) {
  LasHeader h;
  h.version_minor = static_cast<uint8_t>(plan.minor_version);
  h.system_identifier = "AsBuilt";
  h.generating_software = "AsBuilt LAS writer";
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  h.creation_day = static_cast<uint16_t>(utc.tm_yday + 1);
  h.creation_year = static_cast<uint16_t>(utc.tm_year + 1900);
  h.header_size = static_cast<uint16_t>(StandardHeaderSize(plan.minor_version));
  h.point_format_byte = static_cast<uint8_t>(plan.point_format);
  h.record_length = layout.record_length;
  h.scale = plan.scale;
  h.offset = plan.offset;
  for (int a = 0; a < 3; ++a) {
    h.min[a] = summary.min[a] * plan.scale[a] + plan.offset[a];
    h.max[a] = summary.max[a] * plan.scale[a] + plan.offset[a];
  }
  // Legacy counts only where a legacy reader could use them (LAS 1.4 R15).
  if (!IsExtendedFormat(plan.point_format) && n <= std::numeric_limits<uint32_t>::max()) {
    h.legacy_point_count = static_cast<uint32_t>(n);
    for (int r = 0; r < 5; ++r) h.legacy_points_by_return[r] = static_cast<uint32_t>(summary.by_return[r]);
  }
  if (plan.minor_version >= 4) {
    h.point_count_64 = n;
    h.points_by_return_64 = summary.by_return;
  }
  if (layout.wave_offset >= 0) h.global_encoding |= kWaveformExternalBit;
  return h;
}

Status CheckPlan(const std::string& path, const PointCloud& cloud, const LasWritePlan& plan) {
  if (Status s = CheckWritable(path, cloud); !s.ok()) return s;
  if (plan.point_format < 0 || plan.point_format > kMaxPointFormat || plan.minor_version < 0 ||
      plan.minor_version > 4 || MinimumMinorVersion(plan.point_format) > plan.minor_version) {
    return Invalid(path, "LAS 1." + std::to_string(plan.minor_version) +
                             " does not define point format " + std::to_string(plan.point_format));
  }
  for (int a = 0; a < 3; ++a) {
    if (!(plan.scale[a] > 0.0) || !std::isfinite(plan.scale[a]) || !std::isfinite(plan.offset[a])) {
      return Invalid(path, "LAS scale must be positive and finite, offset finite");
    }
  }
  return Status::Ok();
}

Status WritePoints(FileWriter& out, const LasPointEncoder& encoder, size_t n, size_t length,
                   const WriteOptions& options, const std::string& path) {
  std::vector<uint8_t> buffer(std::min(n, kRecordsPerBatch) * length);
  for (size_t first = 0; first < n; first += kRecordsPerBatch) {
    const size_t count = std::min(kRecordsPerBatch, n - first);
    encoder.Encode(first, count, buffer.data());
    if (!out.Write(buffer.data(), count * length)) return out.error();
    if (!options.progress.Update("write las", static_cast<double>(first + count) / n)) {
      return MakeError(ErrorCode::kCancelled, path + ": writing cancelled");
    }
  }
  return Status::Ok();
}

}  // namespace

Status WriteLasWithPlan(const std::string& path, const PointCloud& cloud, const LasWritePlan& plan,
                        const WriteOptions& options) {
  if (auto s = CheckPlan(path, cloud, plan); !s) return s;
  auto extra = CollectExtraBytes(cloud, path);
  if (!extra) return extra.error();
  size_t record_length = StandardRecordLength(plan.point_format);
  for (const auto& e : *extra) record_length += ScalarTypeSize(e.type);
  if (record_length > std::numeric_limits<uint16_t>::max() ||
      extra->size() * kExtraBytesDescriptorSize > std::numeric_limits<uint16_t>::max()) {
    return Invalid(path, std::to_string(extra->size()) +
                             " extra fields do not fit a LAS point record (65535 bytes)");
  }
  const LasPointLayout layout =
      MakePointLayout(plan.point_format, static_cast<uint16_t>(record_length));

  auto crs = BuildCrsVlrs(cloud.coordinate_system());
  if (!crs) return Invalid(path, crs.error().message);
  std::vector<uint8_t> vlrs = std::move(crs->vlr_bytes);
  uint32_t vlr_count = crs->vlr_count;
  if (!extra->empty()) {
    AppendVlr(vlrs, kSpecUserId, kExtraBytesRecord, "Extra Bytes", ExtraBytesPayload(*extra));
    ++vlr_count;
  }

  const LasPointEncoder encoder(layout, cloud, *extra, plan.scale, plan.offset);
  LasHeader header = MakeHeader(plan, layout, cloud.size(), Summarize(cloud, encoder));
  header.number_of_vlrs = vlr_count;
  header.offset_to_point_data = static_cast<uint32_t>(header.header_size + vlrs.size());
  if (crs->is_wkt && plan.minor_version >= 4) header.global_encoding |= kWktBit;

  auto out = FileWriter::Create(path);
  if (!out) return out.error();
  const std::vector<uint8_t> header_bytes = SerializeLasHeader(header);
  (*out)->Write(header_bytes.data(), header_bytes.size());
  (*out)->Write(vlrs.data(), vlrs.size());
  if (auto s = WritePoints(**out, encoder, cloud.size(), layout.record_length, options, path); !s) {
    return s;
  }
  return (*out)->Commit();
}

}  // namespace las

Status WriteLas(const std::string& path, const PointCloud& cloud, const WriteOptions& options) {
  if (cloud.empty()) {
    return MakeError(ErrorCode::kInvalidArgument,
                     path + ": the cloud has no points; a LAS file needs at least one");
  }
  auto plan = las::PlanLasWrite(cloud, options);
  if (!plan) return MakeError(plan.error().code, path + ": " + plan.error().message);
  return las::WriteLasWithPlan(path, cloud, *plan, options);
}

}  // namespace asbuilt::io
