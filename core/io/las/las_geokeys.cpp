#include "core/io/las/las_geokeys.h"

#include <algorithm>
#include <utility>

#include "core/io/base/endian.h"

namespace asbuilt::io::las {

GeoKeyInfo ParseGeoKeyDirectory(std::span<const uint8_t> payload,
                                std::vector<std::string>& warnings) {
  GeoKeyInfo info;
  const size_t words = payload.size() / 2;
  auto word = [&](size_t i) { return LoadLE<uint16_t>(payload.data() + 2 * i); };
  if (words < 4) {
    warnings.push_back("GeoKeyDirectory of " + std::to_string(payload.size()) +
                       " bytes is too short; no CRS read from it");
    return info;
  }
  size_t keys = word(3);
  if (4 + 4 * keys > words) {
    warnings.push_back("GeoKeyDirectory declares " + std::to_string(keys) +
                       " keys but holds fewer; reading those present");
    keys = (words - 4) / 4;
  }
  for (size_t k = 0; k < keys; ++k) {
    const size_t at = 4 + 4 * k;
    const uint16_t id = word(at);
    const uint16_t location = word(at + 1);
    const uint16_t value = word(at + 3);
    if (location != 0) continue;  // the keys we read are always stored inline
    const int code = value == kUserDefinedGeoKeyValue ? 0 : value;
    if (id == kProjectedCsTypeGeoKey) info.projected_epsg = code;
    if (id == kGeographicTypeGeoKey) info.geographic_epsg = code;
    if (id == kProjLinearUnitsGeoKey) info.linear_units = code;
  }
  return info;
}

bool IsGeographicEpsg(int code) { return code >= 4000 && code <= 4999; }

std::vector<uint8_t> BuildGeoKeyDirectory(int epsg, LengthUnit unit) {
  const bool geographic = IsGeographicEpsg(epsg);
  std::vector<std::pair<uint16_t, uint16_t>> keys;  // sorted by key id, as GeoTIFF requires
  keys.emplace_back(kGtModelTypeGeoKey, geographic ? 2 : 1);
  keys.emplace_back(kGtRasterTypeGeoKey, 1);  // PixelIsArea
  keys.emplace_back(geographic ? kGeographicTypeGeoKey : kProjectedCsTypeGeoKey,
                    static_cast<uint16_t>(epsg));
  const int unit_code = EpsgCodeFromUnit(unit);
  if (!geographic && unit_code != 0) {
    keys.emplace_back(kProjLinearUnitsGeoKey, static_cast<uint16_t>(unit_code));
  }
  std::vector<uint8_t> out((4 + 4 * keys.size()) * 2);
  auto put = [&](size_t i, uint16_t v) { StoreLE<uint16_t>(out.data() + 2 * i, v); };
  put(0, 1);  // KeyDirectoryVersion
  put(1, 1);  // KeyRevision
  put(2, 0);  // MinorRevision
  put(3, static_cast<uint16_t>(keys.size()));
  for (size_t k = 0; k < keys.size(); ++k) {
    put(4 + 4 * k, keys[k].first);
    put(5 + 4 * k, 0);  // TIFFTagLocation 0: value inline
    put(6 + 4 * k, 1);  // count
    put(7 + 4 * k, keys[k].second);
  }
  return out;
}

LengthUnit UnitFromEpsgCode(int code) {
  switch (code) {
    case 9001: return LengthUnit::kMetre;
    case 9002: return LengthUnit::kFoot;
    case 9003: return LengthUnit::kUsSurveyFoot;
    case 1025: return LengthUnit::kMillimetre;
    default: return LengthUnit::kUnknown;
  }
}

int EpsgCodeFromUnit(LengthUnit unit) {
  switch (unit) {
    case LengthUnit::kMetre: return 9001;
    case LengthUnit::kFoot: return 9002;
    case LengthUnit::kUsSurveyFoot: return 9003;
    case LengthUnit::kMillimetre: return 1025;
    case LengthUnit::kUnknown: return 0;
  }
  return 0;
}

}  // namespace asbuilt::io::las
