// Test-only: builds LAS files byte by byte at the offsets the ASPRS
// specification gives, independently of SerializeLasHeader, so the reader is
// checked against the spec rather than against our own writer.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>

namespace asbuilt::io::las::testing {

template <typename T>
void PutAt(std::string& b, size_t at, T v) {
  if (b.size() < at + sizeof(T)) b.resize(at + sizeof(T), '\0');
  std::memcpy(b.data() + at, &v, sizeof(T));  // little-endian host (x86/arm64)
}

template <typename T>
void Append(std::string& b, T v) {
  PutAt(b, b.size(), v);
}

struct HandHeader {
  int minor = 2;
  int format = 0;
  int record_length = 20;
  uint64_t count = 0;
  uint32_t vlr_count = 0;
  uint32_t vlr_bytes = 0;
  double scale[3] = {0.01, 0.01, 0.01};
  double offset[3] = {0, 0, 0};
  double min[3] = {0, 0, 0};
  double max[3] = {0, 0, 0};
  uint16_t global_encoding = 0;

  size_t header_size() const { return minor >= 4 ? 375 : minor == 3 ? 235 : 227; }

  std::string Bytes() const {
    std::string b(header_size(), '\0');
    std::memcpy(b.data(), "LASF", 4);
    PutAt<uint16_t>(b, 6, global_encoding);
    b[24] = 1;
    b[25] = static_cast<char>(minor);
    std::memcpy(b.data() + 26, "hand-built", 10);
    PutAt<uint16_t>(b, 94, static_cast<uint16_t>(header_size()));
    PutAt<uint32_t>(b, 96, static_cast<uint32_t>(header_size() + vlr_bytes));
    PutAt<uint32_t>(b, 100, vlr_count);
    b[104] = static_cast<char>(format);
    PutAt<uint16_t>(b, 105, static_cast<uint16_t>(record_length));
    if (minor < 4 || format < 6) PutAt<uint32_t>(b, 107, static_cast<uint32_t>(count));
    for (int i = 0; i < 3; ++i) {
      PutAt<double>(b, 131 + 8 * i, scale[i]);
      PutAt<double>(b, 155 + 8 * i, offset[i]);
      PutAt<double>(b, 179 + 16 * i, max[i]);
      PutAt<double>(b, 187 + 16 * i, min[i]);
    }
    if (minor >= 4) PutAt<uint64_t>(b, 247, count);
    return b;
  }
};

inline std::string Vlr(const std::string& user, uint16_t record, const std::string& payload) {
  std::string v(54, '\0');
  std::memcpy(v.data() + 2, user.data(), std::min<size_t>(16, user.size()));
  PutAt<uint16_t>(v, 18, record);
  PutAt<uint16_t>(v, 20, static_cast<uint16_t>(payload.size()));
  return v + payload;
}

}  // namespace asbuilt::io::las::testing
