#include "core/io/las/las_crs.h"
#include "core/common/ascii_text.h"

#include <algorithm>
#include <cctype>
#include <charconv>

#include "core/io/las/las_geokeys.h"

namespace asbuilt::io::las {

namespace {

std::string PayloadText(const LasVlr& vlr) {
  std::string s(vlr.payload.begin(), vlr.payload.end());
  while (!s.empty() && (s.back() == '\0' || std::isspace(static_cast<unsigned char>(s.back())))) {
    s.pop_back();
  }
  return s;
}

CoordinateSystem FromGeoKeys(const LasVlr& vlr, std::vector<std::string>& warnings) {
  CoordinateSystem frame;
  const GeoKeyInfo info = ParseGeoKeyDirectory(vlr.payload, warnings);
  if (info.projected_epsg != 0) {
    frame.crs = "EPSG:" + std::to_string(info.projected_epsg);
    frame.unit = info.linear_units == 0 ? LengthUnit::kMetre : UnitFromEpsgCode(info.linear_units);
    if (frame.unit == LengthUnit::kUnknown) {
      warnings.push_back("GeoKey linear unit code " + std::to_string(info.linear_units) +
                         " is not one AsBuilt knows; unit left unknown");
    }
  } else if (info.geographic_epsg != 0) {
    frame.crs = "EPSG:" + std::to_string(info.geographic_epsg);
    frame.unit = LengthUnit::kUnknown;  // degrees
  }
  return frame;
}

CoordinateSystem FromAsBuilt(const LasVlr& vlr) {
  const std::string text(vlr.payload.begin(), vlr.payload.end());
  const size_t nl = text.find('\n');
  CoordinateSystem frame;
  const std::string_view unit = std::string_view(text).substr(0, nl);
  frame.unit = ParseLengthUnit(unit);
  if (nl != std::string::npos) {
    frame.crs = text.substr(nl + 1);
    while (!frame.crs.empty() && frame.crs.back() == '\0') frame.crs.pop_back();
  }
  return frame;
}

const LasVlr* Find(std::span<const LasVlr> vlrs, std::string_view user, uint16_t record) {
  for (const auto& v : vlrs) {
    if (v.user_id == user && v.record_id == record && !v.payload.empty()) return &v;
  }
  return nullptr;
}

}  // namespace

CoordinateSystem CrsFromVlrs(std::span<const LasVlr> vlrs, const LasHeader& header,
                             std::vector<std::string>& warnings) {
  const LasVlr* wkt = Find(vlrs, kProjectionUserId, kWktRecord);
  const LasVlr* geokeys = Find(vlrs, kProjectionUserId, kGeoKeyDirectoryRecord);
  const LasVlr* own = Find(vlrs, kAsBuiltUserId, kAsBuiltFrameRecord);
  auto from_wkt = [&] {
    CoordinateSystem frame;
    frame.crs = PayloadText(*wkt);
    frame.unit = UnitFromWkt(frame.crs);
    return frame;
  };
  const bool wkt_bit = header.version_minor >= 4 && (header.global_encoding & kWktBit);
  if (wkt && wkt_bit) return from_wkt();
  if (geokeys) {
    CoordinateSystem frame = FromGeoKeys(*geokeys, warnings);
    if (!frame.crs.empty()) return frame;
  }
  if (wkt) return from_wkt();
  if (own) return FromAsBuilt(*own);
  return {};
}

std::optional<int> ParseEpsg(std::string_view crs) {
  crs = TrimAsciiSpace(crs);
  if (crs.size() < 6 || AsciiLower(crs.substr(0, 5)) != "epsg:") return std::nullopt;
  const std::string_view digits = crs.substr(5);
  int code = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), code);
  if (ec != std::errc() || end != digits.data() + digits.size() || code <= 0) return std::nullopt;
  return code;
}

bool LooksLikeWkt(std::string_view crs) {
  crs = TrimAsciiSpace(crs);
  size_t i = 0;
  while (i < crs.size() && (std::isupper(static_cast<unsigned char>(crs[i])) || crs[i] == '_' ||
                            std::isdigit(static_cast<unsigned char>(crs[i])))) {
    ++i;
  }
  return i >= 4 && i < crs.size() && (crs[i] == '[' || crs[i] == '(');
}

LengthUnit UnitFromWkt(std::string_view wkt) {
  wkt = TrimAsciiSpace(wkt);
  if (wkt.starts_with("GEOGCS") || wkt.starts_with("GEOGCRS") || wkt.starts_with("GEODCRS") ||
      wkt.starts_with("GEOGRAPHICCRS")) {
    return LengthUnit::kUnknown;
  }
  const size_t at = wkt.rfind("UNIT[");
  if (at == std::string_view::npos) return LengthUnit::kUnknown;
  const size_t open = wkt.find('"', at);
  const size_t close = open == std::string_view::npos ? open : wkt.find('"', open + 1);
  if (close == std::string_view::npos) return LengthUnit::kUnknown;
  return ParseLengthUnit(wkt.substr(open + 1, close - open - 1));
}

namespace {

Status AddVlr(CrsRecords& out, std::string_view user, uint16_t record, std::string_view what,
              const std::vector<uint8_t>& payload) {
  if (payload.size() > 65535) {
    return MakeError(ErrorCode::kInvalidArgument,
                     std::string(what) + " of " + std::to_string(payload.size()) +
                         " bytes is longer than the 65535 bytes a LAS VLR holds");
  }
  AppendVlr(out.vlr_bytes, user, record, what, payload);
  ++out.vlr_count;
  return Status::Ok();
}

}  // namespace

Result<CrsRecords> BuildCrsVlrs(const CoordinateSystem& frame) {
  CrsRecords out;
  if (const auto epsg = ParseEpsg(frame.crs)) {
    if (*epsg > kMaxGeoKeyEpsg) {
      return MakeError(ErrorCode::kInvalidArgument,
                       "crs " + frame.crs + ": a LAS GeoKey holds EPSG codes up to " +
                           std::to_string(kMaxGeoKeyEpsg) + "; give the frame as WKT instead");
    }
    if (auto s = AddVlr(out, kProjectionUserId, kGeoKeyDirectoryRecord, "GeoTiff GeoKeyDirectory",
                        BuildGeoKeyDirectory(*epsg, frame.unit));
        !s) {
      return s.error();
    }
    return out;
  }
  if (LooksLikeWkt(frame.crs)) {
    std::vector<uint8_t> payload(frame.crs.begin(), frame.crs.end());
    payload.push_back(0);  // the spec asks for a null-terminated string
    if (auto s = AddVlr(out, kProjectionUserId, kWktRecord, "OGC WKT", payload); !s) {
      return s.error();
    }
    out.is_wkt = true;
    return out;
  }
  if (!frame.crs.empty() || frame.unit != LengthUnit::kMetre) {
    const std::string text = std::string(LengthUnitName(frame.unit)) + "\n" + frame.crs;
    if (auto s = AddVlr(out, kAsBuiltUserId, kAsBuiltFrameRecord, "AsBuilt frame",
                        std::vector<uint8_t>(text.begin(), text.end()));
        !s) {
      return s.error();
    }
  }
  return out;
}

}  // namespace asbuilt::io::las
