// What commands print: protobuf JSON for --json (one document on stdout),
// short human-readable tables and summaries otherwise, and errors on stderr
// as "asbuilt: <gRPC code>: <message>".
#pragma once

#include <grpcpp/support/status.h>

#include <string>

#include "asbuilt/v1/datasets.pb.h"
#include "asbuilt/v1/jobs.pb.h"
#include "clients/cli/exit_codes.h"

namespace google::protobuf {
class Message;
}

namespace asbuilt::cli {

// Protobuf's JSON mapping (lowerCamelCase names, enums by name), indented,
// with fields at their default value printed too (stable keys for scripts).
std::string MessageToJson(const google::protobuf::Message& message);
// MessageToJson + newline on stdout.
void PrintJson(const google::protobuf::Message& message);
// A JSON text on stdout (for documents that are not one message).
void PrintJsonText(const std::string& json);

// "2024-05-01 12:00:03Z" (UTC), "-" for an unset time.
std::string FormatTimestamp(const google::protobuf::Timestamp& time);

std::string DatasetTableHeader();
std::string DatasetTableRow(const v1::Dataset& dataset);
std::string DatasetDetails(const v1::Dataset& dataset);
std::string JobTableHeader();
std::string JobTableRow(const v1::Job& job);
std::string JobDetails(const v1::Job& job);
// "invalid_data: scan.ply: byte 12: ... (stage read)".
std::string FormatJobError(const v1::ErrorInfo& error);

// Prints "asbuilt: <CODE>: <message>" on stderr and returns the exit status for it.
int ReportFailure(const grpc::Status& status);

}  // namespace asbuilt::cli
