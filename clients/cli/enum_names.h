// Enum values as a person types them: "knn" for NORMALS_MODE_KNN, "preprocess"
// for JOB_TYPE_PREPROCESS. Derived from the descriptors, so new values need
// no CLI change.
#pragma once

#include <string>
#include <string_view>

namespace google::protobuf {
class EnumDescriptor;
class EnumValueDescriptor;
}  // namespace google::protobuf

namespace asbuilt::cli {

// The value's name without the type's prefix, lower case ("knn").
std::string ShortEnumName(const google::protobuf::EnumValueDescriptor& value);
// ShortEnumName of `number`, or the number itself when it names no value.
std::string ShortEnumName(const google::protobuf::EnumDescriptor& descriptor, int number);
// Finds a value by its short or full name in any case, or by its number.
const google::protobuf::EnumValueDescriptor* FindEnumValue(const google::protobuf::EnumDescriptor& descriptor,
                                                           std::string_view text);
// "none, auto, knn, radius"; skip_zero leaves out a *_UNSPECIFIED value.
std::string EnumNameList(const google::protobuf::EnumDescriptor& descriptor, bool skip_unspecified = false);

}  // namespace asbuilt::cli
