// ReadText: line by line, deciding delimiter and column mapping from the
// first data line (text_format.h gives the rules).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "core/io/base/file_reader.h"
#include "core/io/base/local_frame_builder.h"
#include "core/io/text/text_columns.h"
#include "core/io/text/text_format.h"
#include "core/io/text/text_tokenizer.h"

namespace asbuilt::io {

namespace {

using text::Column;
using text::ColumnRole;

std::string DelimiterName(char d) {
  switch (d) {
    case ',': return "comma";
    case ';': return "semicolon";
    case '\t': return "tab";
    default: return "blank";
  }
}

bool AllNumbers(const std::vector<std::string_view>& fields) {
  double v;
  for (auto f : fields) {
    if (!text::ParseNumber(f, v)) return false;
  }
  return true;
}

std::vector<Column> NamesToColumns(const std::vector<std::string_view>& fields) {
  std::vector<Column> out;
  for (auto f : fields) out.push_back(text::ResolveColumnName(f));
  return out;
}

// An integer point count on a line of its own (a PTS block header).
std::optional<uint64_t> PtsCount(const std::vector<std::string_view>& fields) {
  if (fields.size() != 1) return std::nullopt;
  double v;
  if (!text::ParseNumber(fields[0], v) || !(v >= 0) || v != std::floor(v) || v > 1e15) {
    return std::nullopt;
  }
  return static_cast<uint64_t>(v);
}

class TextReader {
 public:
  TextReader(FileReader& reader, const ReadOptions& options, ReadResult& result)
      : reader_(reader), options_(options), result_(result), frame_(result.cloud) {}

  Status Run();

 private:
  Status OnLine(std::string_view line, uint64_t at);
  // Decides delimiter and columns from the first data line; true when the
  // line was a header (consumed).
  Result<bool> Decide(std::string_view line, uint64_t at);
  Status SetUpChannels();
  Status OnData(std::string_view line, uint64_t at);
  Status OnPtsCount(uint64_t count, uint64_t at);
  Status CloseBlock();
  Status Finish();
  Error At(uint64_t at, const std::string& reason, ErrorCode code = ErrorCode::kInvalidData) const {
    return reader_.ErrorAt(at, "line " + std::to_string(line_number_) + ": " + reason, code);
  }
  Error FieldError(std::string_view line, std::string_view field, uint64_t at, size_t column,
                   const std::string& reason) const {
    return At(at + static_cast<uint64_t>(field.data() - line.data()),
              "column " + std::to_string(column + 1) + " (\"" +
                  std::string(field.substr(0, 40)) + "\") " + reason);
  }

  FileReader& reader_;
  const ReadOptions& options_;
  ReadResult& result_;
  LocalFrameBuilder frame_;
  uint64_t line_number_ = 0;
  char delimiter_ = 0;
  std::vector<Column> columns_;
  std::string header_comment_;  // the last comment before the data
  std::vector<std::string_view> fields_;
  std::vector<double> values_;
  std::vector<ScalarField*> extra_;  // per column, for kExtra
  std::string mapping_source_;
  // PTS blocks
  std::optional<uint64_t> block_declared_;
  uint64_t block_seen_ = 0;
  uint64_t block_at_ = 0;
  uint64_t block_line_ = 0;
  uint64_t declared_total_ = 0;
  bool pts_ = false;
  uint16_t max_colour_ = 0;
};

Status TextReader::Run() {
  std::string line;
  const int skip = options_.text.skip_lines;
  for (;;) {
    const uint64_t at = reader_.offset();
    if (!reader_.ReadLine(line)) {
      if (!reader_.read_error().empty()) return reader_.ErrorAt(at, "read failed", ErrorCode::kIoError);
      if (!reader_.at_end()) return At(at, "line longer than 1 MiB; not a text point cloud?");
      break;
    }
    ++line_number_;
    if (skip >= 0 && line_number_ <= static_cast<uint64_t>(skip)) continue;
    if (auto s = OnLine(line, at); !s) return s;
    if (!reader_.ReportProgress("read text")) {
      return MakeError(ErrorCode::kCancelled, reader_.path() + ": reading cancelled");
    }
  }
  return Finish();
}

Status TextReader::OnLine(std::string_view line, uint64_t at) {
  if (text::IsSkippableLine(line)) {
    if (columns_.empty() && text::IsCommentLine(line)) header_comment_ = text::CommentBody(line);
    return Status::Ok();
  }
  if (columns_.empty()) {
    auto header = Decide(line, at);
    if (!header) return header.error();
    if (*header || columns_.empty()) return Status::Ok();
  }
  text::SplitFields(line, delimiter_, fields_);
  if (fields_.size() == 1 && columns_.size() > 1) {
    if (const auto count = PtsCount(fields_)) return OnPtsCount(*count, at);
  }
  return OnData(line, at);
}

Result<bool> TextReader::Decide(std::string_view line, uint64_t at) {
  delimiter_ = options_.text.delimiter != 0 ? options_.text.delimiter : text::DetectDelimiter(line);
  text::SplitFields(line, delimiter_, fields_);
  if (delimiter_ == '\t' && options_.text.delimiter == 0) {
    // "1 2\t3": numbers separated by tabs and spaces alike. A header such as
    // "X\tScalar field" keeps the tab.
    bool inner_blank = false;
    for (auto f : fields_) inner_blank |= f.find(' ') != std::string_view::npos;
    std::vector<std::string_view> blank_fields;
    text::SplitFields(line, text::kBlank, blank_fields);
    if (inner_blank && AllNumbers(blank_fields)) {
      delimiter_ = text::kBlank;
      fields_ = blank_fields;
    }
  }
  if (const auto count = PtsCount(fields_)) {
    // The first line of a PTS file; the columns come from the next line.
    if (auto s = OnPtsCount(*count, at); !s) return s.error();
    return true;
  }
  const bool numeric = AllNumbers(fields_);
  const bool auto_header = options_.text.skip_lines < 0;
  bool header = false;
  if (!options_.text.columns.empty()) {
    columns_ = text::ParseColumnList(options_.text.columns);
    mapping_source_ = "ReadOptions::text.columns";
    header = !numeric && auto_header;
  } else if (!numeric && auto_header) {
    columns_ = NamesToColumns(fields_);
    mapping_source_ = "the header line " + std::to_string(line_number_);
    header = true;
  } else {
    std::vector<std::string_view> names;
    if (!header_comment_.empty()) text::SplitFields(header_comment_, delimiter_, names);
    // A comment is a header only when it names a complete mapping ("//X,Y,Z");
    // "# my scan data" is just a comment.
    const bool comment_header = names.size() == fields_.size() && !AllNumbers(names) &&
                                text::CheckColumns(NamesToColumns(names), "").ok();
    if (comment_header) {
      columns_ = NamesToColumns(names);
      mapping_source_ = "the header comment before line " + std::to_string(line_number_);
    } else if (auto defaults = text::DefaultColumns(fields_.size())) {
      columns_ = *defaults;
      mapping_source_ = "the column count";
    } else {
      return At(at, std::to_string(fields_.size()) +
                        " columns and no header line; without one AsBuilt reads 3 (x y z), 4 (x y z "
                        "intensity), 6 (x y z r g b), 7 (x y z intensity r g b) or 9 (x y z r g b "
                        "nx ny nz) columns: give a column mapping such as ReadOptions::text.columns "
                        "= \"x,y,z,_,nx,ny,nz\"",
                ErrorCode::kInvalidArgument);
    }
  }
  if (auto s = text::CheckColumns(columns_, mapping_source_); !s) {
    return At(at, s.error().message, ErrorCode::kInvalidArgument);
  }
  if (auto s = SetUpChannels(); !s) return s.error();
  return header;
}

Status TextReader::SetUpChannels() {
  PointCloud& cloud = result_.cloud;
  extra_.assign(columns_.size(), nullptr);
  cloud.extra_fields().reserve(columns_.size());  // pointers below stay valid
  for (size_t k = 0; k < columns_.size(); ++k) {
    if (columns_[k].role != ColumnRole::kExtra) continue;
    extra_[k] = &cloud.AddField(columns_[k].name, ScalarType::kFloat64);
    result_.report.kept_fields.push_back(columns_[k].name);
  }
  values_.resize(columns_.size());
  return Status::Ok();
}

Status TextReader::OnPtsCount(uint64_t count, uint64_t at) {
  if (auto s = CloseBlock(); !s) return s;
  pts_ = true;
  block_declared_ = count;
  block_seen_ = 0;
  block_at_ = at;
  block_line_ = line_number_;
  declared_total_ += count;
  return Status::Ok();
}

Status TextReader::CloseBlock() {
  if (block_declared_ && *block_declared_ != block_seen_) {
    return reader_.ErrorAt(block_at_, "line " + std::to_string(block_line_) + ": PTS point count " +
                                          std::to_string(*block_declared_) +
                                          " does not match the " + std::to_string(block_seen_) +
                                          " points that follow it");
  }
  return Status::Ok();
}

Status TextReader::OnData(std::string_view line, uint64_t at) {
  if (fields_.size() != columns_.size()) {
    return At(at, std::to_string(fields_.size()) + " columns where " + mapping_source_ + " gives " +
                      std::to_string(columns_.size()));
  }
  for (size_t k = 0; k < fields_.size(); ++k) {
    if (columns_[k].role == ColumnRole::kSkip) continue;
    if (!text::ParseNumber(fields_[k], values_[k])) {
      return FieldError(line, fields_[k], at, k, "is not a number");
    }
  }
  ++block_seen_;
  Eigen::Vector3d p;
  for (size_t k = 0; k < columns_.size(); ++k) {
    const ColumnRole r = columns_[k].role;
    if (r == ColumnRole::kX || r == ColumnRole::kY || r == ColumnRole::kZ) {
      p[static_cast<int>(r) - static_cast<int>(ColumnRole::kX)] = values_[k];
      if (!std::isfinite(values_[k]) && options_.non_finite == NonFinitePolicy::kError) {
        return FieldError(line, fields_[k], at, k, "is not a finite coordinate");
      }
    }
  }
  if (!p.allFinite()) {
    ++result_.report.non_finite_dropped;
    return Status::Ok();
  }
  // Validate the attribute columns before anything is appended.
  for (size_t k = 0; k < columns_.size(); ++k) {
    const ColumnRole r = columns_[k].role;
    const double v = values_[k];
    if ((r == ColumnRole::kR || r == ColumnRole::kG || r == ColumnRole::kB) &&
        !(v >= 0 && v <= 65535 && v == std::floor(v))) {
      return FieldError(line, fields_[k], at, k,
                        "is not a colour value (an integer 0-255, or 0-65535); if the columns are "
                        "not x y z r g b give a column mapping");
    }
    if ((r == ColumnRole::kLabel || r == ColumnRole::kObjectId) &&
        !(v >= std::numeric_limits<int32_t>::min() && v <= std::numeric_limits<int32_t>::max() &&
          v == std::floor(v))) {
      return FieldError(line, fields_[k], at, k, "is not a 32-bit integer " + columns_[k].name);
    }
  }
  if (auto s = frame_.Add(p, reader_, at); !s) return s;
  PointCloud& c = result_.cloud;
  Rgb16 colour;
  Eigen::Vector3f normal;
  for (size_t k = 0; k < columns_.size(); ++k) {
    const double v = values_[k];
    switch (columns_[k].role) {
      case ColumnRole::kNx: normal.x() = static_cast<float>(v); break;
      case ColumnRole::kNy: normal.y() = static_cast<float>(v); break;
      case ColumnRole::kNz: normal.z() = static_cast<float>(v); break;
      case ColumnRole::kR: colour.r = static_cast<uint16_t>(v); break;
      case ColumnRole::kG: colour.g = static_cast<uint16_t>(v); break;
      case ColumnRole::kB: colour.b = static_cast<uint16_t>(v); break;
      case ColumnRole::kIntensity: c.intensity().push_back(static_cast<float>(v)); break;
      case ColumnRole::kLabel: c.labels().push_back(static_cast<int32_t>(v)); break;
      case ColumnRole::kObjectId: c.object_ids().push_back(static_cast<int32_t>(v)); break;
      case ColumnRole::kCurvature: c.curvature().push_back(static_cast<float>(v)); break;
      case ColumnRole::kExtra: extra_[k]->Push(v); break;
      default: break;
    }
  }
  for (const auto& col : columns_) {
    if (col.role == ColumnRole::kNx) c.normals().push_back(normal);
    if (col.role == ColumnRole::kR) {
      c.colors().push_back(colour);
      max_colour_ = std::max({max_colour_, colour.r, colour.g, colour.b});
    }
  }
  return Status::Ok();
}

Status TextReader::Finish() {
  if (auto s = CloseBlock(); !s) return s;
  PointCloud& cloud = result_.cloud;
  if (cloud.empty()) {
    return reader_.ErrorAt(reader_.size(),
                           result_.report.non_finite_dropped > 0
                               ? "no points: every point had a non-finite coordinate"
                               : "no points: the file holds no data lines");
  }
  // 8-bit colours (every value <= 255) become the cloud's 16-bit scale.
  if (max_colour_ <= 255) {
    for (auto& c : cloud.colors()) {
      c = {static_cast<uint16_t>(c.r * 257), static_cast<uint16_t>(c.g * 257),
           static_cast<uint16_t>(c.b * 257)};
    }
  }
  std::string names;
  for (const auto& c : columns_) names += (names.empty() ? "" : ",") + c.name;
  result_.report.format = std::string(pts_ ? "pts" : "text") + " (" + DelimiterName(delimiter_) +
                          "-separated: " + names + ")";
  result_.report.points_read = cloud.size();
  result_.report.declared_points =
      pts_ ? declared_total_ : cloud.size() + result_.report.non_finite_dropped;
  return Status::Ok();
}

}  // namespace

Result<ReadResult> ReadText(const std::string& path, const ReadOptions& options) {
  // A small file gets a small buffer; lines longer than it are still read.
  std::error_code ec;
  const uintmax_t size = std::filesystem::file_size(path, ec);
  const size_t buffer = ec ? FileReader::kDefaultBufferSize
                           : static_cast<size_t>(std::clamp<uintmax_t>(
                                 size, size_t{64} << 10, FileReader::kDefaultBufferSize));
  auto opened = FileReader::Open(path, options.progress, buffer);
  if (!opened) return opened.error();
  ReadResult result;
  TextReader reader(**opened, options, result);
  if (auto s = reader.Run(); !s) return s.error();
  return result;
}

}  // namespace asbuilt::io
