// ReadLas: header -> VLRs (-> EVLRs) -> point records in batches.
#include <algorithm>
#include <filesystem>
#include <optional>
#include <vector>

#include "core/io/base/file_reader.h"
#include "core/io/base/local_frame_builder.h"
#include "core/io/las/las_crs.h"
#include "core/io/las/las_extra_bytes.h"
#include "core/io/las/las_format.h"
#include "core/io/las/las_header.h"
#include "core/io/las/las_laz.h"
#include "core/io/las/las_point_decoder.h"
#include "core/io/las/las_point_layout.h"
#include "core/io/las/las_vlr.h"

namespace asbuilt::io {

namespace {

// About 1 MiB of records per Take(): large enough to amortize the call,
// small enough to stay inside FileReader's buffer.
constexpr size_t kBatchBytes = size_t{1} << 20;
// A small file gets a small buffer (at least one 65535-byte record fits).
constexpr size_t kMinBuffer = size_t{64} << 10;

size_t BufferSizeFor(const std::string& path) {
  std::error_code ec;
  const uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) return FileReader::kDefaultBufferSize;
  return static_cast<size_t>(std::clamp<uintmax_t>(size, kMinBuffer, FileReader::kDefaultBufferSize));
}

Result<las::LasHeader> ReadHeader(FileReader& reader, std::vector<std::string>& warnings) {
  const size_t n = static_cast<size_t>(std::min<uint64_t>(reader.size(), las::kHeaderSize14));
  std::vector<uint8_t> bytes(n);
  if (!reader.Read(bytes.data(), n)) return reader.ErrorAt(0, "cannot read the LAS header");
  return las::ParseLasHeader(bytes, reader.size(), reader.path(), warnings);
}

std::vector<las::ExtraBytesColumn> ExtraColumns(const std::vector<las::LasVlr>& vlrs,
                                                const las::LasPointLayout& layout,
                                                std::vector<std::string>& warnings) {
  if (layout.record_length == layout.standard_length) return {};
  const las::LasVlr* vlr = las::FindVlr(vlrs, las::kSpecUserId, las::kExtraBytesRecord);
  if (vlr == nullptr) {
    warnings.push_back(std::to_string(layout.record_length - layout.standard_length) +
                       " extra bytes per record have no Extra Bytes VLR describing them; skipped");
    return {};
  }
  const auto descriptors = las::ParseExtraBytesVlr(vlr->payload, warnings);
  return las::LayoutExtraBytes(descriptors, layout.standard_length, layout.record_length, warnings);
}

// The header bounds' centre, when the first point confirms the bounds;
// wrong bounds (all zero from a careless writer) would put the origin far
// from the points and make every point "too far".
std::optional<Eigen::Vector3d> ExpectedCentre(const las::LasHeader& h, const Eigen::Vector3d& first,
                                              std::vector<std::string>& warnings) {
  const Eigen::Vector3d min(h.min[0], h.min[1], h.min[2]);
  const Eigen::Vector3d max(h.max[0], h.max[1], h.max[2]);
  constexpr double kSlack = 1.0;  // metres; writers round bounds
  if (min.allFinite() && max.allFinite() && (min.array() <= max.array()).all() &&
      (first.array() >= min.array() - kSlack).all() && (first.array() <= max.array() + kSlack).all()) {
    return 0.5 * (min + max);
  }
  warnings.push_back("header bounds do not contain the first point; bounds ignored");
  return std::nullopt;
}

Status ReadPoints(FileReader& reader, size_t buffer_size, const las::LasHeader& h,
                  las::LasPointDecoder& decoder, PointCloud& cloud,
                  std::vector<std::string>& warnings) {
  const size_t n = static_cast<size_t>(h.point_count());
  const size_t length = h.record_length;
  const size_t per_batch = std::max<size_t>(1, std::min(kBatchBytes, buffer_size) / length);
  std::optional<LocalFrameBuilder> frame;
  for (size_t first = 0; first < n; first += per_batch) {
    const size_t count = std::min(per_batch, n - first);
    const uint64_t at = reader.offset();
    const uint8_t* records = reader.Take(count * length);
    if (records == nullptr) {
      return reader.ErrorAt(at, "truncated point data: record " + std::to_string(first) + " of " +
                                    std::to_string(n) + " is missing");
    }
    if (!frame) frame.emplace(cloud, ExpectedCentre(h, decoder.Position(records), warnings));
    for (size_t k = 0; k < count; ++k) {
      if (auto s = frame->Add(decoder.Position(records + k * length), reader, at + k * length); !s) {
        return s;
      }
    }
    decoder.DecodeAttributes(records, first, count);
    if (!reader.ReportProgress("read las")) {
      return MakeError(ErrorCode::kCancelled, reader.path() + ": reading cancelled");
    }
  }
  return Status::Ok();
}

}  // namespace

Result<ReadResult> ReadLas(const std::string& path, const ReadOptions& options) {
  const size_t buffer_size = BufferSizeFor(path);
  auto opened = FileReader::Open(path, options.progress, buffer_size);
  if (!opened) return opened.error();
  FileReader& reader = **opened;
  ReadResult result;
  ReadReport& report = result.report;
  auto header = ReadHeader(reader, report.warnings);
  if (!header) return header.error();
  const las::LasHeader& h = *header;

  auto vlrs = las::ReadVlrs(reader, h);
  if (!vlrs) return vlrs.error();
  for (const auto& v : *vlrs) {
    if (las::IsLaszipVlr(v.user_id, v.record_id)) return las::LazError(path);
  }
  for (auto& e : las::ReadEvlrs(reader, h, report.warnings)) vlrs->push_back(std::move(e));

  const las::LasPointLayout layout = las::MakePointLayout(h.point_format(), h.record_length);
  const auto extra = ExtraColumns(*vlrs, layout, report.warnings);
  PointCloud& cloud = result.cloud;
  cloud.coordinate_system() = las::CrsFromVlrs(*vlrs, h, report.warnings);

  if (!reader.Seek(h.offset_to_point_data)) {
    return reader.ErrorAt(h.offset_to_point_data, "cannot seek to the point data");
  }
  const size_t n = static_cast<size_t>(h.point_count());
  las::LasPointDecoder decoder(layout, extra, h.scale, h.offset, cloud, n, report.kept_fields,
                               report.warnings);
  if (auto s = ReadPoints(reader, buffer_size, h, decoder, cloud, report.warnings); !s) return s.error();

  report.format = "las " + std::to_string(h.version_major) + "." +
                  std::to_string(h.version_minor) + " point format " +
                  std::to_string(h.point_format());
  report.declared_points = h.point_count();
  report.points_read = cloud.size();
  return result;
}

}  // namespace asbuilt::io
