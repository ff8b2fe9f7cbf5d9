// The pair-list build's candidate test (src/pair_candidates.hpp): the path
// this build compiles (AVX-512 on such a host) keeps exactly the pairs of
// the scalar reference loop, in the same order, for runs of every length
// around the lane count, candidates on both sides of i, and distances at
// the cutoff itself.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

#include "pair_candidates.hpp"

namespace granflow {
namespace {

template <int D>
void check_matches_scalar(unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> coord(0.0, 3.0), rad(0.5, 0.7);
  constexpr std::uint32_t n = 64;
  std::vector<Vec<D>> position(n);
  std::vector<double> radius(n);
  for (std::uint32_t k = 0; k < n; ++k) {
    for (int a = 0; a < D; ++a) position[k][a] = coord(rng);
    radius[k] = rad(rng);
  }
  int kept = 0, dropped = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const std::uint32_t i = std::uint32_t(rng() % n);
    const std::uint32_t q0 = std::uint32_t(rng() % n), q1 = std::min(n, q0 + std::uint32_t(rng() % 20));
    Vec<D> shift{};
    if (trial % 3 == 0) shift[0] = 3.0;
    const double reach_i = radius[i] + 0.2;
    if (trial % 5 == 0 && q0 < q1) {  // a candidate at the cutoff, to round-off
      Vec<D> at = position[i] - shift;
      at[0] -= reach_i + radius[q0];
      position[q0] = at;
    }
    const std::uint32_t code = std::uint32_t(trial % 7) << 26;
    std::vector<std::uint32_t> scalar(32, 0), tested(32, 0);
    const std::size_t a = append_candidates_scalar<D>(position.data(), radius.data(), i, position[i], reach_i, shift,
                                                      code, q0, q1, scalar.data(), 3);
    const std::size_t b = append_candidates<D>(position.data(), radius.data(), i, position[i], reach_i, shift, code, q0,
                                               q1, tested.data(), 3);
    ASSERT_EQ(a, b) << "trial " << trial;
    for (std::size_t k = 3; k < a; ++k) ASSERT_EQ(scalar[k], tested[k]) << "trial " << trial << " entry " << k;
    kept += int(a - 3);
    dropped += int(q1 - q0) - int(a - 3);
  }
  EXPECT_GT(kept, 100);  // both outcomes occur often
  EXPECT_GT(dropped, 100);
}

TEST(PairCandidates, MatchScalar3D) { check_matches_scalar<3>(81); }
TEST(PairCandidates, MatchScalar2D) { check_matches_scalar<2>(82); }

}  // namespace
}  // namespace granflow
