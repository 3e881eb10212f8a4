#include "server/gateway/path_template.h"

namespace asbuilt::gateway {
namespace {

std::vector<std::string_view> SplitSegments(std::string_view path) {
  std::vector<std::string_view> segments;
  size_t start = 1;  // after the leading '/'
  while (true) {
    const size_t slash = path.find('/', start);
    if (slash == std::string_view::npos) {
      segments.push_back(path.substr(start));
      return segments;
    }
    segments.push_back(path.substr(start, slash - start));
    start = slash + 1;
  }
}

bool IsFieldPathChar(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '.';
}

Error BadTemplate(std::string_view text, std::string_view why) {
  return MakeError(ErrorCode::kInvalidArgument,
                   "path template '" + std::string(text) + "': " + std::string(why));
}

}  // namespace

Result<PathTemplate> PathTemplate::Parse(std::string_view text) {
  if (text.empty() || text.front() != '/') return BadTemplate(text, "must start with '/'");
  PathTemplate result;
  result.text_ = std::string(text);
  const std::vector<std::string_view> parts = SplitSegments(text);
  for (size_t i = 0; i < parts.size(); ++i) {
    std::string_view part = parts[i];
    const size_t colon = part.find(':');
    if (colon != std::string_view::npos) {
      if (i + 1 != parts.size()) return BadTemplate(text, "a verb may follow only the last segment");
      result.verb_ = std::string(part.substr(colon + 1));
      if (result.verb_.empty()) return BadTemplate(text, "empty verb");
      part = part.substr(0, colon);
    }
    if (part.empty()) return BadTemplate(text, "empty segment");
    Segment segment;
    if (part.front() == '{') {
      if (part.size() < 3 || part.back() != '}') return BadTemplate(text, "unbalanced '{'");
      segment.variable = std::string(part.substr(1, part.size() - 2));
      for (char c : segment.variable) {
        if (!IsFieldPathChar(c)) return BadTemplate(text, "variable names are field paths");
      }
    } else {
      if (part.find_first_of("{}") != std::string_view::npos) {
        return BadTemplate(text, "a variable must be a whole segment");
      }
      segment.literal = std::string(part);
    }
    result.segments_.push_back(std::move(segment));
  }
  return result;
}

std::optional<PathBindings> PathTemplate::Match(std::string_view path) const {
  if (path.empty() || path.front() != '/') return std::nullopt;
  if (!verb_.empty()) {
    const std::string suffix = ":" + verb_;
    if (path.size() <= suffix.size() || !path.ends_with(suffix)) return std::nullopt;
    path.remove_suffix(suffix.size());
  }
  const std::vector<std::string_view> parts = SplitSegments(path);
  if (parts.size() != segments_.size()) return std::nullopt;
  PathBindings bindings;
  for (size_t i = 0; i < parts.size(); ++i) {
    const Segment& segment = segments_[i];
    if (segment.variable.empty()) {
      if (parts[i] != segment.literal) return std::nullopt;
      continue;
    }
    if (parts[i].empty() || parts[i].find(':') != std::string_view::npos) return std::nullopt;
    bindings.emplace_back(segment.variable, std::string(parts[i]));
  }
  return bindings;
}

}  // namespace asbuilt::gateway
