#pragma once
// Deterministic sums: fixed-size blocks summed in index order, block
// partials added in block order, so the result is bitwise the same on any
// thread count (an OpenMP reduction clause is not: its grouping follows the
// threads).
#include <cstddef>
#include <vector>

namespace crater {

inline constexpr std::size_t kSumBlock = 2048;
// Loops shorter than this run on the calling thread: a parallel region
// costs more than a few hundred elements' work, and far more when the
// cores are shared.
inline constexpr long kParallelThreshold = 512;
// Chunk of the material-update loops, dealt to the threads in turn. A
// material update costs more where the material yields or crushes, and
// those elements sit together (under the nose, at the wall): halves of the
// index range (schedule(static)) left one thread the plastic half, and the
// HJC block's two-thread speed-up at 1.74; chunks of 256 give 1.92-1.94
// (bench_grind 60 2).
inline constexpr long kMaterialChunk = 256;

template <class Term>
double block_sum(std::size_t count, Term term, std::vector<double>& partials) {
  const std::size_t blocks = (count + kSumBlock - 1) / kSumBlock;
  if (partials.size() < blocks) partials.resize(blocks);  // grows only on first use
#pragma omp parallel for schedule(static) if (blocks > 1)
  for (std::size_t b = 0; b < blocks; ++b) {
    const std::size_t end = (b + 1) * kSumBlock < count ? (b + 1) * kSumBlock : count;
    double sum = 0.0;
    for (std::size_t i = b * kSumBlock; i < end; ++i) sum += term(i);
    partials[b] = sum;
  }
  double total = 0.0;
  for (std::size_t b = 0; b < blocks; ++b) total += partials[b];
  return total;
}

}  // namespace crater
