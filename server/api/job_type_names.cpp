#include "server/api/job_type_names.h"

namespace asbuilt::api {

std::string JobTypeName(v1::JobType type) {
  if (type == v1::JOB_TYPE_UNSPECIFIED || !v1::JobType_IsValid(type)) return "";
  std::string name = v1::JobType_Name(type);
  constexpr std::string_view kPrefix = "JOB_TYPE_";
  if (name.starts_with(kPrefix)) name.erase(0, kPrefix.size());
  for (char& c : name) c = static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
  return name;
}

v1::JobType ParseJobTypeName(std::string_view name) {
  const auto* values = v1::JobType_descriptor();
  for (int i = 0; i < values->value_count(); ++i) {
    const auto type = static_cast<v1::JobType>(values->value(i)->number());
    if (type != v1::JOB_TYPE_UNSPECIFIED && JobTypeName(type) == name) return type;
  }
  return v1::JOB_TYPE_UNSPECIFIED;
}

std::string AllJobTypeNames() {
  std::string out;
  const auto* values = v1::JobType_descriptor();
  for (int i = 0; i < values->value_count(); ++i) {
    const std::string name = JobTypeName(static_cast<v1::JobType>(values->value(i)->number()));
    if (name.empty()) continue;
    if (!out.empty()) out += ", ";
    out += name;
  }
  return out;
}

}  // namespace asbuilt::api
