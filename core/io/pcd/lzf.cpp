#include "core/io/pcd/lzf.h"

#include <algorithm>
#include <cstring>

namespace asbuilt::io {
namespace {

constexpr size_t kMaxLiteral = 32;
constexpr size_t kMaxMatch = 264;    // 2 + 7 + 255
constexpr size_t kMaxDistance = 8192;  // 13-bit offset + 1
constexpr int kHashBits = 14;

uint32_t Hash3(const uint8_t* p) {
  const uint32_t v = (uint32_t{p[0]} << 16) | (uint32_t{p[1]} << 8) | p[2];
  return (v * 2654435761u) >> (32 - kHashBits);
}

}  // namespace

std::vector<uint8_t> LzfCompress(std::span<const uint8_t> in) {
  const size_t n = in.size();
  std::vector<uint8_t> out;
  out.reserve(n + n / kMaxLiteral + 16);
  std::vector<uint32_t> table(size_t{1} << kHashBits, 0);  // position + 1; 0 = empty
  size_t literal_start = 0;
  auto flush_literals = [&](size_t end) {
    while (literal_start < end) {
      const size_t run = std::min(kMaxLiteral, end - literal_start);
      out.push_back(static_cast<uint8_t>(run - 1));
      out.insert(out.end(), in.begin() + static_cast<ptrdiff_t>(literal_start),
                 in.begin() + static_cast<ptrdiff_t>(literal_start + run));
      literal_start += run;
    }
  };
  size_t ip = 0;
  while (ip + 2 < n) {
    uint32_t& slot = table[Hash3(&in[ip])];
    const size_t candidate = slot;
    slot = static_cast<uint32_t>(ip + 1);
    if (candidate != 0) {
      const size_t ref = candidate - 1;
      const size_t distance = ip - ref;
      if (distance <= kMaxDistance && std::memcmp(&in[ref], &in[ip], 3) == 0) {
        const size_t limit = std::min(kMaxMatch, n - ip);
        size_t len = 3;
        while (len < limit && in[ref + len] == in[ip + len]) ++len;
        flush_literals(ip);
        const size_t code = len - 2;
        const size_t offset = distance - 1;
        if (code < 7) {
          out.push_back(static_cast<uint8_t>((code << 5) | (offset >> 8)));
        } else {
          out.push_back(static_cast<uint8_t>((7u << 5) | (offset >> 8)));
          out.push_back(static_cast<uint8_t>(code - 7));
        }
        out.push_back(static_cast<uint8_t>(offset & 0xFF));
        // Index the positions inside the match too: later repeats find it.
        for (size_t k = ip + 1; k < ip + len && k + 2 < n; ++k) {
          table[Hash3(&in[k])] = static_cast<uint32_t>(k + 1);
        }
        ip += len;
        literal_start = ip;
        continue;
      }
    }
    ++ip;
  }
  flush_literals(n);
  return out;
}

LzfDecodeResult LzfDecompress(std::span<const uint8_t> in, std::span<uint8_t> out) {
  LzfDecodeResult r;
  size_t ip = 0;
  size_t op = 0;
  auto fail = [&](std::string reason) {
    r.produced = op;
    r.input_offset = ip;
    r.reason = std::move(reason);
    return r;
  };
  while (ip < in.size()) {
    const size_t ctrl = in[ip++];
    if (ctrl < kMaxLiteral) {
      const size_t run = ctrl + 1;
      if (run > in.size() - ip) return fail("literal run past the end of the compressed data");
      if (run > out.size() - op) return fail("literal run past the declared uncompressed size");
      std::memcpy(out.data() + op, in.data() + ip, run);
      ip += run;
      op += run;
      continue;
    }
    size_t len = ctrl >> 5;
    if (ip >= in.size()) return fail("back reference cut off by the end of the data");
    if (len == 7) {
      len += in[ip++];
      if (ip >= in.size()) return fail("back reference cut off by the end of the data");
    }
    const size_t distance = ((ctrl & 0x1F) << 8) + in[ip++] + 1;
    len += 2;
    if (distance > op) return fail("back reference before the start of the output");
    if (len > out.size() - op) return fail("back reference past the declared uncompressed size");
    // Byte by byte: source and destination overlap when distance < len.
    for (size_t k = 0; k < len; ++k, ++op) out[op] = out[op - distance];
  }
  r.produced = op;
  r.input_offset = ip;
  if (op != out.size()) {
    r.reason = "data decompress to " + std::to_string(op) + " bytes, not the declared " +
               std::to_string(out.size());
    return r;
  }
  r.ok = true;
  return r;
}

}  // namespace asbuilt::io
