// The GeoTIFF GeoKeyDirectory (VLR "LASF_Projection" 34735) as LAS uses it:
// only the keys that name an EPSG frame and its linear unit are interpreted.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/cloud/point_cloud.h"

namespace asbuilt::io::las {

inline constexpr uint16_t kGtModelTypeGeoKey = 1024;
inline constexpr uint16_t kGtRasterTypeGeoKey = 1025;
inline constexpr uint16_t kGeographicTypeGeoKey = 2048;
inline constexpr uint16_t kProjectedCsTypeGeoKey = 3072;
inline constexpr uint16_t kProjLinearUnitsGeoKey = 3076;
inline constexpr uint16_t kUserDefinedGeoKeyValue = 32767;

struct GeoKeyInfo {
  int projected_epsg = 0;   // 0 = absent or user-defined
  int geographic_epsg = 0;
  int linear_units = 0;     // EPSG unit code, 0 = absent
};

// Unknown keys are ignored; a directory shorter than it claims is read as
// far as it goes, with a warning.
GeoKeyInfo ParseGeoKeyDirectory(std::span<const uint8_t> payload,
                                std::vector<std::string>& warnings);

// The rule for writing "EPSG:<n>": codes 4000-4999 (EPSG's block of
// geographic 2D/3D CRSs: 4326, 4258, 4269, ...) are written as
// GeographicTypeGeoKey, every other code as ProjectedCSTypeGeoKey (UTM
// 326xx/327xx, national grids 2000-3999 and 5000+). GeoKey values are 16
// bit, so codes above 32766 cannot be written.
bool IsGeographicEpsg(int code);
inline constexpr int kMaxGeoKeyEpsg = 32766;

// Directory for `epsg` with its unit (ProjLinearUnitsGeoKey, projected only).
std::vector<uint8_t> BuildGeoKeyDirectory(int epsg, LengthUnit unit);

// EPSG unit codes: 9001 metre, 9002 international foot, 9003 US survey foot,
// 1025 millimetre. Unknown codes give kUnknown / 0.
LengthUnit UnitFromEpsgCode(int code);
int EpsgCodeFromUnit(LengthUnit unit);

}  // namespace asbuilt::io::las
