// What recognition concluded about a pick, in words a client can show.
#pragma once

#include <string>

namespace asbuilt {

enum class SurfaceKind {
  kPlane,     // both principal curvatures ~ 0 (a wall, a duct face)
  kCylinder,  // one curvature ~ 0, the other stable and clearly non-zero
  kOther,     // doubly curved (elbow, sphere), edge, clutter, or too few points
};

const char* SurfaceKindName(SurfaceKind kind);

// `confident` is true only when the pick is returned as a pipe. Otherwise
// `reason` starts with "refused: " (no cylinder returned) or "flagged: " (a
// cylinder is returned but should be checked), e.g.
//   "refused: planar", "refused: not cylindrical (doubly curved)",
//   "refused: too few points", "flagged: unstable curvature".
struct FitVerdict {
  bool confident = false;
  std::string reason;  // empty when confident

  static FitVerdict Pipe() { return {true, {}}; }
  static FitVerdict Refused(const std::string& why) { return {false, "refused: " + why}; }
  static FitVerdict Flagged(const std::string& why) { return {false, "flagged: " + why}; }
  bool refused() const { return !confident && reason.rfind("refused: ", 0) == 0; }
  bool flagged() const { return !confident && reason.rfind("flagged: ", 0) == 0; }
};

}  // namespace asbuilt
