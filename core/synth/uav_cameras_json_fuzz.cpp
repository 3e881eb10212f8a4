// libFuzzer target: cameras.json (and truth.json, which shares the JSON
// reader in json_node.h) from arbitrary bytes must give a value or a typed
// error, never a crash, hang or sanitizer report.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/synth/truth_json.h"
#include "core/synth/uav_cameras_json.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto cameras = asbuilt::synth::ParseUavCamerasJson(text, "fuzz.json");
  if (cameras.ok()) {
    // What was read writes back and reads again.
    auto again = asbuilt::synth::ParseUavCamerasJson(asbuilt::synth::UavCamerasToJson(*cameras), "again.json");
    if (!again.ok() || again->images.size() != cameras->images.size()) __builtin_trap();
  }
  (void)asbuilt::synth::ParseTruthJson(text, "fuzz.json");
  return 0;
}
