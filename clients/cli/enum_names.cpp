#include "clients/cli/enum_names.h"

#include <google/protobuf/descriptor.h>

#include <cctype>
#include <charconv>

namespace asbuilt::cli {
namespace {

namespace pb = google::protobuf;

// "NormalsMode" -> "NORMALS_MODE_": the prefix the protobuf style guide puts on values.
std::string EnumValuePrefix(const pb::EnumDescriptor& descriptor) {
  std::string prefix;
  for (char c : descriptor.name()) {
    if (std::isupper(static_cast<unsigned char>(c)) && !prefix.empty()) prefix += '_';
    prefix += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  }
  prefix += '_';
  return prefix;
}

std::string ToUpper(std::string_view text) {
  std::string upper(text);
  for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return upper;
}

std::string ToLower(std::string_view text) {
  std::string lower(text);
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return lower;
}

}  // namespace

std::string ShortEnumName(const pb::EnumValueDescriptor& value) {
  const std::string prefix = EnumValuePrefix(*value.type());
  const std::string_view name = value.name();
  return ToLower(name.starts_with(prefix) ? name.substr(prefix.size()) : name);
}

std::string ShortEnumName(const pb::EnumDescriptor& descriptor, int number) {
  const pb::EnumValueDescriptor* value = descriptor.FindValueByNumber(number);
  return value ? ShortEnumName(*value) : std::to_string(number);
}

const pb::EnumValueDescriptor* FindEnumValue(const pb::EnumDescriptor& descriptor, std::string_view text) {
  const std::string upper = ToUpper(text);
  const std::string prefix = EnumValuePrefix(descriptor);
  for (int i = 0; i < descriptor.value_count(); ++i) {
    const pb::EnumValueDescriptor* value = descriptor.value(i);
    if (value->name() == upper || value->name() == prefix + upper) return value;
  }
  int number = 0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, number);
  if (ec == std::errc() && ptr == end && !text.empty()) return descriptor.FindValueByNumber(number);
  return nullptr;
}

std::string EnumNameList(const pb::EnumDescriptor& descriptor, bool skip_unspecified) {
  std::string list;
  for (int i = 0; i < descriptor.value_count(); ++i) {
    const std::string name = ShortEnumName(*descriptor.value(i));
    if (skip_unspecified && name == "unspecified") continue;
    if (!list.empty()) list += ", ";
    list += name;
  }
  return list;
}

}  // namespace asbuilt::cli
