#include "clients/cli/image_folder_tar.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

namespace asbuilt::cli {
namespace {

constexpr size_t kBlock = 512;

bool IsJpeg(const std::filesystem::path& file) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".jpg" || ext == ".jpeg";
}

void Octal(char* field, size_t width, uint64_t value) {  // width - 1 digits and a NUL
  std::snprintf(field, width, "%0*llo", static_cast<int>(width - 1), static_cast<unsigned long long>(value));
}

std::array<char, kBlock> Header(const std::string& name, uint64_t size) {
  std::array<char, kBlock> h{};
  std::memcpy(h.data(), name.data(), name.size());
  Octal(h.data() + 100, 8, 0644);
  Octal(h.data() + 108, 8, 0);
  Octal(h.data() + 116, 8, 0);
  Octal(h.data() + 124, 12, size);
  Octal(h.data() + 136, 12, 0);
  h[156] = '0';  // a regular file
  std::memcpy(h.data() + 257, "ustar", 6);
  std::memcpy(h.data() + 263, "00", 2);
  std::memset(h.data() + 148, ' ', 8);  // the checksum counts its own field as spaces
  unsigned sum = 0;
  for (char c : h) sum += static_cast<unsigned char>(c);
  std::snprintf(h.data() + 148, 8, "%06o", sum);
  h[155] = ' ';
  return h;
}

grpc::Status Unavailable(const std::string& what) { return grpc::Status(grpc::StatusCode::UNAVAILABLE, what); }

}  // namespace

grpc::Status PackImageFolder(const std::filesystem::path& folder, const std::filesystem::path& tar, size_t* images) {
  std::error_code ec;
  std::vector<std::filesystem::path> photos;
  for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
    if (entry.is_regular_file() && IsJpeg(entry.path())) photos.push_back(entry.path());
  }
  if (ec) return Unavailable(fmt::format("{}: cannot list the folder: {}", folder.string(), ec.message()));
  if (photos.empty()) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                        fmt::format("{}: no .jpg/.jpeg photo in the folder", folder.string()));
  }
  std::sort(photos.begin(), photos.end());
  std::ofstream out(tar, std::ios::binary | std::ios::trunc);
  if (!out) return Unavailable(fmt::format("{}: cannot create: {}", tar.string(), std::strerror(errno)));
  std::vector<char> buffer;
  for (const auto& photo : photos) {
    const std::string name = photo.filename().string();
    if (name.size() > 100) {
      return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                          fmt::format("{}: file name longer than 100 bytes", photo.string()));
    }
    std::ifstream in(photo, std::ios::binary);
    if (!in) return Unavailable(fmt::format("{}: cannot open: {}", photo.string(), std::strerror(errno)));
    buffer.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    if (in.bad()) return Unavailable(fmt::format("{}: read failed", photo.string()));
    const auto header = Header(name, buffer.size());
    out.write(header.data(), kBlock);
    out.write(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    const size_t pad = (kBlock - buffer.size() % kBlock) % kBlock;
    const std::array<char, kBlock> zeros{};
    out.write(zeros.data(), static_cast<std::streamsize>(pad));
  }
  const std::array<char, kBlock> zeros{};
  out.write(zeros.data(), kBlock);
  out.write(zeros.data(), kBlock);
  out.close();
  if (!out) return Unavailable(fmt::format("{}: write failed (disk full?)", tar.string()));
  if (images) *images = photos.size();
  return grpc::Status::OK;
}

}  // namespace asbuilt::cli
