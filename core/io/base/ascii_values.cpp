#include "core/io/base/ascii_values.h"

#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>

namespace asbuilt::io {
namespace {

std::string_view StripPlus(std::string_view token) {
  if (token.size() > 1 && token.front() == '+' && token[1] != '-') token.remove_prefix(1);
  return token;
}

template <typename T>
bool ParseFloat(std::string_view token, uint8_t* out) {
  T v{};
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), v);
  if (ec != std::errc() || end != token.data() + token.size()) return false;
  std::memcpy(out, &v, sizeof(T));
  return true;
}

template <typename T>
bool ParseInteger(std::string_view token, uint8_t* out) {
  T v{};
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), v);
  if (ec == std::errc() && end == token.data() + token.size()) {
    std::memcpy(out, &v, sizeof(T));
    return true;
  }
  if (ec == std::errc::result_out_of_range) return false;
  // Some writers print integer properties as "3.0" or "1e3": accept when integral.
  double d = 0;
  const auto [dend, dec] = std::from_chars(token.data(), token.data() + token.size(), d);
  if (dec != std::errc() || dend != token.data() + token.size()) return false;
  if (!std::isfinite(d) || d != std::floor(d)) return false;
  if (d < static_cast<double>(std::numeric_limits<T>::min()) ||
      d >= static_cast<double>(std::numeric_limits<T>::max()) + 1.0) {
    return false;
  }
  v = static_cast<T>(d);
  std::memcpy(out, &v, sizeof(T));
  return true;
}

template <typename T>
void AppendNumber(std::string& out, const uint8_t* raw) {
  T v;
  std::memcpy(&v, raw, sizeof(T));
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof(buf), v);
  if (ec == std::errc()) out.append(buf, end);
}

}  // namespace

bool ParseAsciiValue(std::string_view token, ScalarType type, uint8_t* out) {
  token = StripPlus(token);
  if (token.empty()) return false;
  switch (type) {
    case ScalarType::kInt8: return ParseInteger<int8_t>(token, out);
    case ScalarType::kUInt8: return ParseInteger<uint8_t>(token, out);
    case ScalarType::kInt16: return ParseInteger<int16_t>(token, out);
    case ScalarType::kUInt16: return ParseInteger<uint16_t>(token, out);
    case ScalarType::kInt32: return ParseInteger<int32_t>(token, out);
    case ScalarType::kUInt32: return ParseInteger<uint32_t>(token, out);
    case ScalarType::kInt64: return ParseInteger<int64_t>(token, out);
    case ScalarType::kUInt64: return ParseInteger<uint64_t>(token, out);
    case ScalarType::kFloat32: return ParseFloat<float>(token, out);
    case ScalarType::kFloat64: return ParseFloat<double>(token, out);
  }
  return false;
}

bool ParseAsciiUnsigned(std::string_view token, uint64_t& value) {
  token = StripPlus(token);
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  return !token.empty() && ec == std::errc() && end == token.data() + token.size();
}

void AppendAsciiValue(std::string& out, ScalarType type, const uint8_t* raw) {
  switch (type) {
    case ScalarType::kInt8: AppendNumber<int8_t>(out, raw); break;
    case ScalarType::kUInt8: AppendNumber<uint8_t>(out, raw); break;
    case ScalarType::kInt16: AppendNumber<int16_t>(out, raw); break;
    case ScalarType::kUInt16: AppendNumber<uint16_t>(out, raw); break;
    case ScalarType::kInt32: AppendNumber<int32_t>(out, raw); break;
    case ScalarType::kUInt32: AppendNumber<uint32_t>(out, raw); break;
    case ScalarType::kInt64: AppendNumber<int64_t>(out, raw); break;
    case ScalarType::kUInt64: AppendNumber<uint64_t>(out, raw); break;
    case ScalarType::kFloat32: AppendNumber<float>(out, raw); break;
    case ScalarType::kFloat64: AppendNumber<double>(out, raw); break;
  }
}

void SplitAsciiTokens(std::string_view line, std::vector<std::string_view>& tokens) {
  tokens.clear();
  size_t i = 0;
  const size_t n = line.size();
  auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; };
  while (i < n) {
    while (i < n && is_space(line[i])) ++i;
    const size_t start = i;
    while (i < n && !is_space(line[i])) ++i;
    if (i > start) tokens.push_back(line.substr(start, i - start));
  }
}

bool IsBlank(std::string_view text) {
  for (char c : text) {
    if (c != ' ' && c != '\t' && c != '\r' && c != '\n' && c != '\v' && c != '\f') return false;
  }
  return true;
}

}  // namespace asbuilt::io
