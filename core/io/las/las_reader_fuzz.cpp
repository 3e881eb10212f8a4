// libFuzzer target: arbitrary bytes as a .las file (see tests/fuzz/reader_harness.h).
#include "core/io/las/las_format.h"
#include "tests/fuzz/reader_harness.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  (void)asbuilt::io::IsLazHeader(data, size);
  return asbuilt::fuzz::FuzzReader(data, size, "las", [](const std::string& path, const asbuilt::io::ReadOptions& o) {
    return asbuilt::io::ReadLas(path, o);
  });
}
