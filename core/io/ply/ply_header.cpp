#include "core/io/ply/ply_header.h"

#include <algorithm>
#include <cctype>
#include <charconv>

#include "core/io/base/ascii_values.h"

namespace asbuilt::io {
namespace {

// The rest of `line` after its first word, without surrounding blanks.
std::string_view RestAfterKeyword(std::string_view line, std::string_view keyword) {
  std::string_view rest = line.substr(std::min(line.size(), line.find(keyword) + keyword.size()));
  const size_t b = rest.find_first_not_of(" \t");
  if (b == std::string_view::npos) return {};
  rest.remove_prefix(b);
  const size_t e = rest.find_last_not_of(" \t\r");
  return rest.substr(0, e + 1);
}

bool IsIntegerType(ScalarType t) { return t != ScalarType::kFloat32 && t != ScalarType::kFloat64; }

class HeaderParser {
 public:
  explicit HeaderParser(FileReader& reader) : reader_(reader) {}

  Result<PlyHeader> Parse() {
    std::string line;
    if (Status s = NextLine(line); !s.ok()) return s.error();
    if (line != "ply" && line.rfind("ply ", 0) != 0 && line.rfind("ply\t", 0) != 0) {
      return reader_.ErrorAt(0, "not a PLY file: the first line is not 'ply'");
    }
    bool have_format = false;
    for (;;) {
      if (Status s = NextLine(line); !s.ok()) return s.error();
      SplitAsciiTokens(line, tokens_);
      if (tokens_.empty()) continue;
      const std::string_view key = tokens_[0];
      Status s;
      if (key == "end_header") {
        break;
      } else if (key == "format") {
        s = ParseFormat();
        have_format = true;
      } else if (key == "comment") {
        ParseComment(RestAfterKeyword(line, "comment"));
      } else if (key == "obj_info") {
        header_.obj_info.emplace_back(RestAfterKeyword(line, "obj_info"));
      } else if (key == "element") {
        s = ParseElement();
      } else if (key == "property") {
        s = ParseProperty();
      } else {
        s = Fail("unknown header line '" + std::string(key) + "'");
      }
      if (!s.ok()) return s.error();
      if (!have_format && key != "comment" && key != "obj_info") {
        return Fail("the 'format' line must come first after 'ply'").error();
      }
    }
    if (!have_format) return Fail("header has no 'format' line").error();
    header_.data_offset = reader_.offset();
    return std::move(header_);
  }

 private:
  Status NextLine(std::string& line) {
    line_offset_ = reader_.offset();
    if (line_offset_ >= kMaxPlyHeaderBytes) {
      return reader_.ErrorAt(line_offset_, "no 'end_header' within the first 1 MiB");
    }
    if (!reader_.ReadLine(line, kMaxPlyHeaderBytes - line_offset_)) {
      if (reader_.at_end()) return reader_.ErrorAt(line_offset_, "file ends inside the header (no 'end_header')");
      return reader_.ErrorAt(line_offset_, "header line too long (no 'end_header' within 1 MiB)");
    }
    return Status::Ok();
  }

  Status Fail(const std::string& reason) const { return reader_.ErrorAt(line_offset_, reason); }

  Status ParseFormat() {
    if (tokens_.size() != 3) return Fail("expected 'format <ascii|binary_little_endian|binary_big_endian> 1.0'");
    const std::string_view f = tokens_[1];
    if (f == "ascii") {
      header_.encoding = PlyEncoding::kAscii;
    } else if (f == "binary_little_endian") {
      header_.encoding = PlyEncoding::kBinaryLittleEndian;
    } else if (f == "binary_big_endian") {
      header_.encoding = PlyEncoding::kBinaryBigEndian;
    } else {
      return reader_.ErrorAt(line_offset_, "unknown PLY format '" + std::string(f) + "'",
                             ErrorCode::kUnsupportedFormat);
    }
    double version = 0;
    const std::string_view v = tokens_[2];
    const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), version);
    if (ec != std::errc() || end != v.data() + v.size() || version != 1.0) {
      return reader_.ErrorAt(line_offset_, "unsupported PLY version '" + std::string(v) + "' (only 1.0)",
                             ErrorCode::kUnsupportedFormat);
    }
    return Status::Ok();
  }

  void ParseComment(std::string_view text) {
    // "comment crs EPSG:32633" and "comment units metre" carry the frame.
    if (text.rfind("crs ", 0) == 0 || text.rfind("crs\t", 0) == 0) {
      header_.coordinate_system.crs = std::string(RestAfterKeyword(text, "crs"));
    } else if (text.rfind("units ", 0) == 0 || text.rfind("units\t", 0) == 0) {
      header_.coordinate_system.unit = ParseLengthUnit(RestAfterKeyword(text, "units"));
    } else {
      header_.comments.emplace_back(text);
    }
  }

  Status ParseElement() {
    if (tokens_.size() != 3) return Fail("expected 'element <name> <count>'");
    PlyElement e;
    e.name = std::string(tokens_[1]);
    e.header_offset = line_offset_;
    if (!ParseAsciiUnsigned(tokens_[2], e.count)) {
      return Fail("element '" + e.name + "' has an invalid count '" + std::string(tokens_[2]) + "'");
    }
    for (const auto& other : header_.elements) {
      if (other.name == e.name) return Fail("element '" + e.name + "' is declared twice");
    }
    header_.elements.push_back(std::move(e));
    return Status::Ok();
  }

  Status ParseProperty() {
    if (header_.elements.empty()) return Fail("'property' before any 'element'");
    PlyElement& e = header_.elements.back();
    PlyProperty p;
    if (tokens_.size() >= 2 && tokens_[1] == "list") {
      if (tokens_.size() != 5) return Fail("expected 'property list <count type> <item type> <name>'");
      const auto count_type = ParsePlyType(tokens_[2]);
      const auto item_type = ParsePlyType(tokens_[3]);
      if (!count_type || !IsIntegerType(*count_type)) {
        return Fail("list count type '" + std::string(tokens_[2]) + "' is not an integer type");
      }
      if (!item_type) return Fail("unknown property type '" + std::string(tokens_[3]) + "'");
      p.is_list = true;
      p.count_type = *count_type;
      p.type = *item_type;
      p.name = std::string(tokens_[4]);
    } else {
      if (tokens_.size() != 3) return Fail("expected 'property <type> <name>'");
      const auto type = ParsePlyType(tokens_[1]);
      if (!type) return Fail("unknown property type '" + std::string(tokens_[1]) + "'");
      p.type = *type;
      p.name = std::string(tokens_[2]);
    }
    for (const auto& other : e.properties) {
      if (other.name == p.name) {
        return Fail("property '" + p.name + "' of element '" + e.name + "' is declared twice");
      }
    }
    e.properties.push_back(std::move(p));
    return Status::Ok();
  }

  FileReader& reader_;
  PlyHeader header_;
  uint64_t line_offset_ = 0;
  std::vector<std::string_view> tokens_;
};

}  // namespace

std::string_view PlyEncodingName(PlyEncoding encoding) {
  switch (encoding) {
    case PlyEncoding::kAscii: return "ascii";
    case PlyEncoding::kBinaryLittleEndian: return "binary_little_endian";
    case PlyEncoding::kBinaryBigEndian: return "binary_big_endian";
  }
  return "?";
}

bool PlyElement::has_lists() const {
  return std::any_of(properties.begin(), properties.end(), [](const PlyProperty& p) { return p.is_list; });
}

size_t PlyElement::MinBinaryRecordSize() const {
  size_t size = 0;
  for (const auto& p : properties) size += ScalarTypeSize(p.is_list ? p.count_type : p.type);
  return size;
}

size_t PlyElement::MinAsciiTokens() const { return properties.size(); }

const PlyElement* PlyHeader::Find(std::string_view element_name) const {
  for (const auto& e : elements) {
    if (e.name == element_name) return &e;
  }
  return nullptr;
}

Result<PlyHeader> ReadPlyHeader(FileReader& reader) { return HeaderParser(reader).Parse(); }

std::optional<ScalarType> ParsePlyType(std::string_view name) {
  struct Entry { std::string_view name; ScalarType type; };
  static constexpr Entry kTypes[] = {
      {"char", ScalarType::kInt8},     {"int8", ScalarType::kInt8},
      {"uchar", ScalarType::kUInt8},   {"uint8", ScalarType::kUInt8},
      {"short", ScalarType::kInt16},   {"int16", ScalarType::kInt16},
      {"ushort", ScalarType::kUInt16}, {"uint16", ScalarType::kUInt16},
      {"int", ScalarType::kInt32},     {"int32", ScalarType::kInt32},
      {"uint", ScalarType::kUInt32},   {"uint32", ScalarType::kUInt32},
      {"float", ScalarType::kFloat32}, {"float32", ScalarType::kFloat32},
      {"double", ScalarType::kFloat64}, {"float64", ScalarType::kFloat64},
  };
  for (const auto& e : kTypes) {
    if (e.name == name) return e.type;
  }
  return std::nullopt;
}

std::string_view PlyTypeName(ScalarType type) {
  switch (type) {
    case ScalarType::kInt8: return "char";
    case ScalarType::kUInt8: return "uchar";
    case ScalarType::kInt16: return "short";
    case ScalarType::kUInt16: return "ushort";
    case ScalarType::kInt32: return "int";
    case ScalarType::kUInt32: return "uint";
    case ScalarType::kFloat32: return "float";
    case ScalarType::kInt64:
    case ScalarType::kUInt64:
    case ScalarType::kFloat64: return "double";
  }
  return "double";
}

std::string FormatPlyHeader(const PlyHeader& header) {
  std::string out = "ply\nformat ";
  out += PlyEncodingName(header.encoding);
  out += " 1.0\n";
  for (const auto& c : header.comments) out += "comment " + c + "\n";
  if (!header.coordinate_system.crs.empty()) out += "comment crs " + header.coordinate_system.crs + "\n";
  out += "comment units ";
  out += LengthUnitName(header.coordinate_system.unit);
  out += "\n";
  for (const auto& o : header.obj_info) out += "obj_info " + o + "\n";
  for (const auto& e : header.elements) {
    out += "element " + e.name + " " + std::to_string(e.count) + "\n";
    for (const auto& p : e.properties) {
      out += "property ";
      if (p.is_list) {
        out += "list ";
        out += PlyTypeName(p.count_type);
        out += " ";
      }
      out += PlyTypeName(p.type);
      out += " " + p.name + "\n";
    }
  }
  out += "end_header\n";
  return out;
}

}  // namespace asbuilt::io
