// Tests of random/rng.cpp: deterministic named streams (xoshiro256** seeded by SplitMix64).
//
// Statistical checks draw 100k numbers from fixed seeds, so they are deterministic; each
// tolerance is 4 standard errors of the statistic, so a correct generator passes for all but
// ~1 in 16 000 seeds while a wrong distribution (wrong scale, shape or range) fails clearly.

#include "random/rng.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace sylva::random {
namespace {

constexpr int kDraws = 100000;

std::vector<std::uint64_t> Draws(Rng rng, int n) {
  std::vector<std::uint64_t> out(n);
  for (auto& v : out) {
    v = rng.NextU64();
  }
  return out;
}

// Number of positions at which two sequences agree (random 64-bit values agree with
// probability 2^-64, so any agreement means the streams are related).
int Agreements(const std::vector<std::uint64_t>& a, const std::vector<std::uint64_t>& b) {
  int n = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    n += a[i] == b[i];
  }
  return n;
}

TEST(HashNameTest, MatchesFnv1a64ReferenceVectors) {
  // Published FNV-1a 64-bit test vectors (offset basis, "a", "foobar").
  EXPECT_EQ(HashName(""), 0xCBF29CE484222325ull);
  EXPECT_EQ(HashName("a"), 0xAF63DC4C8601EC8Cull);
  EXPECT_EQ(HashName("foobar"), 0x85944171F73967E8ull);
}

TEST(RngTest, FirstDrawsMatchIndependentReference) {
  // Values from an independent Python transcription of SplitMix64 seeding + xoshiro256**:
  // pins the streams across compilers and standard libraries (the point of a home-made RNG).
  Rng rng(42, "scenes.forest");
  EXPECT_EQ(rng.NextU64(), 0xF463B9B727F2FE80ull);
  EXPECT_EQ(rng.NextU64(), 0x49F34EFFEFDFD500ull);
  EXPECT_EQ(rng.NextU64(), 0x7F39B5C057708D89ull);
}

TEST(RngTest, SameSeedAndNameGiveTheSameSequence) {
  EXPECT_EQ(Draws(Rng(7, "lidar"), 1000), Draws(Rng(7, "lidar"), 1000));
  // The double-valued draws, including Normal's cached spare, are deterministic too.
  Rng a(7, "lidar"), b(7, "lidar");
  for (int i = 0; i < 1000; ++i) {
    ASSERT_EQ(a.Normal(), b.Normal()) << "draw " << i;
    ASSERT_EQ(a.Uniform(), b.Uniform()) << "draw " << i;
  }
}

TEST(RngTest, DifferentSeedsOrNamesGiveUnrelatedSequences) {
  const auto base = Draws(Rng(7, "lidar"), 1000);
  EXPECT_EQ(Agreements(base, Draws(Rng(8, "lidar"), 1000)), 0);
  EXPECT_EQ(Agreements(base, Draws(Rng(7, "camera"), 1000)), 0);
  EXPECT_EQ(Agreements(base, Draws(Rng(7, "lidar2"), 1000)), 0);
  EXPECT_EQ(Agreements(base, Draws(Rng(0, ""), 1000)), 0);
}

TEST(RngTest, ForkDependsOnNameAndSeedButNotOnPosition) {
  Rng parent(11, "scenes.forest");
  const auto fresh_child = Draws(parent.Fork("terrain"), 1000);
  for (int i = 0; i < 12345; ++i) {
    parent.NextU64();
  }
  parent.Normal();  // leaves a cached spare behind
  EXPECT_EQ(Draws(parent.Fork("terrain"), 1000), fresh_child);

  EXPECT_EQ(Agreements(fresh_child, Draws(parent.Fork("layout"), 1000)), 0);
  EXPECT_EQ(Agreements(fresh_child, Draws(Rng(12, "scenes.forest").Fork("terrain"), 1000)), 0);
  // A child is not its parent, nor the root stream of the same name.
  EXPECT_EQ(Agreements(fresh_child, Draws(Rng(11, "scenes.forest"), 1000)), 0);
  EXPECT_EQ(Agreements(fresh_child, Draws(Rng(11, "terrain"), 1000)), 0);
}

TEST(RngTest, ForkedStreamsAreUncorrelated) {
  const Rng root(3, "root");
  Rng a = root.Fork("a"), b = root.Fork("b");
  double sa = 0, sb = 0, sab = 0, saa = 0, sbb = 0;
  for (int i = 0; i < kDraws; ++i) {
    const double x = a.Uniform(), y = b.Uniform();
    sa += x, sb += y, sab += x * y, saa += x * x, sbb += y * y;
  }
  const double n = kDraws;
  const double r = (sab / n - sa / n * sb / n) /
                   std::sqrt((saa / n - sa * sa / n / n) * (sbb / n - sb * sb / n / n));
  // Sample correlation of independent streams has standard error 1/sqrt(n).
  EXPECT_LT(std::abs(r), 4.0 / std::sqrt(n));
}

// Fork mixes the parent seed, so fork paths are ordered and a stream forked with its own name
// is a new stream.
TEST(RngTest, ForkPathOrderMatters) {
  EXPECT_EQ(Agreements(Draws(Rng(5, "a").Fork("b"), 100), Draws(Rng(5, "b").Fork("a"), 100)), 0);
  EXPECT_EQ(Agreements(Draws(Rng(5, "a").Fork("a"), 100), Draws(Rng(5, "b").Fork("b"), 100)), 0);
}

TEST(RngTest, UniformStaysInRangeWithTheRightMean) {
  Rng rng(1, "uniform");
  double lo_seen = 1, hi_seen = 0, sum = 0;
  for (int i = 0; i < kDraws; ++i) {
    const double u = rng.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    lo_seen = std::min(lo_seen, u), hi_seen = std::max(hi_seen, u), sum += u;
  }
  // U(0,1) has sd 1/sqrt(12); the mean's standard error is that over sqrt(n).
  EXPECT_NEAR(sum / kDraws, 0.5, 4 / std::sqrt(12.0 * kDraws));
  // With 1e5 draws the extremes come within ~1e-5 of the ends; 1e-3 is generous.
  EXPECT_LT(lo_seen, 1e-3);
  EXPECT_GT(hi_seen, 1 - 1e-3);

  double sum_ab = 0, min_ab = 1e9, max_ab = -1e9;
  for (int i = 0; i < kDraws; ++i) {
    const double u = rng.Uniform(-3.0, 5.0);
    ASSERT_GE(u, -3.0);
    ASSERT_LT(u, 5.0);
    sum_ab += u, min_ab = std::min(min_ab, u), max_ab = std::max(max_ab, u);
  }
  EXPECT_NEAR(sum_ab / kDraws, 1.0,
              4 * 8 / std::sqrt(12.0 * kDraws));  // sd of U(-3,5) is 8/sqrt(12)
  EXPECT_LT(min_ab, -3.0 + 8e-3);
  EXPECT_GT(max_ab, 5.0 - 8e-3);
}

TEST(RngTest, NormalHasTheRequestedMeanAndSpread) {
  Rng rng(2, "normal");
  double sum = 0, sum2 = 0;
  int beyond_2sigma = 0;
  for (int i = 0; i < kDraws; ++i) {
    const double x = rng.Normal();
    sum += x, sum2 += x * x, beyond_2sigma += std::abs(x) > 2;
  }
  const double mean = sum / kDraws, sd = std::sqrt(sum2 / kDraws - mean * mean);
  // Standard errors: mean sigma/sqrt(n); sample sd sigma/sqrt(2n) (normal data).
  EXPECT_NEAR(mean, 0.0, 4 / std::sqrt(kDraws));
  EXPECT_NEAR(sd, 1.0, 4 / std::sqrt(2.0 * kDraws));
  // The shape: P(|x| > 2) = 0.0455 for a normal (0 for a unit-variance uniform, for example);
  // binomial standard error sqrt(p(1-p)/n).
  const double p = 0.0455;
  EXPECT_NEAR(static_cast<double>(beyond_2sigma) / kDraws, p, 4 * std::sqrt(p * (1 - p) / kDraws));

  double s = 0, s2 = 0;
  for (int i = 0; i < kDraws; ++i) {
    const double x = rng.Normal(10.0, 3.0);
    s += x, s2 += x * x;
  }
  const double m = s / kDraws;
  EXPECT_NEAR(m, 10.0, 4 * 3 / std::sqrt(kDraws));
  EXPECT_NEAR(std::sqrt(s2 / kDraws - m * m), 3.0, 4 * 3 / std::sqrt(2.0 * kDraws));
}

TEST(RngTest, UniformIntCoversInclusiveBoundsEvenly) {
  Rng rng(4, "int");
  std::array<int, 6> counts{};
  const int n = 60000;
  for (int i = 0; i < n; ++i) {
    const int v = rng.UniformInt(-2, 3);
    ASSERT_GE(v, -2);
    ASSERT_LE(v, 3);
    ++counts[v + 2];
  }
  // Each of the 6 values: binomial(n, 1/6), mean 10000, sd sqrt(n * 1/6 * 5/6) = 91.
  for (int k = 0; k < 6; ++k) {
    EXPECT_NEAR(counts[k], n / 6.0, 4 * std::sqrt(n / 6.0 * 5 / 6)) << "value " << k - 2;
  }
  for (int i = 0; i < 100; ++i) {
    ASSERT_EQ(rng.UniformInt(5, 5), 5);
  }
}

TEST(RngTest, TruncatedNormalStaysInsideAndHasTheHalfNormalMean) {
  Rng rng(5, "truncated");
  double sum = 0;
  for (int i = 0; i < kDraws; ++i) {
    const double x = rng.TruncatedNormal(0, 1, 0, 1e9);
    ASSERT_GE(x, 0.0);
    sum += x;
  }
  // Half-normal: mean sqrt(2/pi) = 0.798, sd sqrt(1 - 2/pi) = 0.603.
  EXPECT_NEAR(sum / kDraws, std::sqrt(2 / M_PI), 4 * std::sqrt(1 - 2 / M_PI) / std::sqrt(kDraws));
  // A window 10 sigma out is never hit in 64 tries: the documented fallback clamps the mean.
  EXPECT_EQ(rng.TruncatedNormal(0, 1, 10, 11), 10.0);
  EXPECT_EQ(rng.TruncatedNormal(0, 1, -11, -10), -10.0);
}

TEST(RngTest, BernoulliHitsItsProbability) {
  Rng rng(6, "bernoulli");
  int hits = 0;
  for (int i = 0; i < kDraws; ++i) {
    hits += rng.Bernoulli(0.3);
  }
  EXPECT_NEAR(static_cast<double>(hits) / kDraws, 0.3, 4 * std::sqrt(0.3 * 0.7 / kDraws));
  for (int i = 0; i < 1000; ++i) {
    ASSERT_FALSE(rng.Bernoulli(0.0));
    ASSERT_TRUE(rng.Bernoulli(1.0));
  }
}

}  // namespace
}  // namespace sylva::random
