#include <bit>
#include <string>

#include "core/io/base/file_reader.h"
#include "core/io/base/open_reader.h"
#include "core/io/ply/ply_body_reader.h"
#include "core/io/ply/ply_format.h"
#include "core/io/ply/ply_header.h"
#include "core/io/ply/ply_vertex_layout.h"
#include "core/io/base/point_record_decoder.h"

namespace asbuilt::io {

Result<ReadResult> ReadPly(const std::string& path, const ReadOptions& options) {
  auto opened = OpenForReading(path, options.progress);
  if (!opened.ok()) return opened.error();
  FileReader& reader = **opened;

  auto header = ReadPlyHeader(reader);
  if (!header.ok()) return header.error();
  const PlyElement* vertex = header->Find("vertex");
  if (vertex == nullptr) {
    return reader.ErrorAt(header->data_offset, "the header declares no 'vertex' element");
  }
  if (vertex->count == 0) {
    return reader.ErrorAt(vertex->header_offset, "no points: element 'vertex' has count 0");
  }
  auto layout = MakePlyVertexLayout(*vertex, reader);
  if (!layout.ok()) return layout.error();
  PlyBodyReader body(reader, *header);
  if (Status s = body.CheckDeclaredSize(); !s.ok()) return s.error();

  ReadResult result;
  ReadReport& report = result.report;
  report.format = "ply " + std::string(PlyEncodingName(header->encoding)) + " 1.0";
  report.declared_points = vertex->count;
  for (const auto& name : layout->skipped_lists) {
    report.warnings.push_back("vertex list property '" + name +
                              "' skipped: a point has no place for a list");
  }
  result.cloud.coordinate_system() = header->coordinate_system;

  DecoderOptions decoder_options;
  decoder_options.non_finite = options.non_finite;
  // Ascii values are parsed into host order; binary lists are repacked in file order.
  decoder_options.big_endian =
      header->encoding == PlyEncoding::kBinaryBigEndian ||
      (header->encoding == PlyEncoding::kAscii && std::endian::native == std::endian::big);
  PointRecordDecoder decoder(result.cloud, layout->fields, decoder_options, reader);
  decoder.Reserve(static_cast<size_t>(vertex->count));  // bounded by CheckDeclaredSize

  for (const auto& element : header->elements) {
    Status s = &element == vertex ? body.ReadVertices(element, *layout, decoder)
                                  : body.SkipElement(element);
    if (!s.ok()) return s.error();
  }
  if (Status s = body.CheckEnd(); !s.ok()) return s.error();
  if (result.cloud.empty()) {
    return reader.ErrorAt(header->data_offset, "no points: all " + std::to_string(vertex->count) +
                                                   " vertices have non-finite coordinates");
  }
  report.points_read = result.cloud.size();
  report.non_finite_dropped = decoder.dropped();
  report.kept_fields = decoder.ExtraNames();
  if (!options.progress.Update("read ply", 1.0)) {
    return MakeError(ErrorCode::kCancelled, path + ": reading cancelled");
  }
  return result;
}

}  // namespace asbuilt::io
