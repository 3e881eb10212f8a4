#include "server/gateway/json_transcoding.h"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/message.h>
#include <google/protobuf/util/json_util.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <type_traits>

namespace asbuilt::gateway {
namespace {

using google::protobuf::FieldDescriptor;
using google::protobuf::Message;
using google::protobuf::Reflection;

grpc::Status Invalid(std::string message) {
  return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, std::move(message));
}

// The message that holds the last field of `field_path`, creating the
// singular sub-messages on the way, and that field.
grpc::Status ResolveField(Message* message, std::string_view field_path, Message** owner,
                          const FieldDescriptor** field) {
  Message* current = message;
  while (true) {
    const size_t dot = field_path.find('.');
    const std::string name(field_path.substr(0, dot));
    const FieldDescriptor* found = current->GetDescriptor()->FindFieldByName(name);
    if (found == nullptr || found->is_repeated()) {
      return grpc::Status(grpc::StatusCode::INTERNAL,
                          "gateway: no singular field '" + std::string(field_path) + "' in " +
                              current->GetDescriptor()->full_name());
    }
    if (dot == std::string_view::npos) {
      *owner = current;
      *field = found;
      return grpc::Status::OK;
    }
    if (found->cpp_type() != FieldDescriptor::CPPTYPE_MESSAGE) {
      return grpc::Status(grpc::StatusCode::INTERNAL, "gateway: '" + name + "' is not a message field");
    }
    current = current->GetReflection()->MutableMessage(current, found);
    field_path = field_path.substr(dot + 1);
  }
}

template <typename Int>
bool ParseInteger(std::string_view text, Int* value) {
  if (text.empty()) return false;
  if constexpr (std::is_unsigned_v<Int>) {
    if (text.front() == '-') return false;  // from_chars would reject it too; be explicit
  }
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), *value);
  return error == std::errc() && end == text.data() + text.size();
}

bool ParseDouble(std::string_view text, double* value) {
  if (text.empty() || text.size() > 64) return false;
  const std::string copy(text);  // strtod needs a terminated string
  char* end = nullptr;
  errno = 0;
  *value = std::strtod(copy.c_str(), &end);
  return end == copy.c_str() + copy.size() && errno == 0 && std::isfinite(*value);
}

grpc::Status SetEnum(Message* owner, const FieldDescriptor* field, std::string_view text, std::string_view what) {
  const google::protobuf::EnumDescriptor* type = field->enum_type();
  const google::protobuf::EnumValueDescriptor* value = type->FindValueByName(std::string(text));
  int32_t number = 0;
  if (value == nullptr && ParseInteger(text, &number)) value = type->FindValueByNumber(number);
  if (value == nullptr) {
    return Invalid(std::string(what) + ": '" + std::string(text) + "' is not a value of " + type->full_name());
  }
  owner->GetReflection()->SetEnum(owner, field, value);
  return grpc::Status::OK;
}

template <typename Int>
grpc::Status SetInteger(Message* owner, const FieldDescriptor* field, std::string_view text,
                        std::string_view what, void (Reflection::*setter)(Message*, const FieldDescriptor*, Int) const) {
  Int value{};
  if (!ParseInteger(text, &value)) {
    return Invalid(std::string(what) + ": '" + std::string(text) + "' is not a" +
                   (std::is_unsigned_v<Int> ? "n unsigned" : "n") + " integer in range for " +
                   std::string(field->type_name()));
  }
  (owner->GetReflection()->*setter)(owner, field, value);
  return grpc::Status::OK;
}

grpc::Status ParseJsonBody(const std::string& body, Message* request) {
  if (body.find_first_not_of(" \t\r\n") == std::string::npos) return grpc::Status::OK;  // "{}"
  google::protobuf::util::JsonParseOptions options;
  options.ignore_unknown_fields = false;  // a misspelt field is an error, not silently dropped
  const auto status = google::protobuf::util::JsonStringToMessage(body, request, options);
  if (!status.ok()) {
    return Invalid("malformed JSON body for " + request->GetDescriptor()->full_name() + ": " +
                   std::string(status.message()));
  }
  return grpc::Status::OK;
}

// The query parameter of `route` that `name` denotes: its lowerCamelCase
// name, or the proto name of the field it sets.
const QueryParameter* FindQueryParameter(const RestRoute& route, const std::string& name) {
  for (const QueryParameter& parameter : route.query) {
    if (parameter.name == name) return &parameter;
    const size_t dot = parameter.field_path.rfind('.');
    const std::string leaf = dot == std::string::npos ? parameter.field_path : parameter.field_path.substr(dot + 1);
    if (leaf == name) return &parameter;
  }
  return nullptr;
}

grpc::Status ApplyQuery(const RestRoute& route, const QueryParams& query, Message* request) {
  for (auto it = query.begin(); it != query.end(); it = query.upper_bound(it->first)) {
    const std::string& name = it->first;
    const QueryParameter* parameter = FindQueryParameter(route, name);
    if (parameter == nullptr) {
      std::string known;
      for (const QueryParameter& p : route.query) known += (known.empty() ? "" : ", ") + p.name;
      return Invalid("unknown query parameter '" + name + "' for " + route.Label() +
                     (known.empty() ? " (it takes none)" : " (it takes " + known + ")"));
    }
    if (query.count(name) > 1) return Invalid("query parameter '" + name + "' given more than once");
    grpc::Status status =
        SetFieldFromText(request, parameter->field_path, it->second, "query parameter '" + name + "'");
    if (!status.ok()) return status;
  }
  return grpc::Status::OK;
}

}  // namespace

grpc::Status SetFieldFromText(Message* message, std::string_view field_path, std::string_view text,
                              std::string_view what) {
  Message* owner = nullptr;
  const FieldDescriptor* field = nullptr;
  grpc::Status resolved = ResolveField(message, field_path, &owner, &field);
  if (!resolved.ok()) return resolved;
  const Reflection* reflection = owner->GetReflection();
  switch (field->cpp_type()) {
    case FieldDescriptor::CPPTYPE_STRING:
      reflection->SetString(owner, field, std::string(text));
      return grpc::Status::OK;
    case FieldDescriptor::CPPTYPE_INT32:
      return SetInteger<int32_t>(owner, field, text, what, &Reflection::SetInt32);
    case FieldDescriptor::CPPTYPE_INT64:
      return SetInteger<int64_t>(owner, field, text, what, &Reflection::SetInt64);
    case FieldDescriptor::CPPTYPE_UINT32:
      return SetInteger<uint32_t>(owner, field, text, what, &Reflection::SetUInt32);
    case FieldDescriptor::CPPTYPE_UINT64:
      return SetInteger<uint64_t>(owner, field, text, what, &Reflection::SetUInt64);
    case FieldDescriptor::CPPTYPE_BOOL:
      if (text == "true" || text == "false") {
        reflection->SetBool(owner, field, text == "true");
        return grpc::Status::OK;
      }
      return Invalid(std::string(what) + ": '" + std::string(text) + "' is not true or false");
    case FieldDescriptor::CPPTYPE_DOUBLE:
    case FieldDescriptor::CPPTYPE_FLOAT: {
      double value = 0;
      if (!ParseDouble(text, &value)) {
        return Invalid(std::string(what) + ": '" + std::string(text) + "' is not a finite number");
      }
      if (field->cpp_type() == FieldDescriptor::CPPTYPE_DOUBLE) {
        reflection->SetDouble(owner, field, value);
      } else {
        reflection->SetFloat(owner, field, static_cast<float>(value));
      }
      return grpc::Status::OK;
    }
    case FieldDescriptor::CPPTYPE_ENUM:
      return SetEnum(owner, field, text, what);
    case FieldDescriptor::CPPTYPE_MESSAGE:
      break;
  }
  return grpc::Status(grpc::StatusCode::INTERNAL,
                      "gateway: field '" + std::string(field_path) + "' cannot be set from text");
}

grpc::Status SetBytesField(Message* message, std::string_view field_path, std::string bytes) {
  Message* owner = nullptr;
  const FieldDescriptor* field = nullptr;
  grpc::Status resolved = ResolveField(message, field_path, &owner, &field);
  if (!resolved.ok()) return resolved;
  if (field->cpp_type() != FieldDescriptor::CPPTYPE_STRING) {
    return grpc::Status(grpc::StatusCode::INTERNAL, "gateway: '" + std::string(field_path) + "' is not bytes");
  }
  owner->GetReflection()->SetString(owner, field, std::move(bytes));
  return grpc::Status::OK;
}

grpc::Status BuildRestRequest(const RestRoute& route, const PathBindings& bindings, const QueryParams& query,
                              const std::string& body, Message* request) {
  if (route.body == RequestBody::kJson) {
    grpc::Status parsed = ParseJsonBody(body, request);
    if (!parsed.ok()) return parsed;
  } else if (route.body == RequestBody::kRawBytes) {
    grpc::Status set = SetBytesField(request, route.raw_body_field, body);
    if (!set.ok()) return set;
  }
  grpc::Status applied = ApplyQuery(route, query, request);
  if (!applied.ok()) return applied;
  for (const auto& [field_path, value] : bindings) {
    grpc::Status set = SetFieldFromText(request, field_path, value, "path segment {" + field_path + "}");
    if (!set.ok()) return set;
  }
  return grpc::Status::OK;
}

std::string MessageToJson(const Message& message) {
  google::protobuf::util::JsonPrintOptions options;
  options.always_print_primitive_fields = true;
  options.preserve_proto_field_names = false;
  std::string json;
  // Printing a valid message cannot fail (it only fails for Any with an
  // unknown type, which the API does not use).
  (void)google::protobuf::util::MessageToJsonString(message, &json, options);
  return json;
}

}  // namespace asbuilt::gateway
