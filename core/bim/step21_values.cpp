#include "core/bim/step21_values.h"

#include <cctype>
#include <charconv>
#include <cstdlib>

namespace asbuilt::bim {
namespace {

constexpr int kMaxDepth = 64;  // nested lists; deeper input is rejected, not recursed into

void AppendUtf8(std::string& out, uint32_t cp) {
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xc0 | (cp >> 6));
    out += static_cast<char>(0x80 | (cp & 0x3f));
  } else if (cp < 0x10000) {
    out += static_cast<char>(0xe0 | (cp >> 12));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3f));
    out += static_cast<char>(0x80 | (cp & 0x3f));
  } else {
    out += static_cast<char>(0xf0 | (cp >> 18));
    out += static_cast<char>(0x80 | ((cp >> 12) & 0x3f));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3f));
    out += static_cast<char>(0x80 | (cp & 0x3f));
  }
}

bool HexValue(std::string_view s, size_t at, size_t digits, uint32_t& value) {
  if (at + digits > s.size()) return false;
  value = 0;
  for (size_t k = 0; k < digits; ++k) {
    const char c = s[at + k];
    int d = 0;
    if (c >= '0' && c <= '9') d = c - '0';
    else if (c >= 'A' && c <= 'F') d = c - 'A' + 10;
    else if (c >= 'a' && c <= 'f') d = c - 'a' + 10;
    else return false;
    value = value << 4 | static_cast<uint32_t>(d);
  }
  return true;
}

Error BadEscape(size_t at) {
  return MakeError(ErrorCode::kInvalidData, "malformed string escape at byte " + std::to_string(at) + " of the string");
}

// \X2\ / \X4\ runs up to \X0\: `digits` hex digits per unit.
bool DecodeWideRun(std::string_view s, size_t& i, size_t digits, std::string& out) {
  while (i < s.size() && s[i] != '\\') {
    uint32_t unit = 0;
    if (!HexValue(s, i, digits, unit)) return false;
    i += digits;
    if (digits == 4 && unit >= 0xd800 && unit < 0xdc00) {  // surrogate pair
      uint32_t low = 0;
      if (!HexValue(s, i, 4, low) || low < 0xdc00 || low > 0xdfff) return false;
      i += 4;
      unit = 0x10000 + ((unit - 0xd800) << 10) + (low - 0xdc00);
    }
    if (unit > 0x10ffff || (unit >= 0xd800 && unit <= 0xdfff)) return false;
    AppendUtf8(out, unit);
  }
  if (s.substr(i, 4) != "\\X0\\") return false;
  i += 4;
  return true;
}

}  // namespace

std::optional<double> StepValue::Number() const {
  if (IsNumber()) return real;
  if (kind == Kind::kTyped && items.size() == 1) return items[0].Number();
  return std::nullopt;
}

std::optional<std::string> StepValue::Text() const {
  if (kind == Kind::kString || kind == Kind::kEnum) return text;
  if (kind == Kind::kTyped && items.size() == 1) return items[0].Text();
  return std::nullopt;
}

Result<std::string> DecodeStepString(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (size_t i = 0; i < s.size();) {
    const char c = s[i];
    if (c == '\'') {  // '' inside a literal
      if (i + 1 >= s.size() || s[i + 1] != '\'') return BadEscape(i);
      out += '\'';
      i += 2;
      continue;
    }
    if (c != '\\') {
      AppendUtf8(out, static_cast<uint8_t>(c));  // bytes above 0x7f: read as ISO 8859-1
      i += 1;
      continue;
    }
    const std::string_view rest = s.substr(i);
    uint32_t value = 0;
    if (rest.starts_with("\\\\")) {
      out += '\\';
      i += 2;
    } else if (rest.starts_with("\\X\\") && HexValue(s, i + 3, 2, value)) {
      AppendUtf8(out, value);
      i += 5;
    } else if (rest.starts_with("\\X2\\") || rest.starts_with("\\X4\\")) {
      const size_t at = i;
      i += 4;
      if (!DecodeWideRun(s, i, rest[2] == '2' ? 4 : 8, out)) return BadEscape(at);
    } else if (rest.starts_with("\\S\\") && rest.size() >= 4) {
      AppendUtf8(out, static_cast<uint8_t>(rest[3]) + 0x80u);
      i += 4;
    } else if (rest.size() >= 4 && rest[1] == 'P' && rest[3] == '\\') {
      i += 4;  // code page switch for \S\: ISO 8859-1 assumed
    } else {
      return BadEscape(i);
    }
  }
  return out;
}

namespace {

class ValueParser {
 public:
  ValueParser(std::string_view text, size_t base) : s_(text), base_(base) {}

  Result<std::vector<StepValue>> ParseAll() {
    std::vector<StepValue> values;
    SkipSpace();
    if (pos_ >= s_.size()) return values;  // no arguments: IFCFOO()
    if (Status st = ParseSequence(values, 0, /*closer=*/'\0'); !st.ok()) return st.error();
    return values;
  }

 private:
  std::string_view s_;
  size_t base_;
  size_t pos_ = 0;

  Error Fail(const std::string& what) const {
    return MakeError(ErrorCode::kInvalidData, what + " at byte " + std::to_string(base_ + pos_));
  }

  void SkipSpace() {
    while (pos_ < s_.size()) {
      const char c = s_[pos_];
      if (c == ' ' || c == '\t' || c == '\r' || c == '\n') {
        ++pos_;
      } else if (c == '/' && pos_ + 1 < s_.size() && s_[pos_ + 1] == '*') {
        const size_t end = s_.find("*/", pos_ + 2);
        pos_ = end == std::string_view::npos ? s_.size() : end + 2;
      } else {
        return;
      }
    }
  }

  // Values separated by commas until `closer` (or the end when closer is 0).
  Status ParseSequence(std::vector<StepValue>& out, int depth, char closer) {
    while (true) {
      SkipSpace();
      if (closer != '\0' && pos_ < s_.size() && s_[pos_] == closer && out.empty()) {
        ++pos_;
        return Status::Ok();  // empty list ()
      }
      StepValue v;
      if (Status st = ParseValue(v, depth); !st.ok()) return st;
      out.push_back(std::move(v));
      SkipSpace();
      if (pos_ >= s_.size()) {
        if (closer == '\0') return Status::Ok();
        return Fail("unterminated list");
      }
      if (s_[pos_] == ',') { ++pos_; continue; }
      if (closer != '\0' && s_[pos_] == closer) { ++pos_; return Status::Ok(); }
      return Fail(std::string("expected ',' but found '") + s_[pos_] + "'");
    }
  }

  Status ParseValue(StepValue& v, int depth) {
    if (depth > kMaxDepth) return Fail("lists nested too deep");
    if (pos_ >= s_.size()) return Fail("missing value");
    const char c = s_[pos_];
    if (c == '$') { v.kind = StepValue::Kind::kNull; ++pos_; return Status::Ok(); }
    if (c == '*') { v.kind = StepValue::Kind::kDerived; ++pos_; return Status::Ok(); }
    if (c == '#') return ParseRef(v);
    if (c == '\'') return ParseString(v);
    if (c == '"') return ParseBinary(v);
    if (c == '.') return ParseEnum(v);
    if (c == '(') {
      v.kind = StepValue::Kind::kList;
      ++pos_;
      return ParseSequence(v.items, depth + 1, ')');
    }
    if (c == '+' || c == '-' || std::isdigit(static_cast<unsigned char>(c))) return ParseNumber(v);
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_' || c == '!') return ParseTyped(v, depth);
    return Fail(std::string("unexpected character '") + c + "'");
  }

  Status ParseRef(StepValue& v) {
    ++pos_;
    const size_t start = pos_;
    while (pos_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[pos_]))) ++pos_;
    if (pos_ == start) return Fail("'#' without an instance number");
    const auto [p, ec] = std::from_chars(s_.data() + start, s_.data() + pos_, v.integer);
    if (ec != std::errc() || p != s_.data() + pos_) return Fail("instance number out of range");
    v.kind = StepValue::Kind::kRef;
    return Status::Ok();
  }

  Status ParseString(StepValue& v) {
    const size_t open = pos_++;
    size_t close = std::string_view::npos;
    while (pos_ < s_.size()) {
      if (s_[pos_] == '\'') {
        if (pos_ + 1 < s_.size() && s_[pos_ + 1] == '\'') { pos_ += 2; continue; }
        close = pos_++;
        break;
      }
      ++pos_;
    }
    if (close == std::string_view::npos) { pos_ = open; return Fail("unterminated string"); }
    Result<std::string> text = DecodeStepString(s_.substr(open + 1, close - open - 1));
    if (!text.ok()) { pos_ = open; return Fail(text.error().message + " (string starting)"); }
    v.kind = StepValue::Kind::kString;
    v.text = std::move(*text);
    return Status::Ok();
  }

  Status ParseBinary(StepValue& v) {
    const size_t open = pos_++;
    while (pos_ < s_.size() && std::isxdigit(static_cast<unsigned char>(s_[pos_]))) ++pos_;
    if (pos_ >= s_.size() || s_[pos_] != '"' || pos_ == open + 1) { pos_ = open; return Fail("bad binary value"); }
    v.kind = StepValue::Kind::kBinary;
    v.text = std::string(s_.substr(open + 1, pos_ - open - 1));
    ++pos_;
    return Status::Ok();
  }

  Status ParseEnum(StepValue& v) {
    const size_t open = pos_++;
    while (pos_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[pos_])) || s_[pos_] == '_')) ++pos_;
    if (pos_ >= s_.size() || s_[pos_] != '.' || pos_ == open + 1) { pos_ = open; return Fail("bad enumeration value"); }
    v.kind = StepValue::Kind::kEnum;
    v.text = std::string(s_.substr(open + 1, pos_ - open - 1));
    for (char& ch : v.text) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    ++pos_;
    return Status::Ok();
  }

  Status ParseNumber(StepValue& v) {
    const size_t start = pos_;
    if (s_[pos_] == '+' || s_[pos_] == '-') ++pos_;
    bool is_real = false;
    while (pos_ < s_.size()) {
      const char c = s_[pos_];
      if (std::isdigit(static_cast<unsigned char>(c))) { ++pos_; continue; }
      if (c == '.' || c == 'E' || c == 'e') {
        is_real = true;
        ++pos_;
        if ((c == 'E' || c == 'e') && pos_ < s_.size() && (s_[pos_] == '+' || s_[pos_] == '-')) ++pos_;
        continue;
      }
      break;
    }
    std::string token(s_.substr(start, pos_ - start));
    if (token.empty() || token == "+" || token == "-") { pos_ = start; return Fail("bad number"); }
    if (!is_real) {
      const char* first = token.data() + (token[0] == '+' ? 1 : 0);
      const auto [p, ec] = std::from_chars(first, token.data() + token.size(), v.integer);
      if (ec != std::errc() || p != token.data() + token.size()) { pos_ = start; return Fail("bad integer"); }
      v.kind = StepValue::Kind::kInteger;
      v.real = static_cast<double>(v.integer);
      return Status::Ok();
    }
    // STEP allows "1." and "5.E-05", which strtod reads; from_chars would not.
    char* end = nullptr;
    v.real = std::strtod(token.c_str(), &end);
    if (end != token.c_str() + token.size()) { pos_ = start; return Fail("bad real"); }
    v.kind = StepValue::Kind::kReal;
    return Status::Ok();
  }

  Status ParseTyped(StepValue& v, int depth) {
    const size_t start = pos_;
    ++pos_;
    while (pos_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[pos_])) || s_[pos_] == '_' || s_[pos_] == '-')) ++pos_;
    v.text = std::string(s_.substr(start, pos_ - start));
    for (char& ch : v.text) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    SkipSpace();
    if (pos_ >= s_.size() || s_[pos_] != '(') { pos_ = start; return Fail("keyword without '(' (typed value)"); }
    ++pos_;
    v.kind = StepValue::Kind::kTyped;
    return ParseSequence(v.items, depth + 1, ')');
  }
};

}  // namespace

std::vector<std::string_view> SplitStepArguments(std::string_view args) {
  std::vector<std::string_view> parts;
  if (args.find_first_not_of(" \t\r\n") == std::string_view::npos) return parts;
  int depth = 0;
  size_t start = 0;
  for (size_t i = 0; i < args.size(); ++i) {
    const char c = args[i];
    if (c == '\'') {
      for (++i; i < args.size(); ++i) {
        if (args[i] != '\'') continue;
        if (i + 1 < args.size() && args[i + 1] == '\'') { ++i; continue; }
        break;
      }
    } else if (c == '"') {
      const size_t close = args.find('"', i + 1);
      i = close == std::string_view::npos ? args.size() : close;
    } else if (c == '/' && i + 1 < args.size() && args[i + 1] == '*') {
      const size_t close = args.find("*/", i + 2);
      i = close == std::string_view::npos ? args.size() : close + 1;
    } else if (c == '(') {
      ++depth;
    } else if (c == ')') {
      --depth;
    } else if (c == ',' && depth == 0) {
      parts.push_back(args.substr(start, i - start));
      start = i + 1;
    }
  }
  parts.push_back(args.substr(start));
  return parts;
}

Result<std::vector<StepValue>> ParseStepArguments(std::string_view args, size_t base_offset) {
  return ValueParser(args, base_offset).ParseAll();
}

}  // namespace asbuilt::bim
