#include <sfx/persistence/distances.hpp>

#include <algorithm>
#include <string>

#include <tbb/blocked_range.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <sfx/error.hpp>

namespace sfx {

double DistanceMatrix::at(std::size_t i, std::size_t j) const {
  if (i >= count || j >= count)
    throw Error("distance matrix: index (" + std::to_string(i) + ", " + std::to_string(j) + ") is outside the " +
                std::to_string(count) + " x " + std::to_string(count) + " matrix");
  return values[i * count + j];
}

DistanceMatrix distance_matrix(const std::vector<SizeFunction>& functions, const SizeFunctionDistance& distance,
                               int threads) {
  if (threads < 0)
    throw Error("distance_matrix: threads = " + std::to_string(threads) + ", expected 0 (all) or a positive count");
  if (!distance) throw Error("distance_matrix: no distance function given");
  DistanceMatrix result;
  const std::size_t n = functions.size();
  result.count = n;
  result.values.assign(n * n, 0.0);
  if (n < 2) return result;

  // Pairs are enumerated row by row of the upper triangle; the flat index is split into ranges
  // so that the work per task is even although rows have different lengths.
  const std::size_t pairs = n * (n - 1) / 2;
  auto row_start = [n](std::size_t i) { return i * (2 * n - i - 1) / 2; };
  auto body = [&](const tbb::blocked_range<std::size_t>& range) {
    // Locate the row of the first pair of the range, then walk.
    std::size_t lo = 0, hi = n - 1;
    while (lo + 1 < hi) {
      const std::size_t mid = (lo + hi) / 2;
      if (row_start(mid) <= range.begin())
        lo = mid;
      else
        hi = mid;
    }
    std::size_t i = lo, j = i + 1 + (range.begin() - row_start(i));
    for (std::size_t k = range.begin(); k != range.end(); ++k) {
      const double d = distance(functions[i], functions[j]);
      result.values[i * n + j] = d;
      result.values[j * n + i] = d;
      if (++j == n) {
        ++i;
        j = i + 1;
      }
    }
  };
  // More threads than cores would only be refused by TBB's scheduler (with a warning).
  const int concurrency =
      threads == 0 ? tbb::task_arena::automatic : std::min(threads, tbb::info::default_concurrency());
  tbb::task_arena arena(concurrency);
  arena.execute([&] { tbb::parallel_for(tbb::blocked_range<std::size_t>(0, pairs, 64), body); });
  return result;
}

}  // namespace sfx
