#include "server/gateway/static_files.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <system_error>
#include <utility>

namespace asbuilt::gateway {
namespace {

namespace fs = std::filesystem;

// Every segment of a clean path is a plain name: not empty (no "//"), not
// "." or "..", no backslash or NUL (which the OS or a later join could read
// differently).
bool IsCleanRelativePath(std::string_view relative) {
  if (relative.find('\\') != std::string_view::npos || relative.find('\0') != std::string_view::npos) {
    return false;
  }
  if (relative.ends_with('/')) relative.remove_suffix(1);  // "docs/" is the folder docs
  if (relative.empty()) return true;
  size_t start = 0;
  while (true) {
    const size_t slash = relative.find('/', start);
    const std::string_view segment = relative.substr(start, slash == std::string_view::npos ? slash : slash - start);
    if (segment.empty() || segment.front() == '.') return false;  // ".", "..", and hidden files
    if (slash == std::string_view::npos) return true;
    start = slash + 1;
  }
}

bool IsInside(const fs::path& root, const fs::path& candidate) {
  const auto [root_end, candidate_it] =
      std::mismatch(root.begin(), root.end(), candidate.begin(), candidate.end());
  (void)candidate_it;
  return root_end == root.end();
}

}  // namespace

StaticFiles::StaticFiles(const fs::path& root) {
  std::error_code error;
  root_ = fs::canonical(root, error);
  if (error) root_ = root;  // Resolve then finds nothing: canonical() of files below fails too
}

std::optional<fs::path> StaticFiles::Resolve(std::string_view url_path) const {
  if (url_path.empty() || url_path.front() != '/') return std::nullopt;
  const std::string_view relative = url_path.substr(1);
  if (!IsCleanRelativePath(relative)) return std::nullopt;
  fs::path candidate = root_ / fs::path(std::string(relative));
  std::error_code error;
  if (fs::is_directory(candidate, error)) candidate /= "index.html";
  const fs::path resolved = fs::canonical(candidate, error);
  if (error || !IsInside(root_, resolved)) return std::nullopt;
  if (!fs::is_regular_file(resolved, error) || error) return std::nullopt;
  return resolved;
}

std::string_view MediaTypeForFile(const fs::path& file) {
  static constexpr std::array<std::pair<std::string_view, std::string_view>, 22> kTypes = {{
      {".html", "text/html; charset=utf-8"},
      {".htm", "text/html; charset=utf-8"},
      {".css", "text/css; charset=utf-8"},
      {".js", "text/javascript; charset=utf-8"},
      {".mjs", "text/javascript; charset=utf-8"},
      {".json", "application/json"},
      {".map", "application/json"},
      {".wasm", "application/wasm"},
      {".svg", "image/svg+xml"},
      {".png", "image/png"},
      {".jpg", "image/jpeg"},
      {".jpeg", "image/jpeg"},
      {".gif", "image/gif"},
      {".webp", "image/webp"},
      {".ico", "image/x-icon"},
      {".txt", "text/plain; charset=utf-8"},
      {".woff", "font/woff"},
      {".woff2", "font/woff2"},
      {".ply", "application/ply"},
      {".glb", "model/gltf-binary"},
      {".gltf", "model/gltf+json"},
      {".xml", "application/xml"},
  }};
  std::string extension = file.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  for (const auto& [known, type] : kTypes) {
    if (extension == known) return type;
  }
  return "application/octet-stream";
}

}  // namespace asbuilt::gateway
