// Reductions over the flat N*d arrays the minimisers work on. Sums are taken
// in fixed blocks of kBlock entries, each block summed in index order and the
// block sums added in block order, so a result does not depend on how many
// OpenMP threads computed the blocks. Element-wise loops need no such care.
#pragma once
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "team.hpp"

namespace granflow::minimisation {

namespace detail {

// Entries per summation block; a multiple of 2 and 3, so with d = 2 or 3 a
// particle never straddles two blocks. Small enough that a team's shares
// of the blocks are close to its shares of the particles (FIRE's passes
// then touch the particles whose forces the same thread computed).
constexpr std::size_t kBlock = 384;
// Below this many blocks a parallel region of its own costs more than it
// saves (at 3072-entry blocks, 4 ran slower in parallel on 2 cores).
constexpr std::size_t kParallelBlocks = 128;

}  // namespace detail

// Sum of term(i) over [begin, end) in 8 interleaved partial sums, added in
// a fixed order at the end: eight independent add chains (and vector lanes)
// instead of one latency-bound chain, with the same bits on every run.
template <class Term>
double lane_sum(std::size_t begin, std::size_t end, Term&& term) {
  double acc[8] = {};
  std::size_t i = begin;
  for (; i + 8 <= end; i += 8)
    for (std::size_t j = 0; j < 8; ++j) acc[j] += term(i + j);
  for (std::size_t j = 0; i < end; ++i, ++j) acc[j] += term(i);
  return ((acc[0] + acc[1]) + (acc[2] + acc[3])) + ((acc[4] + acc[5]) + (acc[6] + acc[7]));
}

// Number of summation blocks of an array of n entries.
inline std::size_t block_count(std::size_t n) { return (n + detail::kBlock - 1) / detail::kBlock; }

// K reductions over [0, n) by the threads of `team`: block(begin, end)
// returns one block's K partial results into partial[b] (sized
// block_count(n) by the caller, before the team started), each thread its
// share of the blocks; after a barrier every thread folds them in block
// order with combine(total, partial), so all threads hold the same bits.
// The next write to `partial` must come after another barrier.
template <std::size_t K, class Block, class Combine>
std::array<double, K> blocked_reduce(const Team& team, std::vector<std::array<double, K>>& partial, std::size_t n,
                                     Block&& block, Combine&& combine) {
  const auto [first, last] = team.share(std::int64_t(partial.size()));
  for (std::int64_t b = first; b < last; ++b) {
    const std::size_t begin = std::size_t(b) * detail::kBlock;
    partial[std::size_t(b)] = block(begin, std::min(n, begin + detail::kBlock));
  }
  team.barrier();
  std::array<double, K> total{};
  for (const auto& p : partial) combine(total, p);
  return total;
}

// The same on a team of its own: parallel when there are enough blocks to pay.
template <std::size_t K, class Block, class Combine>
std::array<double, K> blocked_reduce(std::size_t n, Block&& block, Combine&& combine) {
  std::vector<std::array<double, K>> partial(block_count(n));
  if (partial.size() < detail::kParallelBlocks) return blocked_reduce<K>(Team::alone(), partial, n, block, combine);
  std::array<double, K> total{};
  run_team([&](const Team& team) {
    const auto t = blocked_reduce<K>(team, partial, n, block, combine);
    if (team.leader()) total = t;
  });
  return total;
}

// K sums over [0, n), block by block (see blocked_reduce).
template <std::size_t K, class Block>
std::array<double, K> blocked_sums(std::size_t n, Block&& block) {
  return blocked_reduce<K>(n, block, [](std::array<double, K>& t, const std::array<double, K>& p) {
    for (std::size_t k = 0; k < K; ++k) t[k] += p[k];
  });
}

}  // namespace granflow::minimisation
