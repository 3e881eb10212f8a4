// libFuzzer target: arbitrary bytes as a .ply file (see tests/fuzz/reader_harness.h).
#include "core/io/ply/ply_format.h"
#include "tests/fuzz/reader_harness.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return asbuilt::fuzz::FuzzReader(data, size, "ply", [](const std::string& path, const asbuilt::io::ReadOptions& o) {
    return asbuilt::io::ReadPly(path, o);
  });
}
