// The cloud's frame <-> LAS projection records.
//
// Reading, in order of precedence: the OGC WKT VLR/EVLR (LASF_Projection
// 2112) when the LAS 1.4 WKT global-encoding bit is set; an EPSG code from
// the GeoKeyDirectory (ProjectedCSTypeGeoKey 3072, else GeographicTypeGeoKey
// 2048) as "EPSG:<code>"; a WKT record without the bit; AsBuilt's own VLR.
// Units: ProjLinearUnitsGeoKey 3076 (absent: metre; a geographic frame is in
// degrees: kUnknown), or the WKT's last UNIT / LENGTHUNIT.
//
// Writing: "EPSG:<n>" -> GeoKeyDirectory (las_geokeys.h gives the projected /
// geographic rule); a WKT string -> WKT VLR (the caller sets the WKT bit in
// LAS 1.4); anything else LAS cannot name ("ENU:lat,lon,h", a local frame in
// feet) -> AsBuilt's VLR, so our own round trips keep it.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/cloud/point_cloud.h"
#include "core/io/las/las_header.h"
#include "core/io/las/las_vlr.h"

namespace asbuilt::io::las {

CoordinateSystem CrsFromVlrs(std::span<const LasVlr> vlrs, const LasHeader& header,
                             std::vector<std::string>& warnings);

// "EPSG:32633" (any case, surrounding blanks allowed) -> 32633.
std::optional<int> ParseEpsg(std::string_view crs);
// True for a string that starts like an OGC WKT 1 or 2 definition.
bool LooksLikeWkt(std::string_view crs);
// The linear unit of a WKT (the last UNIT/LENGTHUNIT); kUnknown for a
// geographic one or an unknown unit name.
LengthUnit UnitFromWkt(std::string_view wkt);

struct CrsRecords {
  std::vector<uint8_t> vlr_bytes;  // serialized VLRs, headers included
  uint32_t vlr_count = 0;
  bool is_wkt = false;             // the writer sets kWktBit in LAS 1.4
};
// kInvalidArgument when the frame cannot be written (EPSG code > 32766, a
// WKT longer than a VLR holds).
Result<CrsRecords> BuildCrsVlrs(const CoordinateSystem& frame);

}  // namespace asbuilt::io::las
