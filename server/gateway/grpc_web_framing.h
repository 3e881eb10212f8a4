// The gRPC-web wire format (github.com/grpc/grpc/blob/master/doc/PROTOCOL-WEB.md):
// a body is a sequence of frames, each a flag byte, a 4-byte big-endian
// length and that many bytes. Flag 0x00 carries a message, flag 0x80 the
// trailers as HTTP/1 header lines. The "-text" variant base64-encodes the
// whole byte stream (possibly as several concatenated padded pieces).
#pragma once

#include <grpcpp/support/status.h>

#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/error.h"

namespace asbuilt::gateway {

inline constexpr uint8_t kGrpcWebDataFrame = 0x00;
inline constexpr uint8_t kGrpcWebTrailerFrame = 0x80;
inline constexpr uint8_t kGrpcWebCompressedFlag = 0x01;

struct GrpcWebFrame {
  uint8_t flags = 0;
  std::string payload;
};

std::string EncodeGrpcWebFrame(uint8_t flags, std::string_view payload);

// kInvalidArgument naming the byte offset for a truncated frame or one
// longer than `max_frame_bytes`.
Result<std::vector<GrpcWebFrame>> ParseGrpcWebFrames(std::string_view body, size_t max_frame_bytes);

// The trailers frame's payload: "grpc-status: N\r\ngrpc-message: ...\r\n"
// then the trailing metadata (lower-case keys; "-bin" values base64).
std::string EncodeGrpcWebTrailers(const grpc::Status& status,
                                  const std::multimap<std::string, std::string>& trailing_metadata);

// grpc-message is percent-encoded: bytes outside printable ASCII and '%'
// become %XX (PROTOCOL-HTTP2.md).
std::string PercentEncodeGrpcMessage(std::string_view message);
// The inverse; malformed escapes are kept as they are (a message is for
// people, never worth failing a call over).
std::string PercentDecodeGrpcMessage(std::string_view encoded);

std::string Base64Encode(std::string_view bytes);
// Standard alphabet; '=' padding may end any 4-character group, so
// separately encoded pieces decode as one stream. kInvalidArgument naming
// the offset of the first bad character.
Result<std::string> Base64Decode(std::string_view text);

}  // namespace asbuilt::gateway
