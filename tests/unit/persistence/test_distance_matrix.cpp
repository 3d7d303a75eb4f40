// Distance matrices: agree with direct evaluation, symmetric with a zero diagonal, identical
// for every thread count, and propagate errors.
#include <catch2/catch.hpp>

#include <atomic>
#include <random>

#include <sfx/error.hpp>
#include <sfx/persistence/distances.hpp>

#include "unit/persistence/random_diagrams.hpp"

TEST_CASE("distance matrix equals pairwise evaluation for any thread count", "[persistence][distance_matrix]") {
  std::mt19937_64 rng(61);
  std::vector<sfx::SizeFunction> fns;
  for (int k = 0; k < 57; ++k)
    fns.push_back(sfx::testing::random_diagram(rng, rng() % 20, 1, k % 3 == 0, false, true, 1));
  const auto one = sfx::distance_matrix(fns, sfx::matching_distance, 1);
  REQUIRE(one.count == fns.size());
  REQUIRE(one.values.size() == fns.size() * fns.size());
  for (std::size_t i = 0; i < fns.size(); ++i)
    for (std::size_t j = 0; j < fns.size(); ++j) {
      REQUIRE(one(i, j) == one(j, i));
      REQUIRE(one(i, j) == (i == j ? 0.0 : sfx::matching_distance(fns[i], fns[j])));
    }
  for (int threads : {0, 2, 3})
    REQUIRE(sfx::distance_matrix(fns, sfx::matching_distance, threads).values == one.values);
  CHECK(one.at(3, 5) == one(3, 5));
  CHECK_THROWS_WITH(one.at(57, 0), Catch::Matchers::Contains("(57, 0)"));
}

TEST_CASE("distance matrix evaluates each unordered pair once", "[persistence][distance_matrix]") {
  std::vector<sfx::SizeFunction> fns(40);
  std::atomic<int> calls{0};
  auto counting = [&](const sfx::SizeFunction&, const sfx::SizeFunction&) { return double(++calls); };
  const auto m = sfx::distance_matrix(fns, counting, 2);
  CHECK(calls.load() == 40 * 39 / 2);
  // Every value 1..780 appears exactly twice (i,j) and (j,i).
  std::vector<int> seen(781, 0);
  for (double v : m.values) seen[static_cast<std::size_t>(v)]++;
  CHECK(seen[0] == 40);
  for (int v = 1; v <= 780; ++v) REQUIRE(seen[v] == 2);
}

TEST_CASE("distance matrix: edge cases and errors", "[persistence][distance_matrix]") {
  CHECK(sfx::distance_matrix({}, sfx::matching_distance).count == 0);
  const auto single = sfx::distance_matrix({sfx::SizeFunction{}}, sfx::matching_distance);
  CHECK(single.values == std::vector<double>{0.0});
  std::vector<sfx::SizeFunction> fns(5);
  CHECK_THROWS_WITH(sfx::distance_matrix(fns, sfx::matching_distance, -1), Catch::Matchers::Contains("threads = -1"));
  CHECK_THROWS_AS(sfx::distance_matrix(fns, sfx::SizeFunctionDistance{}), sfx::Error);
  fns[3].cornerpoints.push_back({2, 1, 1});  // invalid: the error surfaces from a worker
  CHECK_THROWS_WITH(sfx::distance_matrix(fns, sfx::matching_distance, 2), Catch::Matchers::Contains("cornerpoint 0"));
}
