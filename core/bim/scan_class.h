// Per-point classes of an MEP ceiling scan, as bim_update reports them and
// the synthetic MEP ceiling generator labels its truth. Structure (walls,
// columns, beams, slabs) is its own class: it is what registration uses,
// and it is left out of the MEP classes' mean IoU.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

namespace asbuilt::bim {

enum class ScanClass : uint8_t {
  kOther = 0,      // hangers, clutter, unexplained points
  kPipe = 1,       // straight round pipe
  kDuct = 2,       // straight rectangular duct
  kElbow = 3,      // pipe or duct bend
  kTee = 4,        // pipe or duct junction
  kReducer = 5,    // pipe or duct transition between sizes
  kStructure = 6,  // walls, columns, beams, slabs, floor
};

inline constexpr ScanClass kAllScanClasses[] = {
    ScanClass::kOther, ScanClass::kPipe, ScanClass::kDuct, ScanClass::kElbow,
    ScanClass::kTee, ScanClass::kReducer, ScanClass::kStructure};
// The classes whose IoU is averaged into the reported mIoU.
inline constexpr ScanClass kMepScanClasses[] = {
    ScanClass::kOther, ScanClass::kPipe, ScanClass::kDuct, ScanClass::kElbow,
    ScanClass::kTee, ScanClass::kReducer};

inline std::string_view ScanClassName(ScanClass c) {
  switch (c) {
    case ScanClass::kOther: return "other";
    case ScanClass::kPipe: return "pipe";
    case ScanClass::kDuct: return "duct";
    case ScanClass::kElbow: return "elbow";
    case ScanClass::kTee: return "tee";
    case ScanClass::kReducer: return "reducer";
    case ScanClass::kStructure: return "structure";
  }
  return "other";
}

}  // namespace asbuilt::bim
