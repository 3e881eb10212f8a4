// The static folder the gateway serves (the dashboard of a later issue):
// GET / is index.html, a folder is its index.html, and nothing outside the
// folder is ever served: the request path must be clean (no "..", ".",
// hidden ".name" or empty segments, backslashes or NUL after URL-decoding),
// and the file's canonical path (all symlinks resolved) must still lie
// inside the folder's canonical path, so a symlink that leads out is
// refused too.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace asbuilt::gateway {

class StaticFiles {
 public:
  // `root` must be an existing folder (checked by the gateway at start).
  explicit StaticFiles(const std::filesystem::path& root);

  // The regular file to serve for a decoded URL path, or nullopt (404).
  std::optional<std::filesystem::path> Resolve(std::string_view url_path) const;

  const std::filesystem::path& root() const { return root_; }

 private:
  std::filesystem::path root_;  // canonical
};

// By extension, lower-case: "text/html; charset=utf-8", "application/javascript", ...
// application/octet-stream when unknown.
std::string_view MediaTypeForFile(const std::filesystem::path& file);

}  // namespace asbuilt::gateway
