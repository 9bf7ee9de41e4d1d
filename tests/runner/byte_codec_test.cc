// The byte layout of the runner's messages (runner/byte_codec.h).
#include "runner/byte_codec.h"

#include <gtest/gtest.h>

namespace demcal::runner {
namespace {

TEST(ByteCodec, ValuesStringsAndDoublesReadBackInTheOrderWritten) {
  ByteWriter w;
  w.put<std::int64_t>(-42);
  w.put_string("cutting");
  w.put_doubles({1.5, -2.25});
  w.put<std::uint8_t>(7);
  w.append("tail");
  const std::string bytes = w.take();
  EXPECT_EQ(bytes.size(), 8u + (8 + 7) + (8 + 16) + 1 + 4) << "lengths are uint64, values native-sized";

  ByteReader r(bytes);
  std::int64_t i = 0;
  std::string s;
  std::vector<double> v;
  std::uint8_t b = 0;
  ASSERT_TRUE(r.get(i) && r.get_string(s) && r.get_doubles(v) && r.get(b));
  EXPECT_EQ(i, -42);
  EXPECT_EQ(s, "cutting");
  EXPECT_EQ(v, (std::vector<double>{1.5, -2.25}));
  EXPECT_EQ(b, 7);
  EXPECT_EQ(r.rest(), "tail");
  EXPECT_FALSE(r.empty());
}

TEST(ByteCodec, AShortOrCorruptMessageIsRefusedNotReadPast) {
  ByteWriter w;
  w.put<std::uint64_t>(1000);  // a string length the message does not hold
  w.append("abc");
  const std::string bytes = w.take();
  ByteReader r(bytes);
  std::string s;
  EXPECT_FALSE(r.get_string(s));
  ByteReader counts(bytes);
  std::uint64_t n = 0;
  ASSERT_TRUE(counts.get(n));
  EXPECT_FALSE(counts.plausible_count(n, 1)) << "1000 elements of a byte each in 3 bytes";
  EXPECT_TRUE(counts.plausible_count(3, 1));
  double d = 0;
  ByteReader short_read(std::string_view("1234"));
  EXPECT_FALSE(short_read.get(d));
}

}  // namespace
}  // namespace demcal::runner
