// Writes fitted pipes as an IFC4 file (ISO 10303-21 text, schema IFC4 ADD2
// TC1 entities only), by hand: the file needs some 25 entity kinds, and
// a small writer keeps every number exact and the output deterministic.
//
// Structure: IfcProject (units: metre, radian, m2, m3) > IfcSite > IfcBuilding
// > IfcBuildingStorey, which contains one IfcPipeSegment (.RIGIDSEGMENT.) per
// pipe. Each body is an IfcExtrudedAreaSolid of an IfcCircleProfileDef along
// the pipe axis ("Body", "SweptSolid": the representation every IFC4 viewer
// draws; a straight segment needs nothing more). Properties:
// Pset_PipeSegmentTypeCommon (NominalDiameter, OuterDiameter) and
// Pset_AsBuiltFit (FittedRadius, Rms, MaxDeviation, Inliers, Standard,
// NominalSize).
//
// Georeferencing: placements are LOCAL to `origin` (e.g. the point cloud's
// origin), so the numbers a viewer handles stay small; with a known CRS the
// offset goes into IfcMapConversion (Eastings/Northings/OrthogonalHeight =
// origin) with IfcProjectedCRS, otherwise into the IfcSite placement.
// Either way a reader recovers the input coordinates exactly: reals are
// written with the shortest text that reads back to the same double.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>

#include "core/bim/ifc4_text_builder.h"  // IfcProjectInfo
#include "core/common/error.h"

namespace asbuilt::bim {

struct IfcPipe {
  std::string id;  // IfcPipeSegment.Name; must be unique in the file
  Eigen::Vector3d start = Eigen::Vector3d::Zero();  // GLOBAL axis start point, metres
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();  // normalised by the writer
  double radius = 0.0;  // body radius (the fitted outside radius), metres
  double length = 0.0;  // along direction, metres

  // Properties; a NaN / empty / negative value is left out of the file.
  double nominal_diameter_m = std::numeric_limits<double>::quiet_NaN();  // e.g. 0.1016 for NPS 4
  double outside_diameter_m = std::numeric_limits<double>::quiet_NaN();  // the catalog OD
  std::string standard;      // "ASME B36.10M"
  std::string nominal_size;  // "NPS 4"
  double rms_m = std::numeric_limits<double>::quiet_NaN();
  double max_deviation_m = std::numeric_limits<double>::quiet_NaN();
  int64_t inliers = -1;
};

// Errors: kInvalidArgument for no pipes, a non-finite start, a zero or
// non-finite direction, a non-positive/non-finite radius or length, an empty
// or duplicate id (each naming the pipe id), invalid UTF-8 in any text, or a
// non-finite origin; kIoError naming `path` when it cannot be written. The
// file appears atomically (temporary + fsync + rename).
Status WriteIfc4Pipes(const std::string& path, std::span<const IfcPipe> pipes,
                      const IfcProjectInfo& info = {});

// The same text, without touching the file system (tests, streaming).
Result<std::string> Ifc4PipesText(std::span<const IfcPipe> pipes, const IfcProjectInfo& info = {});

}  // namespace asbuilt::bim
