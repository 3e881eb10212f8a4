// libFuzzer target: arbitrary bytes as a .pcd file (see tests/fuzz/reader_harness.h).
#include "core/io/pcd/pcd_format.h"
#include "tests/fuzz/reader_harness.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return asbuilt::fuzz::FuzzReader(data, size, "pcd", [](const std::string& path, const asbuilt::io::ReadOptions& o) {
    return asbuilt::io::ReadPcd(path, o);
  });
}
