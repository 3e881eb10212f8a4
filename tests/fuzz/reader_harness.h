// The body of every reader fuzzer: arbitrary bytes become a file (in
// /dev/shm, off the disk), the reader must return a value or a typed Error
// under both NaN policies, and any cloud it returns must be consistent.
// Never a crash, hang, leak or out-of-bounds access (ASan/UBSan watch).
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>

#include "core/io/base/read_options.h"

namespace asbuilt::fuzz {

template <typename Reader>
int FuzzReader(const uint8_t* data, size_t size, const char* extension, Reader&& read) {
  static const std::string path =
      "/dev/shm/asbuilt-fuzz-" + std::to_string(::getpid()) + "." + extension;
  FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return 0;
  if (size > 0) std::fwrite(data, 1, size, f);
  std::fclose(f);
  for (auto policy : {io::NonFinitePolicy::kError, io::NonFinitePolicy::kDrop}) {
    io::ReadOptions options;
    options.non_finite = policy;
    auto result = read(path, options);
    if (result.ok() && !result->cloud.Validate().ok()) __builtin_trap();
  }
  std::remove(path.c_str());
  return 0;
}

}  // namespace asbuilt::fuzz
