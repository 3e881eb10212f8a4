// Loads and stores of ScalarType values between little-endian file bytes and
// host memory, with the conversions the LAS codec needs (rounding and
// clamping into integer ranges, NaN -> 0).
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "core/cloud/scalar_field.h"
#include "core/io/base/endian.h"

namespace asbuilt::io::las {

// Copies one little-endian value of n bytes to host order (or back).
inline void CopyLittleEndian(uint8_t* dst, const uint8_t* src, size_t n) {
  if constexpr (std::endian::native == std::endian::little) {
    std::memcpy(dst, src, n);
  } else {
    for (size_t i = 0; i < n; ++i) dst[i] = src[n - 1 - i];
  }
}

// v rounded to the nearest T, clamped to T's range; NaN gives 0.
template <typename T>
inline T RoundClamp(double v) {
  if constexpr (std::is_floating_point_v<T>) {
    return static_cast<T>(v);
  } else {
    if (std::isnan(v)) return 0;
    v = std::nearbyint(v);
    if (v <= static_cast<double>(std::numeric_limits<T>::min())) return std::numeric_limits<T>::min();
    if (v >= static_cast<double>(std::numeric_limits<T>::max())) return std::numeric_limits<T>::max();
    return static_cast<T>(v);
  }
}

// The value of type `type` at `p` in host order.
inline double LoadHost(const uint8_t* p, ScalarType type) {
  auto get = [p]<typename T>(T) {
    T v;
    std::memcpy(&v, p, sizeof(T));
    return static_cast<double>(v);
  };
  switch (type) {
    case ScalarType::kInt8: return get(int8_t{});
    case ScalarType::kUInt8: return get(uint8_t{});
    case ScalarType::kInt16: return get(int16_t{});
    case ScalarType::kUInt16: return get(uint16_t{});
    case ScalarType::kInt32: return get(int32_t{});
    case ScalarType::kUInt32: return get(uint32_t{});
    case ScalarType::kInt64: return get(int64_t{});
    case ScalarType::kUInt64: return get(uint64_t{});
    case ScalarType::kFloat32: return get(float{});
    case ScalarType::kFloat64: return get(double{});
  }
  return 0.0;
}

// Stores v converted (RoundClamp) to `type` at `p` in host order.
inline void StoreHost(uint8_t* p, ScalarType type, double v) {
  auto put = [p, v]<typename T>(T) {
    const T t = RoundClamp<T>(v);
    std::memcpy(p, &t, sizeof(T));
  };
  switch (type) {
    case ScalarType::kInt8: put(int8_t{}); break;
    case ScalarType::kUInt8: put(uint8_t{}); break;
    case ScalarType::kInt16: put(int16_t{}); break;
    case ScalarType::kUInt16: put(uint16_t{}); break;
    case ScalarType::kInt32: put(int32_t{}); break;
    case ScalarType::kUInt32: put(uint32_t{}); break;
    case ScalarType::kInt64: put(int64_t{}); break;
    case ScalarType::kUInt64: put(uint64_t{}); break;
    case ScalarType::kFloat32: put(float{}); break;
    case ScalarType::kFloat64: put(double{}); break;
  }
}

// A strided run of host-order values of one type: a ScalarField, or one
// component of a channel (normals' y is base + 4, stride 12).
struct StridedValues {
  uint8_t* base = nullptr;
  size_t stride = 0;
  ScalarType type = ScalarType::kUInt8;
  uint8_t* at(size_t i) const { return base + i * stride; }
};

}  // namespace asbuilt::io::las
