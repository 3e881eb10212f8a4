#include "core/catalog/catalog_reader.h"

#include <nlohmann/json.hpp>

#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <utility>

#include "core/common/ascii_text.h"

namespace asbuilt::catalog {

namespace {

// One row of either format, before validation; `where` names it in errors
// ("sizes.csv: line 7", "sizes.json: sizes[3]").
struct RawRow {
  std::string where;
  std::string standard;
  std::string nominal;
  std::optional<double> outside_diameter_mm;
  std::optional<double> wall_thickness_mm;
  std::optional<double> nominal_size_mm;
  std::string schedule;
};

Error DataError(const std::string& where, std::string_view reason) {
  return MakeError(ErrorCode::kInvalidData, where + ": " + std::string(reason));
}

std::optional<double> ParseNumber(std::string_view text, bool decimal_comma) {
  std::string s(TrimAsciiSpace(text));
  if (decimal_comma && s.find('.') == std::string::npos) {
    const size_t comma = s.find(',');
    if (comma != std::string::npos && s.find(',', comma + 1) == std::string::npos) s[comma] = '.';
  }
  if (!s.empty() && s[0] == '+') s.erase(0, 1);
  double value = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (ec != std::errc() || end != s.data() + s.size() || s.empty()) return std::nullopt;
  return value;
}

// Checks one row's values; "<where>: <field>: <reason>".
Status CheckRow(const RawRow& row) {
  if (row.standard.empty()) return DataError(row.where, "standard: empty");
  if (NormalizeNominal(row.nominal).empty()) return DataError(row.where, "nominal: empty");
  if (!row.outside_diameter_mm) return DataError(row.where, "outside_diameter_mm: missing");
  const double od = *row.outside_diameter_mm;
  if (!std::isfinite(od) || od <= 0.0 || od > kMaxOutsideDiameterM * 1000.0) {
    return DataError(row.where, "outside_diameter_mm: " + std::to_string(od) +
                                    " is not a diameter in (0, 5000] mm");
  }
  if (row.wall_thickness_mm) {
    const double t = *row.wall_thickness_mm;
    if (!std::isfinite(t) || t <= 0.0 || t >= od / 2.0) {
      return DataError(row.where, "wall_thickness_mm: " + std::to_string(t) +
                                      " is not in (0, outside_diameter / 2)");
    }
  }
  if (row.nominal_size_mm) {
    const double n = *row.nominal_size_mm;
    if (!std::isfinite(n) || n <= 0.0 || n > kMaxOutsideDiameterM * 1000.0) {
      return DataError(row.where, "nominal_size_mm: " + std::to_string(n) + " is not in (0, 5000] mm");
    }
  }
  return Status::Ok();
}

// Validated rows -> one PipeSize per standard + nominal (schedules of one
// size share its outside diameter) and the wall of each row.
Result<CatalogFile> BuildCatalog(const std::vector<RawRow>& rows, std::string_view name) {
  if (rows.empty()) return MakeError(ErrorCode::kInvalidData, std::string(name) + ": no pipe sizes");
  std::vector<PipeSize> sizes;
  std::map<std::pair<std::string, std::string>, std::pair<size_t, std::string>> first;  // -> index, where
  CatalogFile out;
  for (const RawRow& row : rows) {
    if (Status s = CheckRow(row); !s.ok()) return s.error();
    const double od_m = *row.outside_diameter_mm * 1e-3;
    const auto key = std::make_pair(row.standard, NormalizeNominal(row.nominal));
    const auto it = first.find(key);
    if (it == first.end()) {
      const double nominal_m = row.nominal_size_mm ? *row.nominal_size_mm * 1e-3 : NominalSizeFromName(row.nominal);
      first.emplace(key, std::make_pair(sizes.size(), row.where));
      sizes.push_back({row.standard, row.nominal, od_m, nominal_m});
    } else if (std::abs(sizes[it->second.first].outside_diameter_m - od_m) > 1e-9) {
      return DataError(row.where, "outside_diameter_mm: " + row.standard + " " + row.nominal +
                                      " already has a different outside diameter at " + it->second.second);
    } else if (!row.wall_thickness_mm) {
      return DataError(row.where, "nominal: " + row.standard + " " + row.nominal + " repeats " +
                                      it->second.second + " without a wall thickness to tell them apart");
    }
    if (row.wall_thickness_mm) {
      out.walls.push_back({row.standard, row.nominal, row.schedule, *row.wall_thickness_mm * 1e-3});
    }
  }
  auto catalog = PipeCatalog::Create(std::move(sizes));
  if (!catalog.ok()) return MakeError(ErrorCode::kInvalidData, std::string(name) + ": " + catalog.error().message);
  out.catalog = std::move(catalog).value();
  return out;
}

// Splits one CSV line on `delimiter`, honouring double quotes ("" inside
// quotes is a quote). False for an unterminated quote.
bool SplitCsvLine(std::string_view line, char delimiter, std::vector<std::string>& fields) {
  fields.clear();
  std::string field;
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        field.push_back('"');
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field.push_back(c);
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == delimiter) {
      fields.emplace_back(TrimAsciiSpace(field));
      field.clear();
    } else {
      field.push_back(c);
    }
  }
  fields.emplace_back(TrimAsciiSpace(field));
  return !quoted;
}

struct CsvColumns {
  int standard = -1, nominal = -1, od = -1, wall = -1, schedule = -1, nominal_size = -1;
};

Result<CsvColumns> MapColumns(const std::vector<std::string>& header, const std::string& where) {
  CsvColumns c;
  const std::pair<const char*, int*> known[] = {
      {"standard", &c.standard}, {"nominal", &c.nominal}, {"outside_diameter_mm", &c.od},
      {"wall_thickness_mm", &c.wall}, {"schedule", &c.schedule}, {"nominal_size_mm", &c.nominal_size}};
  for (size_t i = 0; i < header.size(); ++i) {
    const std::string column = AsciiLower(header[i]);
    for (const auto& [name, slot] : known) {
      if (column != name) continue;
      if (*slot >= 0) return DataError(where, "column '" + column + "' appears twice");
      *slot = static_cast<int>(i);
    }
  }
  for (const auto& [name, slot] : {std::pair{"standard", c.standard}, std::pair{"nominal", c.nominal},
                                   std::pair{"outside_diameter_mm", c.od}}) {
    if (slot < 0) return DataError(where, std::string("missing column '") + name + "' in the header");
  }
  return c;
}

Result<std::optional<double>> CsvNumber(const std::vector<std::string>& fields, int column, bool decimal_comma,
                                        const std::string& where, std::string_view field_name) {
  if (column < 0 || fields[static_cast<size_t>(column)].empty()) return std::optional<double>();
  const auto v = ParseNumber(fields[static_cast<size_t>(column)], decimal_comma);
  if (!v) {
    return DataError(where, std::string(field_name) + ": '" + fields[static_cast<size_t>(column)] +
                                "' is not a number");
  }
  return std::optional<double>(*v);
}

// Reads a JSON value that must be a number (or absent / null).
Result<std::optional<double>> JsonNumber(const nlohmann::json& object, const char* key, const std::string& where) {
  const auto it = object.find(key);
  if (it == object.end() || it->is_null()) return std::optional<double>();
  if (!it->is_number()) return DataError(where, std::string(key) + ": not a number");
  return std::optional<double>(it->get<double>());
}

Result<std::string> JsonString(const nlohmann::json& object, const char* key, const std::string& where) {
  const auto it = object.find(key);
  if (it == object.end() || it->is_null()) return std::string();
  if (!it->is_string()) return DataError(where, std::string(key) + ": not a string");
  return std::string(TrimAsciiSpace(it->get<std::string>()));
}

bool LooksLikeJson(std::string_view text) {
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  text = TrimAsciiSpace(text);
  return !text.empty() && (text.front() == '{' || text.front() == '[');
}

}  // namespace

double NominalSizeFromName(std::string_view nominal) {
  const std::string key = NormalizeNominal(nominal);  // upper case, no blanks or '-'
  if (key.rfind("DN", 0) == 0) {
    int dn = 0;
    const char* begin = key.data() + 2;
    const auto [end, ec] = std::from_chars(begin, key.data() + key.size(), dn);
    return (ec == std::errc() && end == key.data() + key.size() && dn > 0) ? dn * 1e-3 : 0.0;
  }
  if (key.rfind("NPS", 0) != 0) return 0.0;
  // Blanks and '-' are gone, so "NPS 1 1/4" is "NPS11/4": the whole part
  // is what precedes the fraction's single-digit numerator.
  std::string_view rest(key);
  rest.remove_prefix(3);
  const size_t slash = rest.find('/');
  double inches = 0.0;
  if (slash == std::string_view::npos) {
    const auto v = ParseNumber(rest, false);
    if (!v) return 0.0;
    inches = *v;
  } else {
    if (slash == 0) return 0.0;
    const auto denominator = ParseNumber(rest.substr(slash + 1), false);
    const auto numerator = ParseNumber(rest.substr(slash - 1, 1), false);
    const std::string_view whole = rest.substr(0, slash - 1);
    const auto whole_value = whole.empty() ? std::optional<double>(0.0) : ParseNumber(whole, false);
    if (!denominator || !numerator || !whole_value || *denominator <= 0.0) return 0.0;
    inches = *whole_value + *numerator / *denominator;
  }
  return (std::isfinite(inches) && inches > 0.0) ? inches * 0.0254 : 0.0;
}

Result<CatalogFile> ParsePipeCatalogCsv(std::string_view text, std::string_view name) {
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  std::vector<RawRow> rows;
  std::vector<std::string> fields;
  std::optional<CsvColumns> columns;
  size_t header_fields = 0;
  char delimiter = ',';
  size_t line_number = 0;
  size_t pos = 0;
  while (pos < text.size()) {
    const size_t end = std::min(text.find('\n', pos), text.size());
    std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    const std::string_view trimmed = TrimAsciiSpace(line);
    if (trimmed.empty() || trimmed.front() == '#') continue;
    const std::string where = std::string(name) + ": line " + std::to_string(line_number);
    if (!columns) {
      // The header decides: ';' when it has semicolons and no commas.
      delimiter = (line.find(';') != std::string_view::npos && line.find(',') == std::string_view::npos) ? ';' : ',';
      if (!SplitCsvLine(line, delimiter, fields)) return DataError(where, "unterminated quote");
      auto mapped = MapColumns(fields, where);
      if (!mapped.ok()) return mapped.error();
      columns = *mapped;
      header_fields = fields.size();
      continue;
    }
    if (!SplitCsvLine(line, delimiter, fields)) return DataError(where, "unterminated quote");
    if (fields.size() != header_fields) {
      return DataError(where, std::to_string(fields.size()) + " fields, the header has " +
                                  std::to_string(header_fields));
    }
    const bool decimal_comma = delimiter == ';';
    RawRow row;
    row.where = where;
    row.standard = fields[static_cast<size_t>(columns->standard)];
    row.nominal = fields[static_cast<size_t>(columns->nominal)];
    if (columns->schedule >= 0) row.schedule = fields[static_cast<size_t>(columns->schedule)];
    auto od = CsvNumber(fields, columns->od, decimal_comma, where, "outside_diameter_mm");
    auto wall = CsvNumber(fields, columns->wall, decimal_comma, where, "wall_thickness_mm");
    auto nominal_size = CsvNumber(fields, columns->nominal_size, decimal_comma, where, "nominal_size_mm");
    for (const auto* v : {&od, &wall, &nominal_size}) {
      if (!v->ok()) return v->error();
    }
    row.outside_diameter_mm = *od;
    row.wall_thickness_mm = *wall;
    row.nominal_size_mm = *nominal_size;
    rows.push_back(std::move(row));
  }
  if (!columns) return MakeError(ErrorCode::kInvalidData, std::string(name) + ": no header row");
  return BuildCatalog(rows, name);
}

Result<CatalogFile> ParsePipeCatalogJson(std::string_view text, std::string_view name) {
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(text.begin(), text.end());
  } catch (const nlohmann::json::parse_error& e) {
    return MakeError(ErrorCode::kInvalidData,
                     std::string(name) + ": byte " + std::to_string(e.byte) + ": not valid JSON");
  }
  const nlohmann::json* list = &doc;
  std::string prefix = "";
  if (doc.is_object()) {
    const auto it = doc.find("sizes");
    if (it == doc.end()) return MakeError(ErrorCode::kInvalidData, std::string(name) + ": no \"sizes\" array");
    list = &*it;
    prefix = "sizes";
  }
  if (!list->is_array()) {
    return MakeError(ErrorCode::kInvalidData, std::string(name) + ": " + (prefix.empty() ? "top level" : prefix) +
                                                  ": expected an array of pipe sizes");
  }
  std::vector<RawRow> rows;
  for (size_t i = 0; i < list->size(); ++i) {
    const nlohmann::json& item = (*list)[i];
    const std::string where = std::string(name) + ": " + prefix + "[" + std::to_string(i) + "]";
    if (!item.is_object()) return DataError(where, "expected an object");
    RawRow row;
    row.where = where;
    auto standard = JsonString(item, "standard", where);
    auto nominal = JsonString(item, "nominal", where);
    auto schedule = JsonString(item, "schedule", where);
    for (const auto* s : {&standard, &nominal, &schedule}) {
      if (!s->ok()) return s->error();
    }
    auto od = JsonNumber(item, "outside_diameter_mm", where);
    auto wall = JsonNumber(item, "wall_thickness_mm", where);
    auto nominal_size = JsonNumber(item, "nominal_size_mm", where);
    for (const auto* v : {&od, &wall, &nominal_size}) {
      if (!v->ok()) return v->error();
    }
    row.standard = *standard;
    row.nominal = *nominal;
    row.schedule = *schedule;
    row.outside_diameter_mm = *od;
    row.wall_thickness_mm = *wall;
    row.nominal_size_mm = *nominal_size;
    rows.push_back(std::move(row));
  }
  return BuildCatalog(rows, name);
}

Result<CatalogFile> ReadPipeCatalogFile(const std::filesystem::path& file) {
  std::error_code ec;
  const uint64_t size = std::filesystem::file_size(file, ec);
  if (ec) {
    const ErrorCode code = ec == std::errc::no_such_file_or_directory ? ErrorCode::kNotFound : ErrorCode::kIoError;
    return MakeError(code, file.string() + ": cannot read: " + ec.message());
  }
  if (size > kMaxCatalogFileBytes) {
    return MakeError(ErrorCode::kResourceExhausted, file.string() + ": " + std::to_string(size) +
                                                        " bytes, more than a pipe catalog may have");
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) return MakeError(ErrorCode::kIoError, file.string() + ": cannot open: " + std::strerror(errno));
  std::string text(size, '\0');
  in.read(text.data(), static_cast<std::streamsize>(size));
  if (static_cast<uint64_t>(in.gcount()) != size) return MakeError(ErrorCode::kIoError, file.string() + ": short read");
  if (text.find('\0') != std::string::npos) {
    return MakeError(ErrorCode::kInvalidData, file.string() + ": byte " + std::to_string(text.find('\0')) +
                                                  ": binary data, not a CSV or JSON pipe catalog");
  }
  return LooksLikeJson(text) ? ParsePipeCatalogJson(text, file.string()) : ParsePipeCatalogCsv(text, file.string());
}

}  // namespace asbuilt::catalog
