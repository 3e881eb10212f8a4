#include "core/cloud/scalar_field.h"

#include <cstring>

namespace asbuilt {

size_t ScalarTypeSize(ScalarType type) {
  switch (type) {
    case ScalarType::kInt8:
    case ScalarType::kUInt8: return 1;
    case ScalarType::kInt16:
    case ScalarType::kUInt16: return 2;
    case ScalarType::kInt32:
    case ScalarType::kUInt32:
    case ScalarType::kFloat32: return 4;
    case ScalarType::kInt64:
    case ScalarType::kUInt64:
    case ScalarType::kFloat64: return 8;
  }
  return 1;
}

std::string_view ScalarTypeName(ScalarType type) {
  switch (type) {
    case ScalarType::kInt8: return "int8";
    case ScalarType::kUInt8: return "uint8";
    case ScalarType::kInt16: return "int16";
    case ScalarType::kUInt16: return "uint16";
    case ScalarType::kInt32: return "int32";
    case ScalarType::kUInt32: return "uint32";
    case ScalarType::kInt64: return "int64";
    case ScalarType::kUInt64: return "uint64";
    case ScalarType::kFloat32: return "float32";
    case ScalarType::kFloat64: return "float64";
  }
  return "?";
}

ScalarField::ScalarField(std::string name, ScalarType type, size_t size)
    : name_(std::move(name)), type_(type), element_size_(ScalarTypeSize(type)) {
  Resize(size);
}

namespace {
template <typename T>
T Load(const uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}
template <typename T>
void Store(uint8_t* p, double value) {
  const T v = static_cast<T>(value);
  std::memcpy(p, &v, sizeof(T));
}
}  // namespace

double ScalarField::Get(size_t i) const {
  const uint8_t* p = RawAt(i);
  switch (type_) {
    case ScalarType::kInt8: return Load<int8_t>(p);
    case ScalarType::kUInt8: return Load<uint8_t>(p);
    case ScalarType::kInt16: return Load<int16_t>(p);
    case ScalarType::kUInt16: return Load<uint16_t>(p);
    case ScalarType::kInt32: return Load<int32_t>(p);
    case ScalarType::kUInt32: return Load<uint32_t>(p);
    case ScalarType::kInt64: return static_cast<double>(Load<int64_t>(p));
    case ScalarType::kUInt64: return static_cast<double>(Load<uint64_t>(p));
    case ScalarType::kFloat32: return Load<float>(p);
    case ScalarType::kFloat64: return Load<double>(p);
  }
  return 0.0;
}

void ScalarField::Set(size_t i, double value) {
  uint8_t* p = RawAt(i);
  switch (type_) {
    case ScalarType::kInt8: Store<int8_t>(p, value); break;
    case ScalarType::kUInt8: Store<uint8_t>(p, value); break;
    case ScalarType::kInt16: Store<int16_t>(p, value); break;
    case ScalarType::kUInt16: Store<uint16_t>(p, value); break;
    case ScalarType::kInt32: Store<int32_t>(p, value); break;
    case ScalarType::kUInt32: Store<uint32_t>(p, value); break;
    case ScalarType::kInt64: Store<int64_t>(p, value); break;
    case ScalarType::kUInt64: Store<uint64_t>(p, value); break;
    case ScalarType::kFloat32: Store<float>(p, value); break;
    case ScalarType::kFloat64: Store<double>(p, value); break;
  }
}

ScalarField ScalarField::Gather(std::span<const uint32_t> indices) const {
  ScalarField out(name_, type_, indices.size());
  for (size_t i = 0; i < indices.size(); ++i) {
    std::memcpy(out.RawAt(i), RawAt(indices[i]), element_size_);
  }
  return out;
}

}  // namespace asbuilt
