// WriteText: one line per point, numbers in their shortest exact form.
#include <charconv>
#include <filesystem>
#include <string>
#include <vector>

#include "core/io/base/file_writer.h"
#include "core/io/text/text_columns.h"
#include "core/io/text/text_format.h"

namespace asbuilt::io {

namespace {

using text::Column;
using text::ColumnRole;

enum class Flavour { kCsv, kPts, kPlain };

Flavour FlavourOf(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".csv") return Flavour::kCsv;
  if (ext == ".pts") return Flavour::kPts;
  return Flavour::kPlain;
}

// Every channel the cloud holds, in the reader's default order.
std::vector<Column> CloudColumns(const PointCloud& cloud, Flavour flavour) {
  std::string list = "x,y,z";
  if (cloud.has_intensity() || flavour == Flavour::kPts) list += ",intensity";
  if (cloud.has_colors()) list += ",r,g,b";
  if (cloud.has_normals()) list += ",nx,ny,nz";
  if (cloud.has_labels()) list += ",label";
  if (cloud.has_object_ids()) list += ",object_id";
  if (cloud.has_curvature()) list += ",curvature";
  std::vector<Column> columns = text::ParseColumnList(list);
  for (const auto& f : cloud.extra_fields()) columns.push_back({ColumnRole::kExtra, f.name()});
  return columns;
}

bool MatchesACountRule(const std::vector<Column>& columns) {
  const auto defaults = text::DefaultColumns(columns.size());
  if (!defaults) return false;
  for (size_t k = 0; k < columns.size(); ++k) {
    if ((*defaults)[k].role != columns[k].role) return false;
  }
  return true;
}

// Colours that all came from 8 bit (multiples of 257) are written 0-255.
bool EightBitColours(const PointCloud& cloud) {
  for (const auto& c : cloud.colors()) {
    if (c.r % 257 || c.g % 257 || c.b % 257) return false;
  }
  return true;
}

class LineFormatter {
 public:
  template <typename T>
  void Number(T v) {
    char buf[64];
    const auto [end, ec] = std::to_chars(buf, buf + sizeof(buf), v);
    line_.append(buf, ec == std::errc() ? end : buf);
  }
  void Text(std::string_view s) { line_ += s; }
  void Delimiter(char d) { line_ += d; }
  std::string& line() { return line_; }

 private:
  std::string line_;
};

struct WriteContext {
  const PointCloud& cloud;
  std::vector<Column> columns;
  std::vector<const ScalarField*> extra;  // per column
  char delimiter = ' ';
  bool eight_bit = true;
};

void FormatValue(const WriteContext& w, size_t k, size_t i, LineFormatter& out) {
  const PointCloud& c = w.cloud;
  auto colour = [&](uint16_t v) { out.Number(w.eight_bit ? v / 257 : v); };
  switch (w.columns[k].role) {
    case ColumnRole::kX: out.Number(c.GlobalPosition(i).x()); break;
    case ColumnRole::kY: out.Number(c.GlobalPosition(i).y()); break;
    case ColumnRole::kZ: out.Number(c.GlobalPosition(i).z()); break;
    case ColumnRole::kNx: out.Number(c.normals()[i].x()); break;
    case ColumnRole::kNy: out.Number(c.normals()[i].y()); break;
    case ColumnRole::kNz: out.Number(c.normals()[i].z()); break;
    case ColumnRole::kR: colour(c.colors()[i].r); break;
    case ColumnRole::kG: colour(c.colors()[i].g); break;
    case ColumnRole::kB: colour(c.colors()[i].b); break;
    case ColumnRole::kIntensity:
      if (c.has_intensity()) out.Number(c.intensity()[i]);
      else out.Number(0);
      break;
    case ColumnRole::kLabel: out.Number(c.labels()[i]); break;
    case ColumnRole::kObjectId: out.Number(c.object_ids()[i]); break;
    case ColumnRole::kCurvature: out.Number(c.curvature()[i]); break;
    case ColumnRole::kExtra: out.Number(w.extra[k]->Get(i)); break;
    case ColumnRole::kSkip: out.Number(0); break;
  }
}

// Checks the columns name channels the cloud has; binds extra fields.
Status Bind(WriteContext& w, const std::string& path) {
  const PointCloud& c = w.cloud;
  w.extra.assign(w.columns.size(), nullptr);
  for (size_t k = 0; k < w.columns.size(); ++k) {
    const Column& col = w.columns[k];
    bool present = true;
    switch (col.role) {
      case ColumnRole::kNx: case ColumnRole::kNy: case ColumnRole::kNz: present = c.has_normals(); break;
      case ColumnRole::kR: case ColumnRole::kG: case ColumnRole::kB: present = c.has_colors(); break;
      case ColumnRole::kLabel: present = c.has_labels(); break;
      case ColumnRole::kObjectId: present = c.has_object_ids(); break;
      case ColumnRole::kCurvature: present = c.has_curvature(); break;
      case ColumnRole::kExtra:
        w.extra[k] = c.FindField(col.name);
        present = w.extra[k] != nullptr;
        break;
      default: break;
    }
    if (!present) {
      return MakeError(ErrorCode::kInvalidArgument,
                       path + ": column \"" + col.name + "\" names something the cloud does not have");
    }
  }
  return Status::Ok();
}

std::string HeaderLine(const WriteContext& w) {
  std::string line;
  for (size_t k = 0; k < w.columns.size(); ++k) {
    if (k) line += w.delimiter;
    std::string name = w.columns[k].name;
    for (char& ch : name) {
      if (ch == w.delimiter || ch == ' ' || ch == '\t' || ch == ',' || ch == ';') ch = '_';
    }
    line += name;
  }
  return line + "\n";
}

Result<WriteContext> Prepare(const std::string& path, const PointCloud& cloud,
                             const WriteOptions& options, Flavour flavour, bool& header) {
  WriteContext w{cloud, {}, {}, ' ', EightBitColours(cloud)};
  if (!options.text.columns.empty()) {
    w.columns = text::ParseColumnList(options.text.columns);
    if (auto s = text::CheckColumns(w.columns, "WriteOptions::text.columns"); !s) {
      return MakeError(ErrorCode::kInvalidArgument, path + ": " + s.error().message);
    }
  } else {
    w.columns = CloudColumns(cloud, flavour);
  }
  w.delimiter = options.text.delimiter != 0 ? options.text.delimiter
                                            : (flavour == Flavour::kCsv ? ',' : ' ');
  header = flavour == Flavour::kCsv || (flavour == Flavour::kPlain && !MatchesACountRule(w.columns));
  if (auto s = Bind(w, path); !s) return s.error();
  return w;
}

}  // namespace

Status WriteText(const std::string& path, const PointCloud& cloud, const WriteOptions& options) {
  if (Status s = CheckWritable(path, cloud); !s.ok()) return s;
  const Flavour flavour = FlavourOf(path);
  bool header = false;
  auto prepared = Prepare(path, cloud, options, flavour, header);
  if (!prepared) return prepared.error();
  const WriteContext& w = *prepared;

  auto out = FileWriter::Create(path);
  if (!out) return out.error();
  FileWriter& file = **out;
  if (flavour == Flavour::kPts) file.Write(std::to_string(cloud.size()) + "\n");
  if (header) file.Write(HeaderLine(w));
  LineFormatter line;
  for (size_t i = 0; i < cloud.size(); ++i) {
    line.line().clear();
    for (size_t k = 0; k < w.columns.size(); ++k) {
      if (k) line.Delimiter(w.delimiter);
      FormatValue(w, k, i, line);
    }
    line.Delimiter('\n');
    if (!file.Write(line.line())) return file.error();
    if ((i & 0xFFFF) == 0 && !options.progress.Update("write text", static_cast<double>(i) / cloud.size())) {
      return MakeError(ErrorCode::kCancelled, path + ": writing cancelled");
    }
  }
  return file.Commit();
}

}  // namespace asbuilt::io
