#include "core/synth/object_type.h"

namespace asbuilt::synth {

std::string_view ObjectTypeName(ObjectType type) {
  switch (type) {
    case ObjectType::kFloor: return "floor";
    case ObjectType::kGround: return "ground";
    case ObjectType::kWall: return "wall";
    case ObjectType::kBeam: return "beam";
    case ObjectType::kColumn: return "column";
    case ObjectType::kSupport: return "support";
    case ObjectType::kClutter: return "clutter";
    case ObjectType::kPipe: return "pipe";
    case ObjectType::kElbow: return "elbow";
    case ObjectType::kTee: return "tee";
    case ObjectType::kReducer: return "reducer";
    case ObjectType::kFlange: return "flange";
    case ObjectType::kPrecastBeam: return "precast_beam";
    case ObjectType::kBentCap: return "bent_cap";
    case ObjectType::kRebar: return "rebar";
  }
  return "unknown";
}

std::optional<ObjectType> ParseObjectType(std::string_view name) {
  for (ObjectType t : kAllObjectTypes) {
    if (ObjectTypeName(t) == name) return t;
  }
  return std::nullopt;
}

SynthClass ClassOf(ObjectType type) {
  switch (type) {
    case ObjectType::kFloor:
    case ObjectType::kGround: return SynthClass::kGround;
    case ObjectType::kWall: return SynthClass::kWall;
    case ObjectType::kBeam:
    case ObjectType::kColumn:
    case ObjectType::kSupport: return SynthClass::kSteel;
    case ObjectType::kClutter: return SynthClass::kClutter;
    case ObjectType::kPipe:
    case ObjectType::kElbow:
    case ObjectType::kTee:
    case ObjectType::kReducer:
    case ObjectType::kFlange: return SynthClass::kPipe;
    case ObjectType::kPrecastBeam:
    case ObjectType::kBentCap: return SynthClass::kPrecast;
    case ObjectType::kRebar: return SynthClass::kRebar;
  }
  return SynthClass::kClutter;
}

std::string_view ClassName(SynthClass c) {
  switch (c) {
    case SynthClass::kGround: return "ground";
    case SynthClass::kWall: return "wall";
    case SynthClass::kSteel: return "steel";
    case SynthClass::kPipe: return "pipe";
    case SynthClass::kPrecast: return "precast";
    case SynthClass::kRebar: return "rebar";
    case SynthClass::kOutlier: return "outlier";
    case SynthClass::kMixedPixel: return "mixed_pixel";
    case SynthClass::kClutter: return "clutter";
  }
  return "unknown";
}

std::optional<SynthClass> ParseClass(std::string_view name) {
  for (SynthClass c : kAllClasses) {
    if (ClassName(c) == name) return c;
  }
  return std::nullopt;
}

}  // namespace asbuilt::synth
