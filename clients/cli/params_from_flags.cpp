#include "clients/cli/params_from_flags.h"

#include <fmt/format.h>
#include <google/protobuf/descriptor.h>
#include <google/protobuf/message.h>
#include <google/protobuf/util/json_util.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>
#include <optional>

#include "asbuilt/v1/common.pb.h"
#include "clients/cli/enum_names.h"
#include "clients/cli/job_input_spec.h"

namespace asbuilt::cli {
namespace {

namespace pb = google::protobuf;

grpc::Status Invalid(std::string_view path, const std::string& why) {
  return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, fmt::format("--set {}: {}", path, why));
}

struct PathSegment {
  std::string_view name;
  std::optional<size_t> index;
};

bool ParseIndex(std::string_view text, size_t* index) {
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, *index);
  return ec == std::errc() && ptr == end && !text.empty();
}

// "tolerances.rules[0].kind" -> {tolerances}, {rules, 0}, {kind}.
grpc::Status SplitPath(std::string_view path, std::vector<PathSegment>* segments) {
  size_t start = 0;
  while (start <= path.size()) {
    size_t dot = path.find('.', start);
    if (dot == std::string_view::npos) dot = path.size();
    std::string_view part = path.substr(start, dot - start);
    PathSegment segment;
    const size_t bracket = part.find('[');
    if (bracket != std::string_view::npos) {
      size_t index = 0;
      if (!part.ends_with(']') || !ParseIndex(part.substr(bracket + 1, part.size() - bracket - 2), &index)) {
        return Invalid(path, fmt::format("'{}': a list element is written name[N] with N >= 0", part));
      }
      segment.index = index;
      part = part.substr(0, bracket);
    }
    if (part.empty()) return Invalid(path, "empty field name in the path");
    segment.name = part;
    segments->push_back(segment);
    start = dot + 1;
  }
  return grpc::Status::OK;
}

const pb::FieldDescriptor* FindField(const pb::Descriptor& descriptor, std::string_view name) {
  if (const pb::FieldDescriptor* field = descriptor.FindFieldByName(std::string(name))) return field;
  for (int i = 0; i < descriptor.field_count(); ++i) {
    if (descriptor.field(i)->json_name() == name) return descriptor.field(i);
  }
  return nullptr;
}

bool IsType(const pb::Descriptor& descriptor, const pb::Descriptor* expected) {
  return descriptor.full_name() == expected->full_name();
}

std::string ToLower(std::string_view text) {
  std::string lower(text);
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return lower;
}

std::optional<bool> ParseBool(std::string_view text) {
  const std::string lower = ToLower(text);
  if (lower == "true" || lower == "1" || lower == "yes" || lower == "on") return true;
  if (lower == "false" || lower == "0" || lower == "no" || lower == "off") return false;
  return std::nullopt;
}

// The whole text must be the number; out-of-range values are refused.
template <typename T>
std::optional<T> ParseNumber(std::string_view text) {
  T value{};
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end || text.empty()) return std::nullopt;
  if constexpr (std::is_floating_point_v<T>) {
    if (!std::isfinite(value)) return std::nullopt;
  }
  return value;
}

// Where a scalar goes: the singular field, element `index` of a list, or a
// new element at the end.
enum class Slot { kSingular, kElement, kAppend };
struct Target {
  pb::Message* message;
  const pb::FieldDescriptor* field;
  Slot slot;
  int index;
};

template <typename T, typename Set, typename SetRepeated, typename Add>
void Store(const Target& target, Set set, SetRepeated set_repeated, Add add, T value) {
  const pb::Reflection* reflection = target.message->GetReflection();
  switch (target.slot) {
    case Slot::kSingular:
      (reflection->*set)(target.message, target.field, std::move(value));
      break;
    case Slot::kElement:
      (reflection->*set_repeated)(target.message, target.field, target.index, std::move(value));
      break;
    case Slot::kAppend:
      (reflection->*add)(target.message, target.field, std::move(value));
      break;
  }
}

template <typename T>
grpc::Status ParseAndStoreNumber(const Target& target, std::string_view value, std::string_view path,
                                 std::string_view type_name, void (pb::Reflection::*set)(pb::Message*, const pb::FieldDescriptor*, T) const,
                                 void (pb::Reflection::*set_repeated)(pb::Message*, const pb::FieldDescriptor*, int, T) const,
                                 void (pb::Reflection::*add)(pb::Message*, const pb::FieldDescriptor*, T) const) {
  std::optional<T> number = ParseNumber<T>(value);
  if (!number) {
    const char* what = std::is_floating_point_v<T> ? "a finite number" : "an integer in range";
    return Invalid(path, fmt::format("'{}' is not {} ({})", value, what, type_name));
  }
  Store(target, set, set_repeated, add, *number);
  return grpc::Status::OK;
}

grpc::Status StoreScalar(const Target& target, std::string_view value, std::string_view path) {
  const pb::FieldDescriptor* field = target.field;
  using R = pb::Reflection;
  switch (field->cpp_type()) {
    case pb::FieldDescriptor::CPPTYPE_INT32:
      return ParseAndStoreNumber<int32_t>(target, value, path, "int32", &R::SetInt32, &R::SetRepeatedInt32, &R::AddInt32);
    case pb::FieldDescriptor::CPPTYPE_INT64:
      return ParseAndStoreNumber<int64_t>(target, value, path, "int64", &R::SetInt64, &R::SetRepeatedInt64, &R::AddInt64);
    case pb::FieldDescriptor::CPPTYPE_UINT32:
      return ParseAndStoreNumber<uint32_t>(target, value, path, "uint32", &R::SetUInt32, &R::SetRepeatedUInt32, &R::AddUInt32);
    case pb::FieldDescriptor::CPPTYPE_UINT64:
      return ParseAndStoreNumber<uint64_t>(target, value, path, "uint64", &R::SetUInt64, &R::SetRepeatedUInt64, &R::AddUInt64);
    case pb::FieldDescriptor::CPPTYPE_DOUBLE:
      return ParseAndStoreNumber<double>(target, value, path, "double", &R::SetDouble, &R::SetRepeatedDouble, &R::AddDouble);
    case pb::FieldDescriptor::CPPTYPE_FLOAT:
      return ParseAndStoreNumber<float>(target, value, path, "float", &R::SetFloat, &R::SetRepeatedFloat, &R::AddFloat);
    case pb::FieldDescriptor::CPPTYPE_BOOL: {
      std::optional<bool> flag = ParseBool(value);
      if (!flag) return Invalid(path, fmt::format("'{}' is not a bool (true/false, 1/0, yes/no, on/off)", value));
      Store(target, &R::SetBool, &R::SetRepeatedBool, &R::AddBool, *flag);
      return grpc::Status::OK;
    }
    case pb::FieldDescriptor::CPPTYPE_ENUM: {
      const pb::EnumValueDescriptor* enum_value = FindEnumValue(*field->enum_type(), value);
      if (!enum_value) {
        return Invalid(path, fmt::format("'{}' is not a {}; valid values: {}", value, field->enum_type()->name(),
                                         EnumNameList(*field->enum_type())));
      }
      Store(target, &R::SetEnumValue, &R::SetRepeatedEnumValue, &R::AddEnumValue, enum_value->number());
      return grpc::Status::OK;
    }
    case pb::FieldDescriptor::CPPTYPE_STRING:
      Store(target, &R::SetString, &R::SetRepeatedString, &R::AddString, std::string(value));
      return grpc::Status::OK;
    case pb::FieldDescriptor::CPPTYPE_MESSAGE:
      break;
  }
  return Invalid(path, "internal: not a scalar field");
}

grpc::Status ParseVec3d(std::string_view value, std::string_view path, v1::Vec3d* out) {
  double xyz[3];
  size_t start = 0;
  for (int i = 0; i < 3; ++i) {
    const size_t comma = value.find(',', start);
    const bool last = i == 2;
    if (last != (comma == std::string_view::npos)) {
      return Invalid(path, fmt::format("'{}' is not a point: give x,y,z or JSON {{\"x\": ...}}", value));
    }
    const std::string_view part = value.substr(start, last ? std::string_view::npos : comma - start);
    std::optional<double> number = ParseNumber<double>(part);
    if (!number) return Invalid(path, fmt::format("'{}' in '{}' is not a finite number", part, value));
    xyz[i] = *number;
    start = comma + 1;
  }
  out->set_x(xyz[0]);
  out->set_y(xyz[1]);
  out->set_z(xyz[2]);
  return grpc::Status::OK;
}

grpc::Status ParseJson(const std::string& json, std::string_view path, pb::Message* out) {
  pb::util::JsonParseOptions options;
  options.ignore_unknown_fields = false;
  pb::util::Status status = pb::util::JsonStringToMessage(json, out, options);
  if (!status.ok()) {
    return Invalid(path, fmt::format("not valid JSON for {}: {}", out->GetDescriptor()->full_name(),
                                     std::string(status.message())));
  }
  return grpc::Status::OK;
}

// A whole message from one value: JSON, or a shorthand of the types that
// have one.
grpc::Status StoreMessage(pb::Message* message, std::string_view value, std::string_view path) {
  const pb::Descriptor& descriptor = *message->GetDescriptor();
  if (value.starts_with('{')) {
    std::unique_ptr<pb::Message> parsed(message->New());
    grpc::Status status = ParseJson(std::string(value), path, parsed.get());
    if (status.ok()) message->CopyFrom(*parsed);
    return status;
  }
  if (IsType(descriptor, v1::JobInput::descriptor())) {
    v1::JobInput input;
    grpc::Status status = ParseJobInput(value, &input);
    if (!status.ok()) return Invalid(path, status.error_message());
    message->CopyFrom(input);
    return grpc::Status::OK;
  }
  if (IsType(descriptor, v1::Vec3d::descriptor())) {
    v1::Vec3d point;
    grpc::Status status = ParseVec3d(value, path, &point);
    if (status.ok()) message->CopyFrom(point);
    return status;
  }
  return Invalid(path, fmt::format("is a message ({}): set one of its fields ({}) or give it as JSON {{...}}",
                                   descriptor.full_name(), FieldNameList(descriptor)));
}

// "[...]" for a list field: replaces the whole list, parsed as the JSON of
// the enclosing message's field so every element type works alike.
grpc::Status ReplaceList(pb::Message* parent, const pb::FieldDescriptor* field, std::string_view value,
                         std::string_view path) {
  std::unique_ptr<pb::Message> parsed(parent->New());
  const std::string json = fmt::format("{{\"{}\": {}}}", field->json_name(), value);
  grpc::Status status = ParseJson(json, path, parsed.get());
  if (!status.ok()) return status;
  parent->GetReflection()->ClearField(parent, field);
  parent->GetReflection()->SwapFields(parent, parsed.get(), {field});
  return grpc::Status::OK;
}

grpc::Status CheckIndex(const pb::Message& parent, const pb::FieldDescriptor* field, size_t index, std::string_view path) {
  const size_t size = static_cast<size_t>(parent.GetReflection()->FieldSize(parent, field));
  if (index > size) {
    return Invalid(path, fmt::format("index {} is beyond the end of '{}' ({} elements; {} appends)", index,
                                     field->name(), size, size));
  }
  return grpc::Status::OK;
}

// The element `index` of a message list, appended when index == size.
pb::Message* MessageElement(pb::Message* parent, const pb::FieldDescriptor* field, size_t index) {
  const pb::Reflection* reflection = parent->GetReflection();
  if (index == static_cast<size_t>(reflection->FieldSize(*parent, field))) return reflection->AddMessage(parent, field);
  return reflection->MutableRepeatedMessage(parent, field, static_cast<int>(index));
}

grpc::Status SetLeaf(pb::Message* parent, const pb::FieldDescriptor* field, std::optional<size_t> index,
                     std::string_view value, std::string_view path) {
  const bool is_message = field->cpp_type() == pb::FieldDescriptor::CPPTYPE_MESSAGE;
  const pb::Reflection* reflection = parent->GetReflection();
  if (!field->is_repeated()) {
    if (index) return Invalid(path, fmt::format("'{}' is not a list", field->name()));
    if (is_message) return StoreMessage(reflection->MutableMessage(parent, field), value, path);
    return StoreScalar({parent, field, Slot::kSingular, 0}, value, path);
  }
  if (!index) {
    if (value.starts_with('[')) return ReplaceList(parent, field, value, path);
    index = static_cast<size_t>(reflection->FieldSize(*parent, field));
  }
  if (grpc::Status status = CheckIndex(*parent, field, *index, path); !status.ok()) return status;
  if (is_message) {
    // Parse into a scratch element first, so a bad value appends nothing.
    std::unique_ptr<pb::Message> element(reflection->GetMessageFactory()->GetPrototype(field->message_type())->New());
    if (*index < static_cast<size_t>(reflection->FieldSize(*parent, field))) {
      element->CopyFrom(reflection->GetRepeatedMessage(*parent, field, static_cast<int>(*index)));
    }
    if (grpc::Status status = StoreMessage(element.get(), value, path); !status.ok()) return status;
    MessageElement(parent, field, *index)->CopyFrom(*element);
    return grpc::Status::OK;
  }
  const bool append = *index == static_cast<size_t>(reflection->FieldSize(*parent, field));
  return StoreScalar({parent, field, append ? Slot::kAppend : Slot::kElement, static_cast<int>(*index)}, value, path);
}

grpc::Status UnknownField(std::string_view path, std::string_view name, std::string_view walked,
                          const pb::Descriptor& descriptor) {
  const std::string where = walked.empty() ? descriptor.full_name()
                                           : fmt::format("{} ({})", walked, descriptor.full_name());
  return Invalid(path, fmt::format("unknown field '{}' in {}; valid fields: {}", name, where, FieldNameList(descriptor)));
}

std::string LeafTypeName(const pb::FieldDescriptor& field) {
  if (field.cpp_type() == pb::FieldDescriptor::CPPTYPE_ENUM) {
    std::string names = EnumNameList(*field.enum_type());
    for (char& c : names) {
      if (c == ',') c = '|';
    }
    names.erase(std::remove(names.begin(), names.end(), ' '), names.end());
    return fmt::format("enum {}", names);
  }
  if (field.cpp_type() == pb::FieldDescriptor::CPPTYPE_MESSAGE) {
    if (IsType(*field.message_type(), v1::JobInput::descriptor())) return "input ds_...|job_...:NAME";
    if (IsType(*field.message_type(), v1::Vec3d::descriptor())) return "point x,y,z";
    return fmt::format("JSON {}", field.message_type()->full_name());
  }
  return field.type_name();
}

bool HasShorthand(const pb::Descriptor& descriptor) {
  return IsType(descriptor, v1::JobInput::descriptor()) || IsType(descriptor, v1::Vec3d::descriptor());
}

void DescribeInto(const pb::Descriptor& descriptor, const std::string& prefix, int depth, std::string* out) {
  constexpr int kMaxDepth = 8;  // recursive message types cannot loop forever
  for (int i = 0; i < descriptor.field_count(); ++i) {
    const pb::FieldDescriptor& field = *descriptor.field(i);
    const std::string path = fmt::format("{}{}{}", prefix, field.name(), field.is_repeated() ? "[i]" : "");
    const bool nested = field.cpp_type() == pb::FieldDescriptor::CPPTYPE_MESSAGE && !HasShorthand(*field.message_type());
    if (nested && depth < kMaxDepth) {
      DescribeInto(*field.message_type(), fmt::format("{}.", path), depth + 1, out);
    } else {
      *out += fmt::format("{:<40} {}\n", path, LeafTypeName(field));
    }
  }
}

}  // namespace

std::string FieldNameList(const pb::Descriptor& descriptor) {
  std::string list;
  for (int i = 0; i < descriptor.field_count(); ++i) {
    if (i > 0) list += ", ";
    list += descriptor.field(i)->name();
  }
  return list;
}

grpc::Status ApplyFieldAssignment(std::string_view assignment, pb::Message* message) {
  const size_t equals = assignment.find('=');
  if (equals == std::string_view::npos) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                        fmt::format("--set '{}': expected FIELD=VALUE (e.g. voxel_size=0.01)", assignment));
  }
  const std::string_view path = assignment.substr(0, equals);
  const std::string_view value = assignment.substr(equals + 1);
  std::vector<PathSegment> segments;
  if (grpc::Status status = SplitPath(path, &segments); !status.ok()) return status;

  pb::Message* current = message;
  std::string walked;
  for (size_t i = 0; i < segments.size(); ++i) {
    const PathSegment& segment = segments[i];
    const pb::Descriptor& descriptor = *current->GetDescriptor();
    const pb::FieldDescriptor* field = FindField(descriptor, segment.name);
    if (!field) return UnknownField(path, segment.name, walked, descriptor);
    if (field->is_map()) return Invalid(path, fmt::format("'{}' is a map: give it in --params JSON", field->name()));
    if (i + 1 == segments.size()) return SetLeaf(current, field, segment.index, value, path);

    if (field->cpp_type() != pb::FieldDescriptor::CPPTYPE_MESSAGE) {
      return Invalid(path, fmt::format("'{}' is a {}, it has no field '{}'", field->name(), field->type_name(),
                                       segments[i + 1].name));
    }
    if (field->is_repeated()) {
      if (!segment.index) {
        return Invalid(path, fmt::format("'{}' is a list: name an element, e.g. {}[0].{}", field->name(),
                                         field->name(), segments[i + 1].name));
      }
      if (grpc::Status status = CheckIndex(*current, field, *segment.index, path); !status.ok()) return status;
      current = MessageElement(current, field, *segment.index);
    } else {
      if (segment.index) return Invalid(path, fmt::format("'{}' is not a list", field->name()));
      current = current->GetReflection()->MutableMessage(current, field);
    }
    if (!walked.empty()) walked += '.';
    walked.append(segment.name);
  }
  return Invalid(path, "empty path");
}

grpc::Status ApplyFieldAssignments(const std::vector<std::string>& assignments, pb::Message* message) {
  for (const std::string& assignment : assignments) {
    if (grpc::Status status = ApplyFieldAssignment(assignment, message); !status.ok()) return status;
  }
  return grpc::Status::OK;
}

std::string DescribeFieldPaths(const pb::Descriptor& descriptor) {
  std::string out;
  DescribeInto(descriptor, "", 0, &out);
  return out;
}

}  // namespace asbuilt::cli
