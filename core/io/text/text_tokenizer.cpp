#include "core/io/text/text_tokenizer.h"
#include "core/common/ascii_text.h"

#include <charconv>

namespace asbuilt::io::text {

namespace {
inline bool IsBlank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

}  // namespace

bool IsCommentLine(std::string_view line) {
  line = TrimAsciiSpace(line);
  return line.starts_with('#') || line.starts_with("//");
}

bool IsSkippableLine(std::string_view line) {
  return TrimAsciiSpace(line).empty() || IsCommentLine(line);
}

std::string_view CommentBody(std::string_view line) {
  line = TrimAsciiSpace(line);
  if (line.starts_with('#')) line.remove_prefix(1);
  else if (line.starts_with("//")) line.remove_prefix(2);
  return TrimAsciiSpace(line);
}

char DetectDelimiter(std::string_view line) {
  if (line.find(';') != std::string_view::npos) return ';';
  if (line.find(',') != std::string_view::npos) return ',';
  if (TrimAsciiSpace(line).find('\t') != std::string_view::npos) {
    // Tabs mixed with runs of spaces ("1 \t 2") still split on the tab.
    return '\t';
  }
  return kBlank;
}

void SplitFields(std::string_view line, char delimiter, std::vector<std::string_view>& fields) {
  fields.clear();
  line = TrimAsciiSpace(line);
  if (line.empty()) return;
  if (delimiter == kBlank) {
    size_t i = 0;
    while (i < line.size()) {
      size_t j = i;
      while (j < line.size() && !IsBlank(line[j])) ++j;
      fields.push_back(line.substr(i, j - i));
      while (j < line.size() && IsBlank(line[j])) ++j;
      i = j;
    }
    return;
  }
  size_t start = 0;
  for (;;) {
    const size_t at = line.find(delimiter, start);
    if (at == std::string_view::npos) {
      const std::string_view last = TrimAsciiSpace(line.substr(start));
      // "1,2,3," ends with a delimiter: no empty fourth field.
      if (!(last.empty() && start > 0)) fields.push_back(last);
      return;
    }
    fields.push_back(TrimAsciiSpace(line.substr(start, at - start)));
    start = at + 1;
  }
}

bool ParseNumber(std::string_view field, double& value) {
  const char* begin = field.data();
  const char* end = begin + field.size();
  // from_chars rejects a leading '+'; accept it (but not "+-1").
  if (begin != end && *begin == '+') {
    ++begin;
    if (begin != end && *begin == '-') return false;
  }
  if (begin == end) return false;
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  return ec == std::errc() && ptr == end;
}

}  // namespace asbuilt::io::text
