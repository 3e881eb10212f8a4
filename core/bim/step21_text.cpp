#include "core/bim/step21_text.h"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>

namespace asbuilt::bim {
namespace {

// One code point from UTF-8 at `i` (advanced); -1 when malformed, overlong,
// a surrogate or beyond U+10FFFF.
int32_t NextCodePoint(std::string_view s, size_t& i) {
  const auto byte = [&](size_t k) { return static_cast<uint8_t>(s[k]); };
  const uint8_t lead = byte(i);
  int extra = 0;
  int32_t cp = 0;
  if (lead < 0x80) { ++i; return lead; }
  if ((lead & 0xe0) == 0xc0) { extra = 1; cp = lead & 0x1f; }
  else if ((lead & 0xf0) == 0xe0) { extra = 2; cp = lead & 0x0f; }
  else if ((lead & 0xf8) == 0xf0) { extra = 3; cp = lead & 0x07; }
  else return -1;
  if (i + static_cast<size_t>(extra) >= s.size()) return -1;  // truncated
  for (int k = 1; k <= extra; ++k) {
    const uint8_t c = byte(i + static_cast<size_t>(k));
    if ((c & 0xc0) != 0x80) return -1;
    cp = cp << 6 | (c & 0x3f);
  }
  static constexpr int32_t kMin[] = {0, 0x80, 0x800, 0x10000};
  if (cp < kMin[extra] || cp > 0x10ffff || (cp >= 0xd800 && cp <= 0xdfff)) return -1;
  i += static_cast<size_t>(extra) + 1;
  return cp;
}

void AppendHex4(std::string& out, uint32_t unit) {
  char hex[8];
  std::snprintf(hex, sizeof hex, "%04X", unit & 0xffffu);
  out += hex;
}

}  // namespace

Result<std::string> EncodeStepString(std::string_view utf8) {
  std::string out = "'";
  bool in_x2 = false;
  for (size_t i = 0; i < utf8.size();) {
    const size_t at = i;
    const int32_t cp = NextCodePoint(utf8, i);
    if (cp < 0)
      return MakeError(ErrorCode::kInvalidArgument,
                       "text is not valid UTF-8 at byte " + std::to_string(at));
    const bool plain = cp >= 0x20 && cp < 0x7f;
    if (plain && in_x2) { out += "\\X0\\"; in_x2 = false; }
    if (plain) {
      if (cp == '\'') out += "''";
      else if (cp == '\\') out += "\\\\";
      else out += static_cast<char>(cp);
      continue;
    }
    if (!in_x2) { out += "\\X2\\"; in_x2 = true; }
    if (cp < 0x10000) {
      AppendHex4(out, static_cast<uint32_t>(cp));
    } else {
      const uint32_t v = static_cast<uint32_t>(cp) - 0x10000u;
      AppendHex4(out, 0xd800u + (v >> 10));
      AppendHex4(out, 0xdc00u + (v & 0x3ffu));
    }
  }
  if (in_x2) out += "\\X0\\";
  out += '\'';
  return out;
}

std::string FormatStepReal(double value) {
  char buf[400];
  // Shortest round-trip text; fixed notation in the range of coordinates
  // and sizes so the file stays readable (500000. rather than 5.E+05).
  const double magnitude = std::abs(value);
  const bool fixed = magnitude == 0 || (magnitude >= 1e-4 && magnitude < 1e15);
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, value,
                                       fixed ? std::chars_format::fixed : std::chars_format::scientific);
  std::string text(buf, ec == std::errc() ? end : buf);
  const size_t e = text.find('e');
  std::string mantissa = text.substr(0, e);
  std::string exponent = e == std::string::npos ? "" : text.substr(e + 1);
  if (mantissa.find('.') == std::string::npos) mantissa += '.';
  if (exponent.empty()) return mantissa;
  return mantissa + "E" + exponent;
}

}  // namespace asbuilt::bim
