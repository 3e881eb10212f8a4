#include "core/io/pcd/pcd_header.h"
#include "core/common/ascii_text.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdio>
#include <set>

#include "core/io/base/ascii_values.h"

namespace asbuilt::io {
namespace {

std::string Upper(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

class HeaderParser {
 public:
  explicit HeaderParser(FileReader& reader) : reader_(reader) {}

  Result<PcdHeader> Parse() {
    std::string line;
    for (;;) {
      if (Status s = NextLine(line); !s.ok()) return s.error();
      const std::string_view trimmed = TrimAsciiSpace(line);
      if (trimmed.empty()) continue;
      if (trimmed.front() == '#') {
        ParseComment(TrimAsciiSpace(trimmed.substr(1)));
        continue;
      }
      SplitAsciiTokens(trimmed, tokens_);
      if (tokens_.empty()) continue;  // blanks other than spaces, e.g. a vertical tab
      const std::string key = Upper(tokens_[0]);
      if (seen_.count(key) != 0 && key != "DATA") return Fail("'" + key + "' appears twice").error();
      seen_.insert(key);
      Status s;
      if (key == "VERSION") {
        s = tokens_.size() == 2 ? Status::Ok() : Fail("expected 'VERSION <number>'");
        if (s.ok()) header_.version = std::string(tokens_[1]);
      } else if (key == "FIELDS" || key == "COLUMNS") {  // COLUMNS: PCD 0.5
        for (size_t i = 1; i < tokens_.size(); ++i) names_.emplace_back(tokens_[i]);
        if (names_.empty()) s = Fail("FIELDS names no field");
      } else if (key == "SIZE" || key == "COUNT") {
        s = ParseNumbers(key == "SIZE" ? sizes_ : counts_, key);
      } else if (key == "TYPE") {
        s = ParseTypes();
      } else if (key == "WIDTH") {
        s = ParseCount(header_.width, key, width_given_);
      } else if (key == "HEIGHT") {
        s = ParseCount(header_.height, key, height_given_);
      } else if (key == "POINTS") {
        s = ParseCount(header_.points, key, points_given_);
      } else if (key == "VIEWPOINT") {
        s = ParseViewpoint();
      } else if (key == "DATA") {
        s = ParseData();
        if (!s.ok()) return s.error();
        header_.data_offset = reader_.offset();
        if (Status v = Validate(); !v.ok()) return v.error();
        return std::move(header_);
      } else {
        s = Fail("unknown header line '" + std::string(tokens_[0]) + "' (not a PCD file?)");
      }
      if (!s.ok()) return s.error();
    }
  }

 private:
  Status NextLine(std::string& line) {
    line_offset_ = reader_.offset();
    if (line_offset_ >= kMaxPcdHeaderBytes) {
      return reader_.ErrorAt(line_offset_, "no 'DATA' line within the first 1 MiB");
    }
    if (!reader_.ReadLine(line, kMaxPcdHeaderBytes - line_offset_)) {
      if (reader_.at_end()) return reader_.ErrorAt(line_offset_, "file ends inside the header (no 'DATA' line)");
      return reader_.ErrorAt(line_offset_, "header line too long (no 'DATA' line within 1 MiB)");
    }
    return Status::Ok();
  }

  Status Fail(const std::string& reason, ErrorCode code = ErrorCode::kInvalidData) const {
    return reader_.ErrorAt(line_offset_, reason, code);
  }

  void ParseComment(std::string_view text) {
    if (text.rfind("crs ", 0) == 0) {
      header_.coordinate_system.crs = std::string(TrimAsciiSpace(text.substr(4)));
    } else if (text.rfind("units ", 0) == 0) {
      header_.coordinate_system.unit = ParseLengthUnit(TrimAsciiSpace(text.substr(6)));
    } else {
      header_.comments.emplace_back(text);
    }
  }

  Status ParseNumbers(std::vector<uint64_t>& out, const std::string& key) {
    for (size_t i = 1; i < tokens_.size(); ++i) {
      uint64_t v = 0;
      if (!ParseAsciiUnsigned(tokens_[i], v)) {
        return Fail(key + " value '" + std::string(tokens_[i]) + "' is not a positive integer");
      }
      out.push_back(v);
    }
    return Status::Ok();
  }

  Status ParseTypes() {
    for (size_t i = 1; i < tokens_.size(); ++i) {
      const std::string t = Upper(tokens_[i]);
      if (t.size() != 1 || (t[0] != 'F' && t[0] != 'I' && t[0] != 'U')) {
        return Fail("TYPE '" + std::string(tokens_[i]) + "' is not F, I or U");
      }
      types_.push_back(t[0]);
    }
    return Status::Ok();
  }

  Status ParseCount(uint64_t& out, const std::string& key, bool& given) {
    if (tokens_.size() != 2 || !ParseAsciiUnsigned(tokens_[1], out)) {
      return Fail("expected '" + key + " <non-negative integer>'");
    }
    given = true;
    return Status::Ok();
  }

  Status ParseViewpoint() {
    if (tokens_.size() != 8) return Fail("VIEWPOINT needs 7 numbers (tx ty tz qw qx qy qz)");
    for (size_t i = 0; i < 7; ++i) {
      const std::string_view t = tokens_[i + 1];
      double v = 0;
      const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
      if (ec != std::errc() || end != t.data() + t.size()) {
        return Fail("VIEWPOINT value '" + std::string(t) + "' is not a number");
      }
      header_.viewpoint[i] = v;
    }
    return Status::Ok();
  }

  Status ParseData() {
    header_.data_line_offset = line_offset_;
    if (tokens_.size() != 2) return Fail("expected 'DATA ascii|binary|binary_compressed'");
    const std::string d = Upper(tokens_[1]);
    if (d == "ASCII") {
      header_.data = PcdData::kAscii;
    } else if (d == "BINARY") {
      header_.data = PcdData::kBinary;
    } else if (d == "BINARY_COMPRESSED") {
      header_.data = PcdData::kBinaryCompressed;
    } else {
      return Fail("unsupported DATA type '" + std::string(tokens_[1]) + "'", ErrorCode::kUnsupportedFormat);
    }
    return Status::Ok();
  }

  // Checks the header as a whole once DATA is reached (errors point at DATA).
  Status Validate() {
    if (names_.empty()) return Fail("header has no FIELDS line");
    if (sizes_.size() != names_.size()) {
      return Fail("SIZE lists " + std::to_string(sizes_.size()) + " values for " +
                  std::to_string(names_.size()) + " FIELDS");
    }
    if (types_.size() != names_.size()) {
      return Fail("TYPE lists " + std::to_string(types_.size()) + " values for " +
                  std::to_string(names_.size()) + " FIELDS");
    }
    if (counts_.empty()) counts_.assign(names_.size(), 1);  // COUNT is optional before 0.7
    if (counts_.size() != names_.size()) {
      return Fail("COUNT lists " + std::to_string(counts_.size()) + " values for " +
                  std::to_string(names_.size()) + " FIELDS");
    }
    size_t offset = 0;
    for (size_t i = 0; i < names_.size(); ++i) {
      PcdField f;
      f.name = names_[i];
      f.type = types_[i];
      const auto scalar = sizes_[i] <= 8 ? PcdScalarType(f.type, sizes_[i]) : std::nullopt;
      if (!scalar) {
        return Fail("field '" + f.name + "': TYPE " + std::string(1, f.type) + " with SIZE " +
                    std::to_string(sizes_[i]) + " is not a valid combination");
      }
      if (counts_[i] == 0 || counts_[i] > kMaxPcdPointSize) {
        return Fail("field '" + f.name + "' has an absurd COUNT " + std::to_string(counts_[i]));
      }
      f.size = sizes_[i];
      f.count = counts_[i];
      f.scalar_type = *scalar;
      f.offset = offset;
      offset += f.size * f.count;
      if (offset > kMaxPcdPointSize) return Fail("a point of more than 64 KiB is absurd");
      header_.fields.push_back(std::move(f));
    }
    header_.point_size = offset;
    // Older headers may leave out POINTS or WIDTH/HEIGHT: derive them.
    if (!points_given_ && !width_given_) return Fail("header has neither WIDTH nor POINTS");
    if (!width_given_) header_.width = header_.points;
    if (!height_given_) header_.height = 1;
    if (!points_given_) {
      if (header_.height != 0 && header_.width > UINT64_MAX / header_.height) {
        return Fail("WIDTH x HEIGHT overflows");
      }
      header_.points = header_.width * header_.height;
    }
    if (header_.height == 0 || header_.width > header_.points / header_.height ||
        header_.width * header_.height != header_.points) {
      return Fail("WIDTH " + std::to_string(header_.width) + " x HEIGHT " +
                  std::to_string(header_.height) + " does not equal POINTS " +
                  std::to_string(header_.points));
    }
    return Status::Ok();
  }

  FileReader& reader_;
  PcdHeader header_;
  uint64_t line_offset_ = 0;
  std::vector<std::string_view> tokens_;
  std::vector<std::string> names_;
  std::vector<uint64_t> sizes_, counts_;
  std::vector<char> types_;
  std::set<std::string> seen_;
  bool width_given_ = false, height_given_ = false, points_given_ = false;
};

}  // namespace

std::string_view PcdDataName(PcdData data) {
  switch (data) {
    case PcdData::kAscii: return "ascii";
    case PcdData::kBinary: return "binary";
    case PcdData::kBinaryCompressed: return "binary_compressed";
  }
  return "?";
}

bool PcdHeader::viewpoint_is_identity() const {
  const std::array<double, 7> identity = {0, 0, 0, 1, 0, 0, 0};
  return viewpoint == identity;
}

size_t PcdHeader::value_count() const {
  size_t n = 0;
  for (const auto& f : fields) n += f.count;
  return n;
}

Result<PcdHeader> ReadPcdHeader(FileReader& reader) { return HeaderParser(reader).Parse(); }

std::optional<ScalarType> PcdScalarType(char type, size_t size) {
  switch (type) {
    case 'F':
      if (size == 4) return ScalarType::kFloat32;
      if (size == 8) return ScalarType::kFloat64;
      return std::nullopt;
    case 'I':
      if (size == 1) return ScalarType::kInt8;
      if (size == 2) return ScalarType::kInt16;
      if (size == 4) return ScalarType::kInt32;
      if (size == 8) return ScalarType::kInt64;
      return std::nullopt;
    case 'U':
      if (size == 1) return ScalarType::kUInt8;
      if (size == 2) return ScalarType::kUInt16;
      if (size == 4) return ScalarType::kUInt32;
      if (size == 8) return ScalarType::kUInt64;
      return std::nullopt;
    default: return std::nullopt;
  }
}

void PcdTypeOf(ScalarType scalar, char& type, size_t& size) {
  size = ScalarTypeSize(scalar);
  switch (scalar) {
    case ScalarType::kFloat32:
    case ScalarType::kFloat64: type = 'F'; break;
    case ScalarType::kInt8:
    case ScalarType::kInt16:
    case ScalarType::kInt32:
    case ScalarType::kInt64: type = 'I'; break;
    default: type = 'U'; break;
  }
}

std::string FormatPcdHeader(const PcdHeader& header) {
  std::string out = "# .PCD v0.7 - Point Cloud Data file format\n";
  for (const auto& c : header.comments) out += "# " + c + "\n";
  if (!header.coordinate_system.crs.empty()) out += "# crs " + header.coordinate_system.crs + "\n";
  out += "# units ";
  out += LengthUnitName(header.coordinate_system.unit);
  out += "\nVERSION 0.7\nFIELDS";
  for (const auto& f : header.fields) out += " " + f.name;
  out += "\nSIZE";
  for (const auto& f : header.fields) out.append(" ").append(std::to_string(f.size));
  out += "\nTYPE";
  for (const auto& f : header.fields) out += std::string(" ") + f.type;
  out += "\nCOUNT";
  for (const auto& f : header.fields) out.append(" ").append(std::to_string(f.count));
  out += "\nWIDTH " + std::to_string(header.width) + "\nHEIGHT " + std::to_string(header.height);
  out += "\nVIEWPOINT";
  for (double v : header.viewpoint) {
    char buf[32];
    const auto [end, ec] = std::to_chars(buf, buf + sizeof(buf), v);
    out += " ";
    if (ec == std::errc()) out.append(buf, end);
  }
  out += "\nPOINTS " + std::to_string(header.points) + "\nDATA ";
  out += PcdDataName(header.data);
  out += "\n";
  return out;
}

}  // namespace asbuilt::io
