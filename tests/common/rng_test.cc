#include "common/rng.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/error.h"

namespace brhpo {
namespace {

TEST(RngTest, SameSeedSameStream) {
  Rng a(42), b(42), c(43);
  for (int i = 0; i < 100; ++i) {
    const double x = a.Normal();
    EXPECT_EQ(x, b.Normal());
    (void)c;
  }
  EXPECT_NE(Rng(42).NextU64(), Rng(43).NextU64());
}

TEST(RngTest, KnownFirstValues) {
  // std::mt19937_64 is fully specified by the standard: its 10000th output from the default
  // seed is 9981545732273789042, so our stream is portable across standard libraries.
  Rng rng(5489u);
  uint64_t x = 0;
  for (int i = 0; i < 10000; ++i) x = rng.NextU64();
  EXPECT_EQ(x, 9981545732273789042ull);
}

TEST(RngTest, UniformAndNormalMoments) {
  Rng rng(7);
  const int n = 200000;
  double su = 0, sn = 0, sn2 = 0;
  for (int i = 0; i < n; ++i) {
    const double u = rng.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    su += u;
    const double z = rng.Normal();
    sn += z;
    sn2 += z * z;
  }
  EXPECT_NEAR(su / n, 0.5, 0.005);
  EXPECT_NEAR(sn / n, 0.0, 0.01);
  EXPECT_NEAR(sn2 / n, 1.0, 0.02);
}

TEST(RngTest, UniformIntCoversRangeEvenly) {
  Rng rng(1);
  int counts[7] = {};
  for (int i = 0; i < 70000; ++i) ++counts[rng.UniformInt(7)];
  for (int c : counts) EXPECT_NEAR(c, 10000, 500);
}

TEST(RngTest, SaveRestoreContinuesExactly) {
  Rng a(3);
  a.Normal();  // leaves a cached spare normal
  const std::string state = a.SaveState();
  Rng b(999);
  b.RestoreState(state);
  EXPECT_TRUE(a == b);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(a.Normal(), b.Normal());
  EXPECT_THROW(b.RestoreState("not a state"), Error);
}

}  // namespace
}  // namespace brhpo
