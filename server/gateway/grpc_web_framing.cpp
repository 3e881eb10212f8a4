#include "server/gateway/grpc_web_framing.h"

#include <array>

namespace asbuilt::gateway {
namespace {

constexpr std::string_view kBase64Alphabet =
    "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

constexpr std::array<int8_t, 256> MakeBase64Table() {
  std::array<int8_t, 256> table{};
  for (auto& entry : table) entry = -1;
  for (size_t i = 0; i < kBase64Alphabet.size(); ++i) {
    table[static_cast<unsigned char>(kBase64Alphabet[i])] = static_cast<int8_t>(i);
  }
  return table;
}
constexpr std::array<int8_t, 256> kBase64Table = MakeBase64Table();

constexpr size_t kFrameHeaderBytes = 5;

int HexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

}  // namespace

std::string EncodeGrpcWebFrame(uint8_t flags, std::string_view payload) {
  std::string frame;
  frame.reserve(kFrameHeaderBytes + payload.size());
  const auto length = static_cast<uint32_t>(payload.size());
  frame.push_back(static_cast<char>(flags));
  frame.push_back(static_cast<char>((length >> 24) & 0xff));
  frame.push_back(static_cast<char>((length >> 16) & 0xff));
  frame.push_back(static_cast<char>((length >> 8) & 0xff));
  frame.push_back(static_cast<char>(length & 0xff));
  frame.append(payload);
  return frame;
}

Result<std::vector<GrpcWebFrame>> ParseGrpcWebFrames(std::string_view body, size_t max_frame_bytes) {
  std::vector<GrpcWebFrame> frames;
  size_t offset = 0;
  while (offset < body.size()) {
    if (body.size() - offset < kFrameHeaderBytes) {
      return MakeError(ErrorCode::kInvalidArgument,
                       "grpc-web body: byte " + std::to_string(offset) + ": truncated frame header (" +
                           std::to_string(body.size() - offset) + " of 5 bytes)");
    }
    const auto byte = [&](size_t i) { return static_cast<uint32_t>(static_cast<unsigned char>(body[offset + i])); };
    const uint32_t length = (byte(1) << 24) | (byte(2) << 16) | (byte(3) << 8) | byte(4);
    if (length > max_frame_bytes) {
      return MakeError(ErrorCode::kInvalidArgument, "grpc-web body: byte " + std::to_string(offset) +
                                                        ": frame of " + std::to_string(length) +
                                                        " bytes exceeds the limit of " +
                                                        std::to_string(max_frame_bytes));
    }
    if (body.size() - offset - kFrameHeaderBytes < length) {
      return MakeError(ErrorCode::kInvalidArgument,
                       "grpc-web body: byte " + std::to_string(offset) + ": frame declares " +
                           std::to_string(length) + " bytes but " +
                           std::to_string(body.size() - offset - kFrameHeaderBytes) + " follow");
    }
    frames.push_back({static_cast<uint8_t>(byte(0)), std::string(body.substr(offset + kFrameHeaderBytes, length))});
    offset += kFrameHeaderBytes + length;
  }
  return frames;
}

std::string PercentEncodeGrpcMessage(std::string_view message) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  std::string encoded;
  encoded.reserve(message.size());
  for (char c : message) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte >= 0x20 && byte <= 0x7e && byte != '%') {
      encoded.push_back(c);
    } else {
      encoded.push_back('%');
      encoded.push_back(kHex[byte >> 4]);
      encoded.push_back(kHex[byte & 0x0f]);
    }
  }
  return encoded;
}

std::string PercentDecodeGrpcMessage(std::string_view encoded) {
  std::string decoded;
  decoded.reserve(encoded.size());
  for (size_t i = 0; i < encoded.size(); ++i) {
    if (encoded[i] == '%' && i + 2 < encoded.size()) {
      const int high = HexValue(encoded[i + 1]);
      const int low = HexValue(encoded[i + 2]);
      if (high >= 0 && low >= 0) {
        decoded.push_back(static_cast<char>(high * 16 + low));
        i += 2;
        continue;
      }
    }
    decoded.push_back(encoded[i]);
  }
  return decoded;
}

std::string EncodeGrpcWebTrailers(const grpc::Status& status,
                                  const std::multimap<std::string, std::string>& trailing_metadata) {
  std::string trailers = "grpc-status: " + std::to_string(static_cast<int>(status.error_code())) + "\r\n";
  trailers += "grpc-message: " + PercentEncodeGrpcMessage(status.error_message()) + "\r\n";
  for (const auto& [key, value] : trailing_metadata) {
    const bool binary = key.size() > 4 && key.ends_with("-bin");
    trailers += key + ": " + (binary ? Base64Encode(value) : value) + "\r\n";
  }
  return trailers;
}

std::string Base64Encode(std::string_view bytes) {
  std::string text;
  text.reserve((bytes.size() + 2) / 3 * 4);
  size_t i = 0;
  const auto at = [&](size_t k) { return static_cast<uint32_t>(static_cast<unsigned char>(bytes[k])); };
  for (; i + 3 <= bytes.size(); i += 3) {
    const uint32_t group = (at(i) << 16) | (at(i + 1) << 8) | at(i + 2);
    for (int shift = 18; shift >= 0; shift -= 6) text.push_back(kBase64Alphabet[(group >> shift) & 0x3f]);
  }
  const size_t left = bytes.size() - i;
  if (left > 0) {
    const uint32_t group = (at(i) << 16) | (left == 2 ? at(i + 1) << 8 : 0);
    text.push_back(kBase64Alphabet[(group >> 18) & 0x3f]);
    text.push_back(kBase64Alphabet[(group >> 12) & 0x3f]);
    text.push_back(left == 2 ? kBase64Alphabet[(group >> 6) & 0x3f] : '=');
    text.push_back('=');
  }
  return text;
}

Result<std::string> Base64Decode(std::string_view text) {
  std::string bytes;
  bytes.reserve(text.size() / 4 * 3);
  if (text.size() % 4 != 0) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "base64: length " + std::to_string(text.size()) + " is not a multiple of 4");
  }
  for (size_t group = 0; group < text.size(); group += 4) {
    uint32_t bits = 0;
    int padding = 0;
    for (size_t k = 0; k < 4; ++k) {
      const char c = text[group + k];
      if (c == '=' && k >= 2) {
        ++padding;
        bits <<= 6;
        continue;
      }
      const int8_t value = kBase64Table[static_cast<unsigned char>(c)];
      if (value < 0 || padding > 0) {
        return MakeError(ErrorCode::kInvalidArgument,
                         "base64: byte " + std::to_string(group + k) + ": unexpected character");
      }
      bits = (bits << 6) | static_cast<uint32_t>(value);
    }
    bytes.push_back(static_cast<char>((bits >> 16) & 0xff));
    if (padding < 2) bytes.push_back(static_cast<char>((bits >> 8) & 0xff));
    if (padding < 1) bytes.push_back(static_cast<char>(bits & 0xff));
  }
  return bytes;
}

}  // namespace asbuilt::gateway
