#include <algorithm>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "flocksim/core.hpp"
#include "world/parallel_for.hpp"

namespace flocksim {
namespace {

std::vector<std::uint64_t> draws(std::uint64_t seed, int n) {
  Rng rng(seed);
  std::vector<std::uint64_t> out(static_cast<std::size_t>(n));
  for (auto& v : out) v = rng.next();
  return out;
}

TEST(Rng, SameSeedSameSequence) {
  EXPECT_EQ(draws(42, 1000), draws(42, 1000));
  Rng a(7), b(7);
  for (int i = 0; i < 1000; ++i) {
    ASSERT_EQ(a.uniform(), b.uniform());
    ASSERT_EQ(a.normal(), b.normal());
  }
}

TEST(Rng, DifferentSeedsDiffer) {
  EXPECT_NE(draws(42, 16), draws(43, 16));
  EXPECT_NE(draws(0, 16), draws(1, 16));
}

TEST(Rng, DerivedStreamsDiffer) {
  const std::uint64_t seed = 12345;
  std::set<std::uint64_t> seeds;
  for (std::uint64_t s = 0; s < 100; ++s) seeds.insert(derive_seed(seed, s));
  seeds.insert(derive_seed(seed, kStreamDeployment));
  seeds.insert(derive_seed(seed, kStreamMedium));
  seeds.insert(derive_seed(seed, kStreamController));
  EXPECT_EQ(seeds.size(), 103u);

  EXPECT_NE(draws(derive_seed(seed, 0), 16), draws(derive_seed(seed, 1), 16));
  EXPECT_NE(draws(derive_seed(seed, 3), 16), draws(derive_seed(seed + 1, 3), 16));
  // Derivation is a pure function of (seed, stream).
  EXPECT_EQ(derive_seed(seed, 5), derive_seed(seed, 5));
  static_assert(derive_seed(1, 2) == derive_seed(1, 2));
}

TEST(Rng, UniformInUnitInterval) {
  Rng rng(2024);
  constexpr int kN = 200000;
  double sum = 0.0;
  double lo = 1.0, hi = 0.0;
  for (int i = 0; i < kN; ++i) {
    const double u = rng.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    lo = std::min(lo, u);
    hi = std::max(hi, u);
  }
  EXPECT_NEAR(sum / kN, 0.5, 0.005);
  EXPECT_LT(lo, 0.001);
  EXPECT_GT(hi, 0.999);
}

TEST(Rng, UniformRange) {
  Rng rng(99);
  for (int i = 0; i < 10000; ++i) {
    const double u = rng.uniform(-3.0, 5.0);
    ASSERT_GE(u, -3.0);
    ASSERT_LT(u, 5.0);
  }
}

TEST(Rng, NormalMomentsMatchStandardNormal) {
  Rng rng(31337);
  constexpr int kN = 200000;
  double sum = 0.0, sum2 = 0.0;
  int beyond_two_sigma = 0;
  for (int i = 0; i < kN; ++i) {
    const double x = rng.normal();
    ASSERT_TRUE(std::isfinite(x));
    sum += x;
    sum2 += x * x;
    if (std::abs(x) > 2.0) ++beyond_two_sigma;
  }
  const double mean = sum / kN;
  const double var = sum2 / kN - mean * mean;
  EXPECT_NEAR(mean, 0.0, 0.01);
  EXPECT_NEAR(var, 1.0, 0.02);
  // P(|X| > 2) = 0.0455 for a standard normal.
  EXPECT_NEAR(static_cast<double>(beyond_two_sigma) / kN, 0.0455, 0.004);
}

TEST(Core, SafeNormalizedNeverNaN) {
  const Vec3 fallback(0, 0, 1);
  const Vec3 n = safe_normalized(Vec3(3, 0, 4), fallback);
  EXPECT_NEAR(n.x(), 0.6, 1e-15);
  EXPECT_NEAR(n.z(), 0.8, 1e-15);
  EXPECT_EQ(safe_normalized(Vec3(0, 0, 0), fallback), fallback);
  EXPECT_EQ(safe_normalized(Vec3(1e-300, 0, 0), fallback), fallback);
  EXPECT_TRUE(is_finite(Vec3(1, 2, 3)));
  EXPECT_FALSE(is_finite(Vec3(1, kInfinity, 3)));
  EXPECT_FALSE(is_finite(Vec3(std::nan(""), 0, 0)));
}

}  // namespace
}  // namespace flocksim

// The fork-join loop of a step (src/world/parallel_for.hpp on WorkerPool).
namespace flocksim {
namespace {

TEST(ParallelFor, EveryIndexOnceForAnyThreadCount) {
  for (int threads : {1, 2, 3, 8}) {
    for (int n : {0, 1, 7, 31, 32, 1000, 4097}) {
      std::vector<int> hits(static_cast<std::size_t>(n), 0);
      parallel_for(n, threads, [&](int i) { ++hits[static_cast<std::size_t>(i)]; });
      for (int i = 0; i < n; ++i) ASSERT_EQ(hits[static_cast<std::size_t>(i)], 1) << "n " << n << " threads " << threads;
    }
  }
}

TEST(ParallelFor, RunsOnSeveralThreadsAndReusesTheWorkers) {
  std::vector<std::thread::id> who(4000);
  for (int round = 0; round < 200; ++round)
    parallel_for(4000, 2, [&](int i) { who[static_cast<std::size_t>(i)] = std::this_thread::get_id(); });
  const std::set<std::thread::id> ids(who.begin(), who.end());
  EXPECT_EQ(ids.size(), 2u);
  EXPECT_EQ(who.front(), std::this_thread::get_id());  // part 0 runs on the caller
  EXPECT_NE(who.back(), std::this_thread::get_id());
}

// Work that grows along the index (the n − i links above row i): the ranges
// split the cost evenly, cover every index once, each range on one thread in order.
TEST(ParallelFor, RangesByCostBalanceATriangleAndCoverEveryIndexOnce) {
  const int n = 4000;
  const auto triangle = [&](int i) {  // Σ_{k<i} (n − k)
    const long long ii = i;
    return ii * n - ii * (ii - 1) / 2;
  };
  const std::vector<int> two = cost_bounds(n, 2, triangle);
  ASSERT_EQ(two.size(), 3u);
  EXPECT_EQ(two.front(), 0);
  EXPECT_EQ(two.back(), n);
  // Half the triangle lies below i = n(1 − 1/√2) ≈ 1172, not n / 2.
  EXPECT_NEAR(two[1], 1172, 2);
  EXPECT_GE(triangle(two[1]), triangle(n) / 2);
  EXPECT_LT(triangle(two[1] - 1), triangle(n) / 2);
  for (const int threads : {1, 3, 8}) {
    const std::vector<int> b = cost_bounds(n, threads, triangle);
    ASSERT_EQ(b.size(), static_cast<std::size_t>(threads) + 1);
    EXPECT_TRUE(std::is_sorted(b.begin(), b.end()));
    std::vector<int> hits(n, 0);
    std::vector<int> last(static_cast<std::size_t>(threads), -1);
    std::vector<int> ordered(static_cast<std::size_t>(threads), 1);
    parallel_for_ranges(b, [&](int i) {
      ++hits[static_cast<std::size_t>(i)];
      const std::size_t t = static_cast<std::size_t>(std::upper_bound(b.begin(), b.end(), i) - b.begin() - 1);
      if (i <= last[t]) ordered[t] = 0;
      last[t] = i;
    });
    for (int h : hits) ASSERT_EQ(h, 1) << threads;
    for (int o : ordered) EXPECT_EQ(o, 1) << threads;
  }
  // Too few indices for the threads: one range, a plain loop.
  EXPECT_EQ(cost_bounds(5, 2, triangle), (std::vector<int>{0, 5}));
}

TEST(ParallelFor, RethrowsTheLowestFailingIndex) {
  for (int threads : {1, 2, 4}) {
    try {
      parallel_for(1000, threads, [](int i) {
        if (i == 900 || i == 300 || i == 600) throw std::runtime_error(std::to_string(i));
      });
      FAIL() << "no exception, threads " << threads;
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "300") << "threads " << threads;
    }
  }
  // The pool survives a failing loop.
  int sum = 0;
  std::vector<int> v(100, 1);
  parallel_for(100, 2, [&](int i) { v[static_cast<std::size_t>(i)] = 2; });
  for (int x : v) sum += x;
  EXPECT_EQ(sum, 200);
}

TEST(ParallelFor, NestedAndConcurrentCallersEachGetTheirOwnWorkers) {
  std::vector<long long> sums(4, 0);
  std::vector<std::thread> callers;
  for (int c = 0; c < 4; ++c)
    callers.emplace_back([&, c] {
      std::vector<long long> part(64, 0);
      parallel_for(64, 2, [&](int i) {
        std::vector<int> inner(100, 0);
        parallel_for(100, 2, [&](int j) { inner[static_cast<std::size_t>(j)] = j; });
        for (int x : inner) part[static_cast<std::size_t>(i)] += x;
      });
      for (long long x : part) sums[static_cast<std::size_t>(c)] += x;
    });
  for (std::thread& t : callers) t.join();
  for (long long s : sums) EXPECT_EQ(s, 64LL * 4950);
}

}  // namespace
}  // namespace flocksim
