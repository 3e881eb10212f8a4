// libFuzzer entry: arbitrary bytes as a .ply file must give a value or a typed
// error, never a crash, hang, leak or out-of-bounds access.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>

#include "core/io/ply/ply_format.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // /dev/shm keeps the per-input file off the disk.
  static const std::string path = "/dev/shm/asbuilt-fuzz-ply-" + std::to_string(::getpid()) + ".ply";
  FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return 0;
  if (size > 0) std::fwrite(data, 1, size, f);
  std::fclose(f);
  for (auto policy : {asbuilt::io::NonFinitePolicy::kError, asbuilt::io::NonFinitePolicy::kDrop}) {
    asbuilt::io::ReadOptions options;
    options.non_finite = policy;
    auto result = asbuilt::io::ReadPly(path, options);
    if (result.ok() && !result->cloud.Validate().ok()) __builtin_trap();  // a read cloud is consistent
  }
  std::remove(path.c_str());
  return 0;
}
