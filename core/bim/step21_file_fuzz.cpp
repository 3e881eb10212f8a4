// libFuzzer target for the STEP-21 layer: any bytes either parse or fail
// with kInvalidData; a parsed file writes back byte for byte, every
// instance's arguments parse or fail with a typed error, and an appended
// instance re-parses.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "core/bim/step21_file.h"

namespace {

void Check(bool condition) {
  if (!condition) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace asbuilt;
  using namespace asbuilt::bim;
  std::string text(reinterpret_cast<const char*>(data), size);
  Result<Step21File> file = Step21File::Parse(text, "fuzz.ifc");
  if (!file.ok()) {
    Check(file.error().code == ErrorCode::kInvalidData);
    return 0;
  }
  Step21Edits unchanged(*file);
  Check(unchanged.Write() == text);
  for (const StepEntity& e : file->entities()) {
    Result<std::vector<StepValue>> args = file->Arguments(e);
    Check(args.ok() || args.error().code == ErrorCode::kInvalidData || e.complex);
  }
  Step21Edits edits(*file);
  edits.Append("IFCCARTESIANPOINT", "(0.,0.,0.)");
  Result<Step21File> again = Step21File::Parse(edits.Write(), "fuzz2.ifc");
  Check(again.ok() && again->entities().size() == file->entities().size() + 1);
  return 0;
}
