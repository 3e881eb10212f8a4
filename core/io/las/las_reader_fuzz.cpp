// libFuzzer target: arbitrary bytes as a LAS file. The reader must return a
// value or an Error, never crash, hang or read out of bounds.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>

#include "core/io/las/las_format.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = "/dev/shm/asbuilt_fuzz_las_" + std::to_string(::getpid()) + ".las";
  FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return 0;
  std::fwrite(data, 1, size, f);
  std::fclose(f);
  (void)asbuilt::io::IsLazHeader(data, size);
  auto result = asbuilt::io::ReadLas(path);
  if (result.ok()) {
    // Whatever was read must be a consistent cloud.
    if (!result->cloud.Validate().ok()) __builtin_trap();
  }
  return 0;
}
