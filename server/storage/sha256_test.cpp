#include "server/storage/sha256.h"

#include <gtest/gtest.h>

#include <string>

#include "tests/support/test_support.h"

namespace asbuilt::storage {
namespace {

// FIPS 180-2 / NIST test vectors.
TEST(Sha256, KnownVectors) {
  EXPECT_EQ(Sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(Sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

TEST(Sha256, IncrementalEqualsOneShotAndResetsAfterFinish) {
  const std::string million_a(1000000, 'a');
  Sha256 hasher;
  for (size_t i = 0; i < million_a.size(); i += 4093) {
    hasher.Update(std::string_view(million_a).substr(i, 4093));
  }
  EXPECT_EQ(hasher.FinishHex(), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  hasher.Update("abc");  // a finished hasher starts over
  EXPECT_EQ(hasher.FinishHex(), Sha256Hex("abc"));
}

TEST(Sha256, FileHashStreamsLargeFiles) {
  testing::TempDir dir;
  std::string bytes;
  for (int i = 0; i < 3 * 1024 * 1024 + 17; ++i) bytes.push_back(static_cast<char>(i * 31 + 7));
  testing::WriteFile(dir.File("big.bin"), bytes);
  auto digest = Sha256File(dir.File("big.bin"));
  ASSERT_TRUE(digest.ok()) << digest.error().ToString();
  EXPECT_EQ(digest->sha256, Sha256Hex(bytes));
  EXPECT_EQ(digest->size, bytes.size());

  testing::WriteFile(dir.File("empty.bin"), "");
  auto empty = Sha256File(dir.File("empty.bin"));
  ASSERT_TRUE(empty.ok());
  EXPECT_EQ(empty->size, 0u);
  EXPECT_EQ(empty->sha256, Sha256Hex(""));
}

TEST(Sha256, MissingFileIsNotFoundNamingIt) {
  testing::TempDir dir;
  auto digest = Sha256File(dir.File("absent.bin"));
  ASSERT_FALSE(digest.ok());
  EXPECT_EQ(digest.error().code, ErrorCode::kNotFound);
  EXPECT_NE(digest.error().message.find("absent.bin"), std::string::npos);
  auto directory = Sha256File(dir.path());
  ASSERT_FALSE(directory.ok());
  EXPECT_EQ(directory.error().code, ErrorCode::kIoError);
}

TEST(Sha256, HexFormCheck) {
  EXPECT_TRUE(IsSha256Hex(Sha256Hex("x")));
  EXPECT_FALSE(IsSha256Hex(""));
  EXPECT_FALSE(IsSha256Hex(std::string(63, 'a')));
  EXPECT_FALSE(IsSha256Hex(std::string(65, 'a')));
  EXPECT_FALSE(IsSha256Hex(std::string(64, 'A')));  // only lowercase
  EXPECT_FALSE(IsSha256Hex("../" + std::string(61, 'a')));
}

}  // namespace
}  // namespace asbuilt::storage
