#include "core/bim/ifc_guid.h"

namespace asbuilt::bim {
namespace {

constexpr std::string_view kAlphabet =
    "0123456789ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz_$";

int AlphabetIndex(char c) {
  const size_t at = kAlphabet.find(c);
  return at == std::string_view::npos ? -1 : static_cast<int>(at);
}

uint64_t Fnv1a(std::string_view text, uint64_t seed) {
  uint64_t h = 1469598103934665603ull ^ seed;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

// splitmix64's finaliser: spreads FNV's weak low bits over the whole word.
uint64_t Mix(uint64_t x) {
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ull;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebull;
  x ^= x >> 31;
  return x;
}

}  // namespace

// 128 bits = 2 + 21 x 6: read the bytes as one big number, 6 bits at a time
// from the top, the first group being the 2 leftover bits.
std::string EncodeIfcGuid(const Guid128& bytes) {
  std::string out(22, '0');
  for (int i = 0; i < 22; ++i) {
    const int first_bit = i == 0 ? 0 : 2 + (i - 1) * 6;  // bit 0 = most significant
    const int width = i == 0 ? 2 : 6;
    int value = 0;
    for (int b = first_bit; b < first_bit + width; ++b) {
      const int bit = (bytes[static_cast<size_t>(b / 8)] >> (7 - b % 8)) & 1;
      value = value << 1 | bit;
    }
    out[static_cast<size_t>(i)] = kAlphabet[static_cast<size_t>(value)];
  }
  return out;
}

std::optional<Guid128> DecodeIfcGuid(std::string_view text) {
  if (text.size() != 22) return std::nullopt;
  Guid128 bytes{};
  int bit_pos = 0;
  for (size_t i = 0; i < 22; ++i) {
    const int value = AlphabetIndex(text[i]);
    const int width = i == 0 ? 2 : 6;
    if (value < 0 || value >= (1 << width)) return std::nullopt;
    for (int b = width - 1; b >= 0; --b, ++bit_pos)
      if ((value >> b) & 1) bytes[static_cast<size_t>(bit_pos / 8)] |= uint8_t(0x80 >> (bit_pos % 8));
  }
  return bytes;
}

std::string DeterministicIfcGuid(std::string_view key) {
  const uint64_t hi = Mix(Fnv1a(key, 0x5a17c0de5a17c0deull));
  const uint64_t lo = Mix(Fnv1a(key, 0x0123456789abcdefull) ^ hi);
  Guid128 bytes{};
  for (int i = 0; i < 8; ++i) {
    bytes[static_cast<size_t>(i)] = static_cast<uint8_t>(hi >> (56 - 8 * i));
    bytes[static_cast<size_t>(8 + i)] = static_cast<uint8_t>(lo >> (56 - 8 * i));
  }
  bytes[6] = static_cast<uint8_t>((bytes[6] & 0x0f) | 0x80);  // version 8
  bytes[8] = static_cast<uint8_t>((bytes[8] & 0x3f) | 0x80);  // RFC 4122 variant
  return EncodeIfcGuid(bytes);
}

}  // namespace asbuilt::bim
