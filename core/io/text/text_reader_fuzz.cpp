// libFuzzer target: arbitrary bytes as a delimited-text point cloud. The
// reader must return a value or an Error, never crash, hang or leak.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>

#include "core/io/text/text_format.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = "/dev/shm/asbuilt_fuzz_text_" + std::to_string(::getpid()) + ".xyz";
  FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return 0;
  std::fwrite(data, 1, size, f);
  std::fclose(f);
  asbuilt::io::ReadOptions options;
  // The first byte picks a policy so both paths get explored.
  if (size > 0 && (data[0] & 1)) options.non_finite = asbuilt::io::NonFinitePolicy::kDrop;
  auto result = asbuilt::io::ReadText(path, options);
  if (result.ok() && !result->cloud.Validate().ok()) __builtin_trap();
  return 0;
}
