// A named per-point attribute the core does not interpret (a PLY property we
// do not know, LAS GPS time, return number...). Stored in its file's own type
// so that writers round-trip it bit for bit.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace asbuilt {

enum class ScalarType : uint8_t {
  kInt8, kUInt8, kInt16, kUInt16, kInt32, kUInt32, kInt64, kUInt64, kFloat32, kFloat64
};

size_t ScalarTypeSize(ScalarType type);
std::string_view ScalarTypeName(ScalarType type);  // "int8", ..., "float64"

class ScalarField {
 public:
  ScalarField(std::string name, ScalarType type, size_t size = 0);

  const std::string& name() const { return name_; }
  ScalarType type() const { return type_; }
  size_t size() const { return data_.size() / element_size_; }
  size_t element_size() const { return element_size_; }

  double Get(size_t i) const;
  void Set(size_t i, double value);  // converted to the field's type
  // Raw little/host-endian bytes of element i (element_size() bytes).
  const uint8_t* RawAt(size_t i) const { return data_.data() + i * element_size_; }
  uint8_t* RawAt(size_t i) { return data_.data() + i * element_size_; }

  void Resize(size_t n) { data_.resize(n * element_size_); }
  void Reserve(size_t n) { data_.reserve(n * element_size_); }
  // Appends one element from raw host-order bytes.
  void PushRaw(const uint8_t* bytes) { data_.insert(data_.end(), bytes, bytes + element_size_); }
  void Push(double value) { Resize(size() + 1); Set(size() - 1, value); }

  // new[i] = old[indices[i]]
  ScalarField Gather(std::span<const uint32_t> indices) const;

 private:
  std::string name_;
  ScalarType type_;
  size_t element_size_;
  std::vector<uint8_t> data_;
};

}  // namespace asbuilt
