// Reductions over the flat N*d arrays the minimisers work on. Sums are taken
// in fixed blocks of kBlock entries, each block summed in index order and the
// block sums added in block order, so a result does not depend on how many
// OpenMP threads computed the blocks. Element-wise loops need no such care.
#pragma once
#include <algorithm>
#include <array>
#include <cstddef>
#include <vector>

namespace granflow::minimisation {

namespace detail {

// Entries per summation block; a multiple of 2 and 3, so with d = 2 or 3 a
// particle never straddles two blocks.
constexpr std::size_t kBlock = 3072;
// Below this many blocks a parallel region costs more than it saves (a
// block pass takes ~1 us; on 2 cores 4 blocks ran slower in parallel).
constexpr std::size_t kParallelBlocks = 16;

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

// K reductions over [0, n): block(begin, end) returns one block's K partial
// results, combine(total, partial) folds them in block order.
template <std::size_t K, class Block, class Combine>
std::array<double, K> blocked_reduce(std::size_t n, Block&& block, Combine&& combine) {
  const std::size_t nblocks = (n + detail::kBlock - 1) / detail::kBlock;
  std::vector<std::array<double, K>> partial(nblocks);
  const std::ptrdiff_t nb = std::ptrdiff_t(nblocks);
#pragma omp parallel for schedule(static) if (nblocks >= detail::kParallelBlocks)
  for (std::ptrdiff_t b = 0; b < nb; ++b) {
    const std::size_t begin = std::size_t(b) * detail::kBlock;
    partial[b] = block(begin, std::min(n, begin + detail::kBlock));
  }
  std::array<double, K> total{};
  for (const auto& p : partial) combine(total, p);
  return total;
}

// K sums over [0, n), block by block (see blocked_reduce).
template <std::size_t K, class Block>
std::array<double, K> blocked_sums(std::size_t n, Block&& block) {
  return blocked_reduce<K>(n, block, [](std::array<double, K>& t, const std::array<double, K>& p) {
    for (std::size_t k = 0; k < K; ++k) t[k] += p[k];
  });
}

// Element-wise loop over [0, n), parallel when n is large enough to pay.
template <class Body>
void for_each_index(std::size_t n, Body&& body) {
  const std::ptrdiff_t m = std::ptrdiff_t(n);
#pragma omp parallel for schedule(static) if (n >= detail::kParallelBlocks * detail::kBlock)
  for (std::ptrdiff_t i = 0; i < m; ++i) body(std::size_t(i));
}

}  // namespace granflow::minimisation
