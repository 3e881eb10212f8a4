#include "core/io/las/las_fields.h"

namespace asbuilt::io::las {

bool IsLasRecordField(std::string_view name) {
  for (const auto& f : kAllRecordFields) {
    if (f.name == name) return true;
  }
  return false;
}

}  // namespace asbuilt::io::las
