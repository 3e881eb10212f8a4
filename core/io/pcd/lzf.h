// LZF compression in liblzf's format (as PCL's binary_compressed PCD uses it).
// A stream is a sequence of literal runs (control byte 0..31 = run of 1..32
// bytes) and back references (3-bit length, 13-bit offset, optional length
// byte): up to 264 bytes copied from at most 8192 bytes back.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace asbuilt::io {

// An LZF stream expands at most this many times (a 3-byte reference to 264 bytes).
inline constexpr uint64_t kLzfMaxExpansion = 88;

std::vector<uint8_t> LzfCompress(std::span<const uint8_t> in);

struct LzfDecodeResult {
  bool ok = false;
  size_t produced = 0;      // bytes written to out
  size_t input_offset = 0;  // where decoding stopped (the fault, when !ok)
  std::string reason;       // why it failed
};

// Decompresses `in` into `out`, which must be exactly the uncompressed size:
// a stream that would write past `out`, reference before its start, or end
// early is rejected. Never reads or writes out of bounds.
LzfDecodeResult LzfDecompress(std::span<const uint8_t> in, std::span<uint8_t> out);

}  // namespace asbuilt::io
