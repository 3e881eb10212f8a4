#include "server/inspect/step_values.h"

#include <charconv>

#include "core/common/ascii_text.h"

namespace asbuilt::inspect {

namespace {

bool IsKeywordChar(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
}

void AppendUtf8(std::string& out, uint32_t cp) {
  if (cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) cp = '?';
  if (cp < 0x80) {
    out.push_back(static_cast<char>(cp));
  } else if (cp < 0x800) {
    out.push_back(static_cast<char>(0xC0 | (cp >> 6)));
    out.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
  } else if (cp < 0x10000) {
    out.push_back(static_cast<char>(0xE0 | (cp >> 12)));
    out.push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
    out.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
  } else {
    out.push_back(static_cast<char>(0xF0 | (cp >> 18)));
    out.push_back(static_cast<char>(0x80 | ((cp >> 12) & 0x3F)));
    out.push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
    out.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
  }
}

std::optional<uint32_t> Hex(std::string_view digits) {
  uint32_t value = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value, 16);
  if (ec != std::errc() || end != digits.data() + digits.size()) return std::nullopt;
  return value;
}

// Decodes a \X2\ or \X4\ run starting after the directive; returns the
// position after the closing \X0\, or npos when malformed.
size_t DecodeWideRun(std::string_view s, size_t pos, size_t width, std::string& out) {
  while (pos + 4 <= s.size() && s.substr(pos, 4) != "\\X0\\") {
    if (pos + width > s.size()) return std::string_view::npos;
    const auto cp = Hex(s.substr(pos, width));
    if (!cp) return std::string_view::npos;
    AppendUtf8(out, *cp);
    pos += width;
  }
  if (pos + 4 > s.size()) return std::string_view::npos;
  return pos + 4;
}

}  // namespace

std::optional<StepCall> SplitCall(std::string_view text) {
  text = TrimAsciiSpace(text);
  size_t k = 0;
  while (k < text.size() && IsKeywordChar(text[k])) ++k;
  if (k == 0) return std::nullopt;
  size_t open = k;
  while (open < text.size() && IsAsciiSpace(text[open])) ++open;
  if (open >= text.size() || text[open] != '(') return std::nullopt;
  std::string_view args = text.substr(open + 1);
  if (!args.empty() && args.back() == ')') args.remove_suffix(1);
  return StepCall{text.substr(0, k), args};
}

std::optional<StepInstance> ParseInstance(std::string_view text) {
  text = TrimAsciiSpace(text);
  if (text.empty() || text[0] != '#') return std::nullopt;
  size_t pos = 1;
  uint64_t id = 0;
  const auto [end, ec] = std::from_chars(text.data() + pos, text.data() + text.size(), id);
  if (ec != std::errc() || end == text.data() + pos) return std::nullopt;
  pos = static_cast<size_t>(end - text.data());
  while (pos < text.size() && IsAsciiSpace(text[pos])) ++pos;
  if (pos >= text.size() || text[pos] != '=') return std::nullopt;
  ++pos;
  while (pos < text.size() && IsAsciiSpace(text[pos])) ++pos;
  StepInstance instance;
  instance.id = id;
  if (pos < text.size() && text[pos] == '(') {  // complex instance: several partial types
    instance.arguments = text.substr(pos + 1);
    return instance;
  }
  const auto call = SplitCall(text.substr(pos));
  if (!call) return std::nullopt;
  for (const char c : call->keyword) {
    instance.keyword.push_back((c >= 'a' && c <= 'z') ? static_cast<char>(c - 'a' + 'A') : c);
  }
  instance.arguments = call->arguments;
  return instance;
}

std::vector<std::string_view> SplitParameters(std::string_view arguments) {
  std::vector<std::string_view> out;
  int depth = 0;
  bool in_string = false;
  size_t start = 0;
  for (size_t i = 0; i < arguments.size(); ++i) {
    const char c = arguments[i];
    if (in_string) {
      if (c == '\'') in_string = false;
      continue;
    }
    if (c == '\'') in_string = true;
    else if (c == '(') ++depth;
    else if (c == ')') --depth;
    else if (c == ',' && depth == 0) {
      out.push_back(TrimAsciiSpace(arguments.substr(start, i - start)));
      start = i + 1;
    }
  }
  const std::string_view last = TrimAsciiSpace(arguments.substr(start));
  if (!last.empty() || !out.empty()) out.push_back(last);
  return out;
}

std::optional<std::string> DecodeStepString(std::string_view token) {
  token = TrimAsciiSpace(token);
  if (token.size() < 2 || token.front() != '\'' || token.back() != '\'') return std::nullopt;
  const std::string_view s = token.substr(1, token.size() - 2);
  std::string out;
  for (size_t i = 0; i < s.size();) {
    const char c = s[i];
    if (c == '\'') {  // '' is one quote
      out.push_back('\'');
      i += (i + 1 < s.size() && s[i + 1] == '\'') ? 2 : 1;
      continue;
    }
    if (c != '\\') {
      out.push_back(c);  // raw bytes >= 0x80 (UTF-8 from newer exporters) pass; SanitizeUtf8 checks them
      ++i;
      continue;
    }
    const std::string_view rest = s.substr(i);
    if (rest.substr(0, 2) == "\\\\") {
      out.push_back('\\');
      i += 2;
    } else if (rest.size() >= 4 && rest.substr(0, 3) == "\\S\\") {
      AppendUtf8(out, static_cast<unsigned char>(rest[3]) + 128u);
      i += 4;
    } else if (rest.size() >= 5 && rest.substr(0, 3) == "\\X\\" && Hex(rest.substr(3, 2))) {
      AppendUtf8(out, *Hex(rest.substr(3, 2)));
      i += 5;
    } else if (rest.substr(0, 4) == "\\X2\\" || rest.substr(0, 4) == "\\X4\\") {
      const size_t next = DecodeWideRun(s, i + 4, rest[2] == '2' ? 4 : 8, out);
      if (next == std::string_view::npos) return out + "?";
      i = next;
    } else if (rest.size() >= 4 && rest[1] == 'P' && rest[3] == '\\') {
      i += 4;  // \PA\ .. \PI\: code page for \S\, ISO 8859-1 assumed
    } else {
      out.push_back('\\');
      ++i;
    }
  }
  return out;
}

std::optional<uint64_t> ParseReference(std::string_view token) {
  token = TrimAsciiSpace(token);
  if (token.size() < 2 || token[0] != '#') return std::nullopt;
  uint64_t id = 0;
  const auto [end, ec] = std::from_chars(token.data() + 1, token.data() + token.size(), id);
  if (ec != std::errc() || end != token.data() + token.size()) return std::nullopt;
  return id;
}

std::vector<uint64_t> ParseReferenceList(std::string_view token) {
  token = TrimAsciiSpace(token);
  std::vector<uint64_t> out;
  if (token.size() < 2 || token.front() != '(' || token.back() != ')') return out;
  for (const std::string_view item : SplitParameters(token.substr(1, token.size() - 2))) {
    if (const auto id = ParseReference(item)) out.push_back(*id);
  }
  return out;
}

}  // namespace asbuilt::inspect
