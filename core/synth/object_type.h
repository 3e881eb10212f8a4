// What a synthetic object is (fine-grained type) and which class its points
// carry (coarse label, PointCloud::labels). Outliers and mixed pixels have
// object id -1 and their own classes.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

namespace asbuilt::synth {

enum class ObjectType : uint8_t {
  kFloor, kGround, kWall, kBeam, kColumn, kSupport, kClutter,
  kPipe, kElbow, kTee, kReducer, kFlange,
  kPrecastBeam, kBentCap, kRebar,
};

// Class labels written to PointCloud::labels.
enum class SynthClass : int32_t {
  kGround = 1,      // floor, ground
  kWall = 2,
  kSteel = 3,       // beams, columns, supports
  kPipe = 4,        // pipes and fittings
  kPrecast = 5,     // precast beams, bent caps
  kRebar = 6,
  kOutlier = 7,     // random returns (dust, ghost points)
  kMixedPixel = 8,  // beam footprint straddling a depth discontinuity
  kClutter = 9,
};

inline constexpr int32_t kNoObject = -1;
inline constexpr ObjectType kAllObjectTypes[] = {
    ObjectType::kFloor, ObjectType::kGround, ObjectType::kWall, ObjectType::kBeam,
    ObjectType::kColumn, ObjectType::kSupport, ObjectType::kClutter, ObjectType::kPipe,
    ObjectType::kElbow, ObjectType::kTee, ObjectType::kReducer, ObjectType::kFlange,
    ObjectType::kPrecastBeam, ObjectType::kBentCap, ObjectType::kRebar};
inline constexpr SynthClass kAllClasses[] = {
    SynthClass::kGround, SynthClass::kWall, SynthClass::kSteel, SynthClass::kPipe,
    SynthClass::kPrecast, SynthClass::kRebar, SynthClass::kOutlier, SynthClass::kMixedPixel,
    SynthClass::kClutter};

std::string_view ObjectTypeName(ObjectType type);  // "floor", "precast_beam", ...
std::optional<ObjectType> ParseObjectType(std::string_view name);
SynthClass ClassOf(ObjectType type);
std::string_view ClassName(SynthClass c);  // "ground", "mixed_pixel", ...
std::optional<SynthClass> ParseClass(std::string_view name);
inline int32_t Label(SynthClass c) { return static_cast<int32_t>(c); }
// True for the labels of points that belong to no object.
inline bool IsOutlierLabel(int32_t label) {
  return label == Label(SynthClass::kOutlier) || label == Label(SynthClass::kMixedPixel);
}

}  // namespace asbuilt::synth
