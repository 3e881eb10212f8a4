#include <bit>
#include <string>
#include <vector>

#include "core/io/base/file_reader.h"
#include "core/io/pcd/pcd_body_reader.h"
#include "core/io/pcd/pcd_field_layout.h"
#include "core/io/pcd/pcd_format.h"
#include "core/io/pcd/pcd_header.h"
#include "core/io/base/open_reader.h"
#include "core/io/base/point_record_decoder.h"

namespace asbuilt::io {

Result<ReadResult> ReadPcd(const std::string& path, const ReadOptions& options) {
  auto opened = OpenForReading(path, options.progress);
  if (!opened.ok()) return opened.error();
  FileReader& reader = **opened;
  auto header = ReadPcdHeader(reader);
  if (!header.ok()) return header.error();
  if (header->points == 0) return reader.ErrorAt(header->data_line_offset, "no points: POINTS is 0");
  auto layout = MakePcdLayout(*header, reader);
  if (!layout.ok()) return layout.error();

  ReadResult result;
  ReadReport& report = result.report;
  report.format = "pcd " + header->version + " " + std::string(PcdDataName(header->data));
  report.declared_points = header->points;
  report.warnings = layout->warnings;
  if (!header->viewpoint_is_identity()) {
    std::string vp;
    for (double v : header->viewpoint) vp.append(" ").append(std::to_string(v));
    report.warnings.push_back("VIEWPOINT" + vp +
                              " is the sensor pose; the points are kept as stored, not transformed");
  }
  result.cloud.coordinate_system() = header->coordinate_system;

  std::vector<DecodedField> fields;
  for (const auto& s : layout->slots) fields.push_back(s.field);
  DecoderOptions decoder_options;
  decoder_options.non_finite = options.non_finite;
  decoder_options.nan_means_no_return = header->organized();
  // Ascii values are parsed into host order; binary PCD is little endian.
  decoder_options.big_endian = header->data == PcdData::kAscii && std::endian::native == std::endian::big;
  PointRecordDecoder decoder(result.cloud, std::move(fields), decoder_options, reader);
  PcdBodyReader body(reader, *header, *layout, decoder);
  if (Status s = body.CheckDeclaredSize(); !s.ok()) return s.error();
  if (header->data != PcdData::kBinaryCompressed) decoder.Reserve(static_cast<size_t>(header->points));
  if (Status s = body.Read(); !s.ok()) return s.error();
  if (Status s = body.CheckEnd(); !s.ok()) return s.error();
  if (result.cloud.empty()) {
    return reader.ErrorAt(header->data_offset, "no points: all " + std::to_string(header->points) +
                                                   " points have non-finite coordinates");
  }
  report.points_read = result.cloud.size();
  report.non_finite_dropped = decoder.dropped();
  report.kept_fields = decoder.ExtraNames();
  if (!options.progress.Update("read pcd", 1.0)) {
    return MakeError(ErrorCode::kCancelled, path + ": reading cancelled");
  }
  return result;
}

}  // namespace asbuilt::io
