// Incremental SHA-256 (OpenSSL EVP) with lowercase hex output. Content
// addresses of blobs, upload checks and API-token hashes all use it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "core/common/error.h"

namespace asbuilt::storage {

inline constexpr size_t kSha256HexLength = 64;

class Sha256 {
 public:
  Sha256();
  ~Sha256();
  Sha256(const Sha256&) = delete;
  Sha256& operator=(const Sha256&) = delete;

  void Update(const void* data, size_t n);
  void Update(std::string_view bytes) { Update(bytes.data(), bytes.size()); }
  // The digest of everything given so far as 64 lowercase hex digits; the
  // hasher then starts over, empty.
  std::string FinishHex();

 private:
  void* ctx_;  // EVP_MD_CTX*, kept opaque so OpenSSL stays out of this header
};

std::string Sha256Hex(std::string_view bytes);

// Streams the file through the hasher in 1 MiB reads; kNotFound / kIoError name the file.
struct FileDigest {
  std::string sha256;
  uint64_t size = 0;
};
Result<FileDigest> Sha256File(const std::filesystem::path& path);

// True for exactly 64 lowercase hex digits (the only form we store or accept).
bool IsSha256Hex(std::string_view text);

}  // namespace asbuilt::storage
