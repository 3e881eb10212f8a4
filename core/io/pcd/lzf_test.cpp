#include "core/io/pcd/lzf.h"

#include <gtest/gtest.h>

#include <random>

namespace asbuilt::io {
namespace {

std::vector<uint8_t> RoundTrip(const std::vector<uint8_t>& in) {
  const std::vector<uint8_t> packed = LzfCompress(in);
  std::vector<uint8_t> out(in.size());
  const LzfDecodeResult r = LzfDecompress(packed, out);
  EXPECT_TRUE(r.ok) << r.reason;
  return out;
}

TEST(Lzf, RoundTripsRandomRepetitiveAndTinyInputs) {
  std::mt19937 rng(7);
  std::vector<uint8_t> random(100000);
  for (auto& b : random) b = static_cast<uint8_t>(rng());
  EXPECT_EQ(RoundTrip(random), random);
  // Incompressible data grows by at most one control byte per 32 literals.
  EXPECT_LE(LzfCompress(random).size(), random.size() + random.size() / 32 + 1);

  // A random 100-byte block repeated: every repeat is one chain of long references.
  std::vector<uint8_t> repetitive(200000);
  for (size_t i = 0; i < repetitive.size(); ++i) repetitive[i] = random[i % 100];
  EXPECT_EQ(RoundTrip(repetitive), repetitive);
  EXPECT_LT(LzfCompress(repetitive).size(), repetitive.size() / 20);

  const std::vector<uint8_t> zeros(50000, 0);
  EXPECT_EQ(RoundTrip(zeros), zeros);
  // A run of zeros uses maximal (264-byte) references: close to the 88x bound.
  EXPECT_GT(zeros.size() / LzfCompress(zeros).size(), 60u);

  for (size_t n : {0, 1, 2, 3, 4, 33, 264, 265, 8193}) {
    std::vector<uint8_t> v(n);
    for (size_t i = 0; i < n; ++i) v[i] = static_cast<uint8_t>(i % 3);
    EXPECT_EQ(RoundTrip(v), v) << n;
  }
}

TEST(Lzf, DecodesHandMadeStream) {
  // literal "ab", then a reference 2 back of length 7 (ctrl (5<<5)|0, offset 1).
  const std::vector<uint8_t> stream = {1, 'a', 'b', (5 << 5), 1};
  std::vector<uint8_t> out(9);
  const LzfDecodeResult r = LzfDecompress(stream, out);
  ASSERT_TRUE(r.ok) << r.reason;
  EXPECT_EQ(std::string(out.begin(), out.end()), "ababababa");
  // Long form: length 7 + 255 + 2 = 264 copies of 'z'.
  const std::vector<uint8_t> long_ref = {0, 'z', (7 << 5), 255, 0};
  std::vector<uint8_t> out2(265);
  ASSERT_TRUE(LzfDecompress(long_ref, out2).ok);
  EXPECT_EQ(out2, std::vector<uint8_t>(265, 'z'));
}

TEST(Lzf, RejectsCorruptStreams) {
  std::vector<uint8_t> out(16);
  auto fails = [&](std::vector<uint8_t> stream, const std::string& why) {
    const LzfDecodeResult r = LzfDecompress(stream, out);
    EXPECT_FALSE(r.ok) << why;
    EXPECT_FALSE(r.reason.empty());
  };
  fails({5, 'a', 'b'}, "literal past input end");
  fails({31, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0},
        "literal past output end");
  fails({(1 << 5), 0}, "reference before the start");
  fails({0, 'a', (7 << 5)}, "reference cut off");
  fails({0, 'a', (7 << 5), 20, 0}, "reference past the output end");
  fails({0, 'a'}, "too short output");
}

}  // namespace
}  // namespace asbuilt::io
