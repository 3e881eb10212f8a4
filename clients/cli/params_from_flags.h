// `--set path=value`: sets one field of a protobuf message, found through the
// message's descriptor, so every parameter of every job type (and every one
// added later) is reachable from the command line without per-field code.
//
// Path: field names separated by '.', proto names (voxel_size) or JSON names
// (voxelSize); a list element is name[i] (i == the list's size appends).
// Value, by the field's type:
//   numbers     decimal; integers are range-checked, reals must be finite
//   bool        true/false, 1/0, yes/no, on/off
//   enum        the value's name with or without the type prefix, any case
//               (normals.mode=knn, NORMALS_MODE_KNN), or its number
//   string      taken as is
//   a list      without [i]: appends one element (standards=EN 10220);
//               "[...]": the whole list as protobuf JSON
//   a message   "{...}": protobuf JSON; a JobInput also takes ds_... or
//               job_...:NAME; a Vec3d also takes "x,y,z"
#pragma once

#include <grpcpp/support/status.h>

#include <string>
#include <string_view>
#include <vector>

namespace google::protobuf {
class Descriptor;
class Message;
}  // namespace google::protobuf

namespace asbuilt::cli {

// INVALID_ARGUMENT naming the path on any error: an unknown field (listing
// the valid ones at that level), a value of the wrong type, an unknown enum
// name (listing the valid ones), an index out of range.
grpc::Status ApplyFieldAssignment(std::string_view assignment, google::protobuf::Message* message);
grpc::Status ApplyFieldAssignments(const std::vector<std::string>& assignments, google::protobuf::Message* message);

// "a, b, c": the field names of a message (for error messages and help).
std::string FieldNameList(const google::protobuf::Descriptor& descriptor);

// Every settable leaf path of a message type, one per line with its type
// ("outliers.k  int32"), for `asbuilt submit TYPE --list-params`.
std::string DescribeFieldPaths(const google::protobuf::Descriptor& descriptor);

}  // namespace asbuilt::cli
