#include "core/bim/ifc_guid.h"

#include <gtest/gtest.h>

#include <set>

namespace asbuilt::bim {
namespace {

TEST(IfcGuid, EncodesTheExtremesOfTheRange) {
  Guid128 zero{};
  EXPECT_EQ(EncodeIfcGuid(zero), "0000000000000000000000");
  Guid128 ones;
  ones.fill(0xff);
  EXPECT_EQ(EncodeIfcGuid(ones), "3$$$$$$$$$$$$$$$$$$$$$");
  Guid128 last_bit{};
  last_bit[15] = 1;
  EXPECT_EQ(EncodeIfcGuid(last_bit), "0000000000000000000001");
  Guid128 first_bit{};
  first_bit[0] = 0x80;  // the top bit lands in the 2-bit first character
  EXPECT_EQ(EncodeIfcGuid(first_bit), "2000000000000000000000");
}

// A known pair: UUID 3f2504e0-4f89-11d3-9a0c-0305e82c3301 (RFC 4122's
// example), IFC-compressed as IfcOpenShell's ifcopenshell.guid.compress does.
TEST(IfcGuid, MatchesIfcOpenShellCompression) {
  const Guid128 uuid = {0x3f, 0x25, 0x04, 0xe0, 0x4f, 0x89, 0x11, 0xd3,
                        0x9a, 0x0c, 0x03, 0x05, 0xe8, 0x2c, 0x33, 0x01};
  EXPECT_EQ(EncodeIfcGuid(uuid), "0$9GJWJuaHqveC0mNeB3C1");
}

TEST(IfcGuid, DecodeInvertsEncode) {
  for (int seed = 0; seed < 200; ++seed) {
    const std::string guid = DeterministicIfcGuid("key-" + std::to_string(seed));
    auto bytes = DecodeIfcGuid(guid);
    ASSERT_TRUE(bytes.has_value()) << guid;
    EXPECT_EQ(EncodeIfcGuid(*bytes), guid);
  }
}

TEST(IfcGuid, DecodeRefusesMalformedText) {
  EXPECT_FALSE(DecodeIfcGuid("").has_value());
  EXPECT_FALSE(DecodeIfcGuid("000000000000000000000").has_value());    // 21 chars
  EXPECT_FALSE(DecodeIfcGuid("00000000000000000000000").has_value());  // 23 chars
  EXPECT_FALSE(DecodeIfcGuid("4000000000000000000000").has_value());   // first > 3
  EXPECT_FALSE(DecodeIfcGuid("000000000000000000000-").has_value());   // not in alphabet
}

TEST(IfcGuid, DeterministicDistinctAndUuidShaped) {
  EXPECT_EQ(DeterministicIfcGuid("job/pipe/P7"), DeterministicIfcGuid("job/pipe/P7"));
  std::set<std::string> seen;
  for (int i = 0; i < 20000; ++i) {
    const std::string guid = DeterministicIfcGuid("dataset-1/pipe/P" + std::to_string(i));
    ASSERT_EQ(guid.size(), 22u);
    ASSERT_TRUE(seen.insert(guid).second) << "collision at " << i;
    const Guid128 bytes = *DecodeIfcGuid(guid);
    EXPECT_EQ(bytes[6] >> 4, 8);        // version 8
    EXPECT_EQ(bytes[8] >> 6, 2);        // RFC 4122 variant
  }
  EXPECT_NE(DeterministicIfcGuid("a/pipe/P1"), DeterministicIfcGuid("b/pipe/P1"));
}

}  // namespace
}  // namespace asbuilt::bim
