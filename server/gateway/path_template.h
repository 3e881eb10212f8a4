// A REST path template in the google.api.http style the protos' "REST:"
// comments use: literal segments, whole-segment variables and an optional
// custom verb on the last segment, e.g. "/v1/jobs/{id}:cancel" or
// "/v1/jobs/{job_id}/artifacts/{name}".
//
// A variable binds one non-empty segment that contains no ':' (ids and
// artifact names never do), so "/v1/jobs/j1:cancel" matches only the
// template with the verb, never "/v1/jobs/{id}" with id "j1:cancel".
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/common/error.h"

namespace asbuilt::gateway {

// Variable name (a request field path) -> the bound segment, in template order.
using PathBindings = std::vector<std::pair<std::string, std::string>>;

class PathTemplate {
 public:
  // kInvalidArgument naming the template for a malformed one (no leading
  // '/', empty segment, unbalanced braces, verb not on the last segment).
  static Result<PathTemplate> Parse(std::string_view text);

  // The bindings when `path` (already URL-decoded) matches, else nullopt.
  std::optional<PathBindings> Match(std::string_view path) const;

  const std::string& text() const { return text_; }

 private:
  struct Segment {
    std::string literal;   // set for a literal segment
    std::string variable;  // set for a variable segment
  };
  std::string text_;
  std::vector<Segment> segments_;
  std::string verb_;  // without the ':'; empty when none
};

}  // namespace asbuilt::gateway
