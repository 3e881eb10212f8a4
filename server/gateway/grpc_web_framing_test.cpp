#include "server/gateway/grpc_web_framing.h"

#include <gtest/gtest.h>

namespace asbuilt::gateway {
namespace {

TEST(GrpcWebFraming, FrameHeaderIsFlagThenBigEndianLength) {
  const std::string payload(300, 'x');
  const std::string frame = EncodeGrpcWebFrame(kGrpcWebDataFrame, payload);
  ASSERT_EQ(frame.size(), 305u);
  EXPECT_EQ(frame.substr(0, 5), std::string("\x00\x00\x00\x01\x2c", 5));  // 300 = 0x012c
  const std::string trailers = EncodeGrpcWebFrame(kGrpcWebTrailerFrame, "");
  EXPECT_EQ(trailers, std::string("\x80\x00\x00\x00\x00", 5));
}

TEST(GrpcWebFraming, ParsesConsecutiveFramesIncludingEmptyOnes) {
  const std::string body = EncodeGrpcWebFrame(0x00, "") + EncodeGrpcWebFrame(0x00, std::string("a\0b", 3)) +
                           EncodeGrpcWebFrame(0x80, "grpc-status: 0\r\n");
  Result<std::vector<GrpcWebFrame>> frames = ParseGrpcWebFrames(body, 1 << 20);
  ASSERT_TRUE(frames.ok()) << frames.error().message;
  ASSERT_EQ(frames->size(), 3u);
  EXPECT_EQ((*frames)[0].payload, "");
  EXPECT_EQ((*frames)[1].payload, std::string("a\0b", 3));
  EXPECT_EQ((*frames)[2].flags, 0x80);
  EXPECT_TRUE(ParseGrpcWebFrames("", 10)->empty());
}

TEST(GrpcWebFraming, TruncatedAndOversizedFramesNameTheByteOffset) {
  const std::string good = EncodeGrpcWebFrame(0x00, "abc");  // 8 bytes
  Result<std::vector<GrpcWebFrame>> short_header = ParseGrpcWebFrames(good + std::string("\x00\x00", 2), 100);
  ASSERT_FALSE(short_header.ok());
  EXPECT_EQ(short_header.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(short_header.error().message.find("byte 8: truncated frame header (2 of 5 bytes)"), std::string::npos)
      << short_header.error().message;

  Result<std::vector<GrpcWebFrame>> short_payload = ParseGrpcWebFrames(good.substr(0, 6), 100);
  ASSERT_FALSE(short_payload.ok());
  EXPECT_NE(short_payload.error().message.find("byte 0: frame declares 3 bytes but 1 follow"), std::string::npos)
      << short_payload.error().message;

  // A length field of 4 GiB - 1 must not make the parser reserve anything.
  Result<std::vector<GrpcWebFrame>> huge = ParseGrpcWebFrames(std::string("\x00\xff\xff\xff\xff", 5), 1 << 20);
  ASSERT_FALSE(huge.ok());
  EXPECT_NE(huge.error().message.find("frame of 4294967295 bytes exceeds the limit of 1048576"), std::string::npos)
      << huge.error().message;
}

TEST(GrpcWebFraming, TrailersCarryStatusPercentEncodedMessageAndMetadata) {
  const grpc::Status status(grpc::StatusCode::NOT_FOUND, "no job 'j1' — 100%\r\nx");
  const std::string trailers = EncodeGrpcWebTrailers(status, {{"asbuilt-trace", "t1"}, {"blob-bin", "\x01\x02"}});
  EXPECT_EQ(trailers,
            "grpc-status: 5\r\n"
            "grpc-message: no job 'j1' %E2%80%94 100%25%0D%0Ax\r\n"
            "asbuilt-trace: t1\r\n"
            "blob-bin: AQI=\r\n");
  EXPECT_EQ(PercentDecodeGrpcMessage("no job 'j1' %E2%80%94 100%25%0D%0Ax"), status.error_message());
  EXPECT_EQ(PercentDecodeGrpcMessage("bad %zz and %4"), "bad %zz and %4");
}

TEST(GrpcWebFraming, Base64MatchesRfc4648Vectors) {
  const std::vector<std::pair<std::string, std::string>> vectors = {
      {"", ""}, {"f", "Zg=="}, {"fo", "Zm8="}, {"foo", "Zm9v"}, {"foob", "Zm9vYg=="}, {"fooba", "Zm9vYmE="},
      {"foobar", "Zm9vYmFy"}};
  for (const auto& [plain, encoded] : vectors) {
    EXPECT_EQ(Base64Encode(plain), encoded);
    Result<std::string> decoded = Base64Decode(encoded);
    ASSERT_TRUE(decoded.ok()) << encoded;
    EXPECT_EQ(*decoded, plain);
  }
  std::string all_bytes;
  for (int i = 0; i < 256; ++i) all_bytes.push_back(static_cast<char>(i));
  EXPECT_EQ(*Base64Decode(Base64Encode(all_bytes)), all_bytes);
}

TEST(GrpcWebFraming, Base64DecodesConcatenatedPaddedPieces) {
  // grpc-web-text streams are base64 per write: padding may end any group.
  Result<std::string> decoded = Base64Decode("Zg==Zm8=Zm9v");
  ASSERT_TRUE(decoded.ok()) << decoded.error().message;
  EXPECT_EQ(*decoded, "ffofoo");
}

TEST(GrpcWebFraming, Base64RejectsBadInputNamingTheOffset) {
  for (const auto& [text, expected] : std::vector<std::pair<std::string, std::string>>{
           {"Zm9", "length 3 is not a multiple of 4"},
           {"Zm9v!A==", "byte 4: unexpected character"},
           {"Z===", "byte 1: unexpected character"},
           {"Zg=A", "byte 3: unexpected character"},
           {"Zm 9", "byte 2: unexpected character"}}) {
    Result<std::string> decoded = Base64Decode(text);
    ASSERT_FALSE(decoded.ok()) << text;
    EXPECT_NE(decoded.error().message.find(expected), std::string::npos) << decoded.error().message;
  }
}

}  // namespace
}  // namespace asbuilt::gateway
