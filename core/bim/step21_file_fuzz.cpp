// libFuzzer target for the STEP-21 layer and what sits on it: any bytes
// either parse or fail with kInvalidData; a parsed file writes back byte for
// byte, every instance's arguments parse or fail with a typed error, an
// appended instance re-parses; the IFC design reader never crashes on a
// parsed file, and what it reads the updater writes back (no updates: the
// same bytes; status flags: a file that parses again).
#include <cstdint>
#include <cstdlib>
#include <string>

#include "core/bim/ifc_design_reader.h"
#include "core/bim/ifc_update_writer.h"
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

  Result<DesignModel> design = ReadIfcDesign(*file);
  if (!design.ok()) return 0;
  Check(!design->components.empty());
  Result<std::string> same = WriteUpdatedIfc(*file, *design, {});
  Check(same.ok() && *same == text);
  std::vector<ComponentUpdate> flags;
  for (const DesignComponent& c : design->components) {
    ComponentUpdate u;
    u.status = UpdateStatus::kMissing;
    u.design_step_id = c.step_id;
    flags.push_back(u);
  }
  Result<std::string> flagged = WriteUpdatedIfc(*file, *design, flags);
  if (flagged.ok()) Check(Step21File::Parse(*flagged, "fuzz3.ifc").ok());
  return 0;
}
