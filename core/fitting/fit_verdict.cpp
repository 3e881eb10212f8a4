#include "core/fitting/fit_verdict.h"

namespace asbuilt {

const char* SurfaceKindName(SurfaceKind kind) {
  switch (kind) {
    case SurfaceKind::kPlane: return "plane";
    case SurfaceKind::kCylinder: return "cylinder";
    case SurfaceKind::kOther: return "other";
  }
  return "other";
}

}  // namespace asbuilt
