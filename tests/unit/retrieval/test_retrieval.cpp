// Retrieval metrics on small collections whose every value is worked out by hand below, plus
// perfect / reverse-order retrieval, invariance under relabelling and monotone rescaling, and the
// errors for inconsistent input.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <numeric>
#include <random>
#include <sfx/error.hpp>
#include <sfx/retrieval/retrieval.hpp>
#include <vector>

using Catch::Contains;
using sfx::RetrievalInput;

namespace {

const double kInf = std::numeric_limits<double>::infinity();

// A collection that owns its matrix (RetrievalInput only points at one).
struct Collection {
  std::vector<double> d;
  RetrievalInput in;
  Collection(std::size_t n, std::vector<int> labels) : d(n * n, 0.0) {
    in.n = n;
    in.labels = std::move(labels);
    in.distances = d.data();
  }
  // Copies point at their own matrix.
  Collection(const Collection& o) : d(o.d), in(o.in) { in.distances = d.data(); }
  Collection& operator=(const Collection& o) {
    d = o.d;
    in = o.in;
    in.distances = d.data();
    return *this;
  }
  void set(std::size_t i, std::size_t j, double v) { d[i * in.n + j] = d[j * in.n + i] = v; }
};

// Models on a line, distance |x_i - x_j|.
Collection on_line(const std::vector<double>& x, std::vector<int> labels) {
  Collection c(x.size(), std::move(labels));
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t j = i + 1; j < x.size(); ++j) c.set(i, j, std::abs(x[i] - x[j]));
  return c;
}

// Collection A: 7 models, class 0 = {0,1,2}, class 1 = {3,4,5}, model 6 a distractor.
// n = 7, every query has N = 6 ranked items and R = 2 relevant ones.
//
//        0    1    2    3    4    5    6
//   0    -    1    4    2    5    6    3
//   1         -    2    3    6  inf    2
//   2              -    5    1    4    6
//   3                   -    2    1    4
//   4                        -    3    5
//   5                             -    2
//
// Ranked lists (ties -> smaller index first, inf last) and ranks of the relevant items:
//   q0: 1(1) 3(2) 6(3) 2(4) 4(5) 5(6)           relevant {1,2} at ranks 1,4
//   q1: 0(1) 2(2) 6(2) 3(3) 4(6) 5(inf)         relevant {0,2} at ranks 1,2   (tie 2/6)
//   q2: 4(1) 1(2) 0(4) 5(4) 3(5) 6(6)           relevant {0,1} at ranks 2,3   (tie 0/5)
//   q3: 5(1) 0(2) 4(2) 1(3) 6(4) 2(5)           relevant {4,5} at ranks 1,3   (tie 0/4)
//   q4: 2(1) 3(2) 5(3) 0(5) 6(5) 1(6)           relevant {3,5} at ranks 2,3   (tie 0/6)
//   q5: 3(1) 6(2) 4(3) 2(4) 0(6) 1(inf)         relevant {3,4} at ranks 1,3
// These hand computations use TieRule::index; the expected rule is tested on the same collection below.
Collection collection_a() {
  Collection c(7, {0, 0, 0, 1, 1, 1, -1});
  c.in.ties = sfx::TieRule::index;
  // clang-format off
  const double upper[7][7] = {{0, 1, 4, 2, 5,    6, 3},
                              {0, 0, 2, 3, 6, kInf, 2},
                              {0, 0, 0, 5, 1,    4, 6},
                              {0, 0, 0, 0, 2,    1, 4},
                              {0, 0, 0, 0, 0,    3, 5},
                              {0, 0, 0, 0, 0,    0, 2},
                              {0, 0, 0, 0, 0,    0, 0}};
  // clang-format on
  for (std::size_t i = 0; i < 7; ++i)
    for (std::size_t j = i + 1; j < 7; ++j) c.set(i, j, upper[i][j]);
  return c;
}

double inv_log2(double i) { return 1.0 / std::log2(i); }

void require_same_scores(const sfx::RetrievalScores& a, const sfx::RetrievalScores& b) {
  REQUIRE(a.queries == b.queries);
  REQUIRE(a.skipped == b.skipped);
  for (auto [x, y] : std::initializer_list<std::pair<double, double>>{{a.nn, b.nn},
                                                                      {a.first_tier, b.first_tier},
                                                                      {a.second_tier, b.second_tier},
                                                                      {a.e_measure, b.e_measure},
                                                                      {a.dcg, b.dcg},
                                                                      {a.pr_area, b.pr_area},
                                                                      {a.average_rank, b.average_rank},
                                                                      {a.last_place, b.last_place}})
    REQUIRE(x == Approx(y).epsilon(1e-12));
  REQUIRE(a.precision_11.size() == b.precision_11.size());
  for (std::size_t j = 0; j < a.precision_11.size(); ++j)
    REQUIRE(a.precision_11[j] == Approx(b.precision_11[j]).epsilon(1e-12));
  REQUIRE(a.pr_curve.size() == b.pr_curve.size());
  for (std::size_t j = 0; j < a.pr_curve.size(); ++j) {
    REQUIRE(a.pr_curve[j].first == Approx(b.pr_curve[j].first).epsilon(1e-12));
    REQUIRE(a.pr_curve[j].second == Approx(b.pr_curve[j].second).epsilon(1e-12));
  }
  REQUIRE(a.recall_at.size() == b.recall_at.size());
  for (std::size_t j = 0; j < a.recall_at.size(); ++j) REQUIRE(a.recall_at[j] == Approx(b.recall_at[j]).epsilon(1e-12));
}

}  // namespace

TEST_CASE("ranking excludes the query, breaks ties by index and puts +inf last", "[retrieval]") {
  auto c = collection_a();
  using V = std::vector<std::size_t>;
  CHECK(sfx::ranking(c.in, 0) == V{1, 3, 6, 2, 4, 5});
  CHECK(sfx::ranking(c.in, 1) == V{0, 2, 6, 3, 4, 5});
  CHECK(sfx::ranking(c.in, 2) == V{4, 1, 0, 5, 3, 6});
  CHECK(sfx::ranking(c.in, 3) == V{5, 0, 4, 1, 6, 2});
  CHECK(sfx::ranking(c.in, 4) == V{2, 3, 5, 0, 6, 1});
  CHECK(sfx::ranking(c.in, 5) == V{3, 6, 4, 2, 0, 1});
  // A distractor has a ranked list too, it just is never scored.
  // q6: 1(2) 5(2) 0(3) 3(4) 4(5) 2(6)
  CHECK(sfx::ranking(c.in, 6) == V{1, 5, 0, 3, 4, 2});
  // Two incomparable models tie at +inf and keep index order.
  c.set(0, 3, kInf);
  c.set(0, 1, kInf);
  CHECK(sfx::ranking(c.in, 0) == V{6, 2, 4, 5, 1, 3});
}

TEST_CASE("per-query metrics of collection A match the hand computation", "[retrieval]") {
  const auto c = collection_a();
  // q0: relevant ranks {1,4}, N = 6, R = 2.
  //   nn 1; first tier (top 2) 1/2; second tier (top 4) 2/2; E (top 6): 2*2/(6+2) = 1/2;
  //   DCG (1 + 1/log2 4) / (1 + 1/log2 2) = 1.5/2; precision (1/1, 2/4), interpolated (1, 1/2),
  //   pr_area (1 + 1/2)/2 = 3/4; 11-point: recall <= 0.5 -> 1, above -> 1/2;
  //   average rank (1+4)/2; last place 1 - (4-2)/(6-2) = 1/2.
  const auto q0 = sfx::evaluate_query(c.in, 0, {1, 2, 3, 10});
  CHECK(q0.relevant == 2);
  CHECK(q0.relevant_ranks == std::vector<double>{1, 4});
  CHECK(q0.nn == 1.0);
  CHECK(q0.first_tier == Approx(0.5));
  CHECK(q0.second_tier == Approx(1.0));
  CHECK(q0.e_measure == Approx(0.5));
  CHECK(q0.dcg == Approx(0.75));
  REQUIRE(q0.precision.size() == 2);
  CHECK(q0.precision[0] == Approx(1.0));
  CHECK(q0.precision[1] == Approx(0.5));
  CHECK(q0.pr_area == Approx(0.75));
  REQUIRE(q0.precision_11.size() == 11);
  for (int j = 0; j <= 10; ++j) CHECK(q0.precision_11[j] == Approx(j <= 5 ? 1.0 : 0.5));
  CHECK(q0.recall_at == std::vector<double>{0.5, 0.5, 0.5, 1.0});
  CHECK(q0.average_rank == Approx(2.5));
  CHECK(q0.last_place == Approx(0.5));

  // q2: relevant ranks {2,3}: nn 0; first tier 1/2; DCG (1/log2 2 + 1/log2 3)/2;
  //   precision (1/2, 2/3), interpolated (2/3, 2/3), pr_area 2/3; last place 1 - 1/4.
  const auto q2 = sfx::evaluate_query(c.in, 2, {1, 2, 3, 10});
  CHECK(q2.relevant_ranks == std::vector<double>{2, 3});
  CHECK(q2.nn == 0.0);
  CHECK(q2.first_tier == Approx(0.5));
  CHECK(q2.dcg == Approx((1 + inv_log2(3)) / 2));
  CHECK(q2.precision[0] == Approx(0.5));
  CHECK(q2.precision[1] == Approx(2.0 / 3));
  CHECK(q2.pr_area == Approx(2.0 / 3));
  for (int j = 0; j <= 10; ++j) CHECK(q2.precision_11[j] == Approx(2.0 / 3));
  CHECK(q2.recall_at == std::vector<double>{0.0, 0.5, 1.0, 1.0});
  CHECK(q2.last_place == Approx(0.75));

  // q1 is perfect: ranks {1,2}.
  const auto q1 = sfx::evaluate_query(c.in, 1);
  CHECK(q1.relevant_ranks == std::vector<double>{1, 2});
  CHECK(q1.dcg == Approx(1.0));
  CHECK(q1.pr_area == Approx(1.0));
  CHECK(q1.last_place == Approx(1.0));
  CHECK(q1.recall_at.size() == sfx::default_recall_ranks().size());
}

TEST_CASE("averaged metrics of collection A match the hand computation", "[retrieval]") {
  const auto c = collection_a();
  // Relevant ranks: q0 {1,4}, q1 {1,2}, q2 {2,3}, q3 {1,3}, q4 {2,3}, q5 {1,3}; R = 2, N = 6.
  const auto m = sfx::evaluate_retrieval(c.in, {1, 2, 3, 10});
  CHECK(m.queries == 6);  // the distractor is never a query
  CHECK(m.skipped == 0);
  // nn: 1,1,0,1,0,1 -> 4/6.
  CHECK(m.nn == Approx(4.0 / 6));
  // first tier (top 2): 1/2, 1, 1/2, 1/2, 1/2, 1/2 -> 3.5/6.
  CHECK(m.first_tier == Approx(3.5 / 6));
  // second tier (top 4): every query has both relevant items by rank 4.
  CHECK(m.second_tier == Approx(1.0));
  // E over the top min(32, 6) = 6: 2*2/(6+2) = 1/2 for every query.
  CHECK(m.e_measure == Approx(0.5));
  // DCG / ideal 2: q0 1.5, q1 2, and four queries with {1,3} or {2,3}: 1 + 1/log2 3.
  CHECK(m.dcg == Approx((1.5 + 2 + 4 * (1 + inv_log2(3))) / 2 / 6));
  // precision k/r_k: q0 (1, 1/2), q1 (1, 1), q2 (1/2, 2/3), q3 (1, 2/3), q4 (1/2, 2/3), q5 (1,
  // 2/3). Averaged curve at recall 1/2: (1+1+1/2+1+1/2+1)/6 = 5/6; at recall 1: (1/2+1+4*2/3)/6 =
  // 25/36.
  REQUIRE(m.pr_curve.size() == 2);
  CHECK(m.pr_curve[0].first == Approx(0.5));
  CHECK(m.pr_curve[0].second == Approx(5.0 / 6));
  CHECK(m.pr_curve[1].first == Approx(1.0));
  CHECK(m.pr_curve[1].second == Approx(25.0 / 36));
  // Interpolated (max precision at recall >= r): q0 (1, 1/2), q1 (1, 1), q2 (2/3, 2/3),
  // q3 (1, 2/3), q4 (2/3, 2/3), q5 (1, 2/3). Areas (1/2)(i1 + i2): 3/4, 1, 2/3, 5/6, 2/3, 5/6
  // -> mean 19/24.
  CHECK(m.pr_area == Approx(19.0 / 24));
  // 11-point: recall 0..0.5 uses the first level: (1+1+2/3+1+2/3+1)/6 = 8/9; 0.6..1: 25/36.
  REQUIRE(m.precision_11.size() == 11);
  for (int j = 0; j <= 10; ++j) CHECK(m.precision_11[j] == Approx(j <= 5 ? 8.0 / 9 : 25.0 / 36));
  // recall at 1: (1/2,1/2,0,1/2,0,1/2) -> 1/3; at 2 = first tier; at 3: (1/2,1,1,1,1,1) -> 11/12;
  // at 10 (capped at N = 6): 1.
  CHECK(m.recall_at_ranks == std::vector<std::size_t>{1, 2, 3, 10});
  REQUIRE(m.recall_at.size() == 4);
  CHECK(m.recall_at[0] == Approx(1.0 / 3));
  CHECK(m.recall_at[1] == Approx(3.5 / 6));
  CHECK(m.recall_at[2] == Approx(11.0 / 12));
  CHECK(m.recall_at[3] == Approx(1.0));
  // average rank: 2.5, 1.5, 2.5, 2, 2.5, 2 -> 13/6.
  CHECK(m.average_rank == Approx(13.0 / 6));
  // last place 1 - (Rank_l - 2)/(6 - 2): 1/2, 1, 3/4, 3/4, 3/4, 3/4 -> 3/4.
  CHECK(m.last_place == Approx(0.75));

  // Per class: class 0 = q0..q2, class 1 = q3..q5.
  REQUIRE(m.per_class.size() == 2);
  const auto& c0 = m.per_class[0];
  const auto& c1 = m.per_class[1];
  CHECK(c0.queries == 3);
  CHECK(c1.queries == 3);
  CHECK(c0.nn == Approx(2.0 / 3));
  CHECK(c1.nn == Approx(2.0 / 3));
  CHECK(c0.first_tier == Approx(2.0 / 3));  // (1/2 + 1 + 1/2)/3
  CHECK(c1.first_tier == Approx(0.5));
  CHECK(c0.pr_area == Approx(29.0 / 36));  // (3/4 + 1 + 2/3)/3
  CHECK(c1.pr_area == Approx(7.0 / 9));    // (5/6 + 2/3 + 5/6)/3
  CHECK(c0.average_rank == Approx(6.5 / 3));
  CHECK(c1.average_rank == Approx(6.5 / 3));
  CHECK(c0.last_place == Approx(0.75));  // (1/2 + 1 + 3/4)/3
  CHECK(c1.last_place == Approx(0.75));
  // Within a class R is constant, so the curve is the mean of the raw points:
  // class 1 at recall 1/2: (1 + 1/2 + 1)/3, at recall 1: 2/3.
  REQUIRE(c1.pr_curve.size() == 2);
  CHECK(c1.pr_curve[0].second == Approx(2.5 / 3));
  CHECK(c1.pr_curve[1].second == Approx(2.0 / 3));
}

TEST_CASE("is_query restricts the queries but not the ranked lists", "[retrieval]") {
  auto c = collection_a();
  // Only q0 and q3: model 2 (not a query) is still relevant to q0, the distractor still ranked.
  c.in.is_query = {1, 0, 0, 1, 0, 0, 0};
  const auto m = sfx::evaluate_retrieval(c.in, {1, 2, 3, 10});
  CHECK(m.queries == 2);
  CHECK(m.nn == Approx(1.0));
  CHECK(m.first_tier == Approx(0.5));
  CHECK(m.last_place == Approx((0.5 + 0.75) / 2));
  CHECK(m.average_rank == Approx((2.5 + 2.0) / 2));
  CHECK(m.per_class[0].queries == 1);
  CHECK(m.per_class[1].queries == 1);

  // Marking the distractor as a query is a contradiction, not something to ignore.
  c.in.is_query = {1, 1, 1, 1, 1, 1, 1};
  CHECK_THROWS_AS(sfx::evaluate_retrieval(c.in), sfx::DataError);
  CHECK_THROWS_WITH(sfx::evaluate_retrieval(c.in), Contains("model 6") && Contains("query"));
  CHECK_THROWS_AS(sfx::evaluate_query(collection_a().in, 6), sfx::DataError);
}

TEST_CASE("a query alone in its class is skipped and counted", "[retrieval]") {
  auto c = collection_a();
  c.in.labels[6] = 2;  // the former distractor becomes the only member of class 2
  const auto m = sfx::evaluate_retrieval(c.in, {1, 2, 3, 10});
  const auto reference = sfx::evaluate_retrieval(collection_a().in, {1, 2, 3, 10});
  CHECK(m.skipped == 1);
  CHECK(m.queries == 6);
  REQUIRE(m.per_class.size() == 3);
  CHECK(m.per_class[2].queries == 0);
  CHECK(m.per_class[2].skipped == 1);
  // Model 6 is relevant to nobody else, so the scored queries are unchanged.
  CHECK(m.nn == Approx(reference.nn));
  CHECK(m.dcg == Approx(reference.dcg));
  CHECK(m.pr_area == Approx(reference.pr_area));
  CHECK_THROWS_WITH(sfx::evaluate_query(c.in, 6), Contains("only member of class 2"));
}

TEST_CASE("PR curve over classes of different sizes uses the union of recall levels", "[retrieval]") {
  // x = 0, 3, 1, 2, 5; class 0 = {0,1} (R = 1), class 1 = {2,3,4} (R = 2); N = 4.
  //   q0: 2(1) 3(2) 1(3) 4(5)       relevant rank 3       precision (1/3)
  //   q1: 3(1) 2(2) 4(2) 0(3)       relevant rank 4       precision (1/4)
  //   q2: 0(1) 3(1) 1(2) 4(4)       relevant ranks 2,4    precision (1/2, 1/2)
  //   q3: 1(1) 2(1) 0(2) 4(3)       relevant ranks 2,4    precision (1/2, 1/2)
  //   q4: 1(2) 3(3) 2(4) 0(5)       relevant ranks 2,3    precision (1/2, 2/3)
  // Levels {1/2, 1}. At 1/2 an R = 1 query needs its first item (k = ceil(1/2) = 1):
  //   (1/3 + 1/4 + 1/2 + 1/2 + 1/2)/5 = 5/12; at 1: (1/3 + 1/4 + 1/2 + 1/2 + 2/3)/5 = 9/20.
  auto c = on_line({0, 3, 1, 2, 5}, {0, 0, 1, 1, 1});
  c.in.ties = sfx::TieRule::index;  // the hand computation orders ties by index
  using V = std::vector<std::size_t>;
  CHECK(sfx::ranking(c.in, 1) == V{3, 2, 4, 0});
  CHECK(sfx::ranking(c.in, 3) == V{1, 2, 0, 4});
  const auto m = sfx::evaluate_retrieval(c.in);
  REQUIRE(m.pr_curve.size() == 2);
  CHECK(m.pr_curve[0].first == Approx(0.5));
  CHECK(m.pr_curve[0].second == Approx(5.0 / 12));
  CHECK(m.pr_curve[1].first == Approx(1.0));
  CHECK(m.pr_curve[1].second == Approx(9.0 / 20));
  // last place: q0 1 - (3-1)/(4-1) = 1/3, q1 0, q2 1 - 2/2 = 0, q3 0, q4 1 - 1/2 = 1/2.
  CHECK(m.last_place == Approx((1.0 / 3 + 0.5) / 5));
  // second tier: R = 1 -> top 2: 0, 0; R = 2 -> top 4: 1, 1, 1.
  CHECK(m.second_tier == Approx(3.0 / 5));
  // E over top 4: q0, q1: 2*1/(4+1) = 2/5; q2..q4: 2*2/(4+2) = 2/3.
  CHECK(m.e_measure == Approx((2 * 0.4 + 3 * 2.0 / 3) / 5));
  // Default recall ranks 10..120 all exceed N = 4: recall 1 everywhere.
  CHECK(m.recall_at_ranks == sfx::default_recall_ranks());
  for (double r : m.recall_at) CHECK(r == Approx(1.0));
}

TEST_CASE("PR curve levels of R = 2 and R = 3 queries take the first rank reaching them", "[retrieval]") {
  // x = 0, 1, 5, 2, 3, 4, 9; class 0 = {0,1,2} (R = 2), class 1 = {3,4,5,6} (R = 3); N = 6;
  // queries q0 and q3 only.
  //   q0: 1(1) 3(2) 4(3) 5(4) 2(5) 6(9)          relevant ranks 1,5     precision (1, 2/5)
  //   q3: 1(1) 4(1) 0(2) 5(2) 2(3) 6(7)          relevant ranks 2,4,6   precision (1/2, 1/2, 1/2)
  // Levels 1/3, 1/2, 2/3, 1 with k = ceil(level * R):
  //   1/3: q0 k=1 -> 1,   q3 k=1 -> 1/2   => 3/4
  //   1/2: q0 k=1 -> 1,   q3 k=2 -> 1/2   => 3/4
  //   2/3: q0 k=2 -> 2/5, q3 k=2 -> 1/2   => 9/20
  //   1:   q0 k=2 -> 2/5, q3 k=3 -> 1/2   => 9/20
  auto c = on_line({0, 1, 5, 2, 3, 4, 9}, {0, 0, 0, 1, 1, 1, 1});
  c.in.is_query = {1, 0, 0, 1, 0, 0, 0};
  c.in.ties = sfx::TieRule::index;  // the hand computation orders ties by index
  const auto m = sfx::evaluate_retrieval(c.in);
  const std::vector<std::pair<double, double>> expected = {{1.0 / 3, 0.75}, {0.5, 0.75}, {2.0 / 3, 0.45}, {1.0, 0.45}};
  REQUIRE(m.pr_curve.size() == expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    CHECK(m.pr_curve[i].first == Approx(expected[i].first));
    CHECK(m.pr_curve[i].second == Approx(expected[i].second));
  }
  // Interpolated: q0 (1, 2/5) -> area (1 + 2/5)/2 = 7/10; q3 flat 1/2 -> 1/2. 11-point at 0.6:
  // q0 needs k = ceil(0.6 * 2) = 2 -> 2/5, q3 k = 2 -> 1/2.
  CHECK(m.pr_area == Approx((0.7 + 0.5) / 2));
  CHECK(m.precision_11[5] == Approx((1.0 + 0.5) / 2));
  CHECK(m.precision_11[6] == Approx((0.4 + 0.5) / 2));
}

TEST_CASE("a collection of one class has every ranked item relevant", "[retrieval]") {
  // n = 3, N = R = 2: last place is 1 by convention (N - R = 0), and so are tiers and areas.
  const auto c = on_line({0, 5, 1}, {0, 0, 0});
  const auto m = sfx::evaluate_retrieval(c.in);
  CHECK(m.queries == 3);
  CHECK(m.last_place == 1.0);
  CHECK(m.first_tier == Approx(1.0));
  CHECK(m.pr_area == Approx(1.0));
  CHECK(m.dcg == Approx(1.0));
}

TEST_CASE("E-measure looks at the top 32 only and DCG discounts by log2 rank", "[retrieval]") {
  // 40 models at x = 0..39; class 0 = {0, 31}, the rest distractors; N = 39, R = 1.
  //   q0: model 31 at rank 31 (one model per unit distance) -> inside the top 32:
  //       E = 2*1/(32 + 1) = 2/33, DCG = 1/log2 31, last place 1 - 30/38.
  //   q31: distances 1..8 hold two models each (30,32 ... 23,39: 16 items), then 22..1 one each
  //       (22 items), model 0 at distance 31 comes last, rank 39: E = 0, DCG = 1/log2 39,
  //       last place 0.
  std::vector<double> x(40);
  std::iota(x.begin(), x.end(), 0.0);
  std::vector<int> labels(40, -1);
  labels[0] = labels[31] = 0;
  const auto c = on_line(x, labels);
  const auto q0 = sfx::evaluate_query(c.in, 0);
  const auto q31 = sfx::evaluate_query(c.in, 31);
  CHECK(q0.relevant_ranks == std::vector<double>{31});
  CHECK(q31.relevant_ranks == std::vector<double>{39});
  CHECK(q0.e_measure == Approx(2.0 / 33));
  CHECK(q31.e_measure == 0.0);
  CHECK(q0.dcg == Approx(inv_log2(31)));
  CHECK(q31.dcg == Approx(inv_log2(39)));
  CHECK(q0.last_place == Approx(1 - 30.0 / 38));
  CHECK(q31.last_place == Approx(0.0));
  const auto r31 = sfx::ranking(c.in, 31);
  CHECK(r31[0] == 30);
  CHECK(r31[1] == 32);
  CHECK(r31[15] == 39);
  CHECK(r31[16] == 22);
  const auto m = sfx::evaluate_retrieval(c.in, {30, 31, 32});
  CHECK(m.queries == 2);
  CHECK(m.e_measure == Approx(1.0 / 33));
  CHECK(m.recall_at == std::vector<double>{0.0, 0.5, 0.5});
}

TEST_CASE("perfect retrieval scores 1 everywhere", "[retrieval]") {
  // Classes of sizes 2, 3 and 5 in tight clusters far apart, two distractors farther still.
  const std::vector<double> x = {0, 0.1, 100, 100.3, 100.1, 200, 200.2, 200.4, 200.1, 200.3, 900, 1000};
  const std::vector<int> labels = {0, 0, 1, 1, 1, 2, 2, 2, 2, 2, -1, -1};
  const auto c = on_line(x, labels);
  const auto m = sfx::evaluate_retrieval(c.in, {1, 4, 11});
  CHECK(m.queries == 10);
  CHECK(m.nn == Approx(1.0));
  CHECK(m.first_tier == Approx(1.0));
  CHECK(m.second_tier == Approx(1.0));
  CHECK(m.dcg == Approx(1.0));
  CHECK(m.pr_area == Approx(1.0));
  CHECK(m.last_place == Approx(1.0));
  for (double p : m.precision_11) CHECK(p == Approx(1.0));
  for (const auto& point : m.pr_curve) CHECK(point.second == Approx(1.0));
  // average rank (R+1)/2 per query: 2 queries 1, 3 queries 1.5, 5 queries 2.5.
  CHECK(m.average_rank == Approx((2 * 1.0 + 3 * 1.5 + 5 * 2.5) / 10));
  // E = 2R/(min(32, 11) + R): R = 1, 2, 4.
  CHECK(m.e_measure == Approx((2 * 2.0 / 12 + 3 * 4.0 / 13 + 5 * 8.0 / 15) / 10));
  // recall at 4: R <= 4 always -> 1; at 1: 1/R -> (2*1 + 3/2 + 5/4)/10.
  CHECK(m.recall_at[0] == Approx((2 + 1.5 + 1.25) / 10));
  CHECK(m.recall_at[1] == Approx(1.0));
  CHECK(m.recall_at[2] == Approx(1.0));
  for (const auto& cls : m.per_class) {
    CHECK(cls.nn == Approx(1.0));
    CHECK(cls.pr_area == Approx(1.0));
    CHECK(cls.last_place == Approx(1.0));
  }
}

TEST_CASE("reverse-order retrieval gives the worst values", "[retrieval]") {
  // 3 classes of 4 (n = 12, N = 11, R = 3); classmates are farther than every other model, so the
  // relevant items take ranks 9, 10, 11 for every query.
  const std::size_t n = 12;
  std::vector<int> labels(n);
  for (std::size_t i = 0; i < n; ++i) labels[i] = static_cast<int>(i / 4);
  Collection c(n, labels);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      c.set(i, j, labels[i] == labels[j] ? 10.0 + static_cast<double>(i + j) : 1.0);
  const auto q5 = sfx::evaluate_query(c.in, 5);
  CHECK(q5.relevant_ranks == std::vector<double>{9, 10, 11});
  const auto m = sfx::evaluate_retrieval(c.in, {8, 9, 11});
  CHECK(m.queries == 12);
  CHECK(m.nn == 0.0);
  CHECK(m.first_tier == 0.0);
  CHECK(m.second_tier == 0.0);  // top 6 hold no classmate
  CHECK(m.last_place == Approx(0.0));
  // precision k/(8+k) grows with k, so the interpolated curve is flat at R/N = 3/11: the least
  // possible area for this collection.
  CHECK(m.pr_area == Approx(3.0 / 11));
  for (double p : m.precision_11) CHECK(p == Approx(3.0 / 11));
  CHECK(m.average_rank == Approx(10.0));
  CHECK(m.e_measure == Approx(2.0 * 3 / (11 + 3)));
  CHECK(m.dcg == Approx((inv_log2(9) + inv_log2(10) + inv_log2(11)) / (1 + 1 + inv_log2(3))));
  REQUIRE(m.recall_at.size() == 3);
  CHECK(m.recall_at[0] == 0.0);
  CHECK(m.recall_at[1] == Approx(1.0 / 3));
  CHECK(m.recall_at[2] == Approx(1.0));
}

TEST_CASE("metrics are invariant under relabelling models, renaming classes and rescaling", "[retrieval]") {
  // Random continuous distances: no ties, so the tie-break plays no part.
  const std::size_t n = 23;
  std::vector<int> labels = {0, 0, 0, 0, 1, 1, 1, 2, 2, 2, 2, 2, 3, 3, -1, -1, -1, 4, 1, 0, 2, 3, -1};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.5, 10.0);
  Collection c(n, labels);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) c.set(i, j, u(rng));
  c.set(3, 8, kInf);  // an incomparable pair (unique, so still no tie)
  const auto base = sfx::evaluate_retrieval(c.in, {1, 5, 10});
  CHECK(base.skipped == 1);  // class 4 has one member

  // Model permutation pi: new index pi[i], class ids renamed by sigma.
  std::vector<std::size_t> pi(n);
  std::iota(pi.begin(), pi.end(), std::size_t{0});
  std::shuffle(pi.begin(), pi.end(), rng);
  const std::vector<int> sigma = {3, 0, 4, 1, 2};
  std::vector<int> new_labels(n);
  for (std::size_t i = 0; i < n; ++i) new_labels[pi[i]] = labels[i] < 0 ? -1 : sigma[labels[i]];
  Collection p(n, new_labels);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) p.set(pi[i], pi[j], c.d[i * n + j]);
  const auto permuted = sfx::evaluate_retrieval(p.in, {1, 5, 10});
  require_same_scores(base, permuted);
  for (std::size_t k = 0; k < 5; ++k)
    require_same_scores(base.per_class[k], permuted.per_class[static_cast<std::size_t>(sigma[k])]);
  for (std::size_t q = 0; q < n; ++q) {
    const auto before = sfx::ranking(c.in, q);
    const auto after = sfx::ranking(p.in, pi[q]);
    REQUIRE(after.size() == before.size());
    for (std::size_t i = 0; i < before.size(); ++i) REQUIRE(after[i] == pi[before[i]]);
  }

  // Only the order of distances matters: a strictly increasing transform changes nothing.
  Collection s(n, labels);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) s.set(i, j, 1e6 * std::sqrt(c.d[i * n + j]));
  require_same_scores(base, sfx::evaluate_retrieval(s.in, {1, 5, 10}));
}

TEST_CASE("metrics stay within their ranges on random collections", "[retrieval]") {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const std::size_t n = 5 + static_cast<std::size_t>(trial) * 3;
    std::uniform_int_distribution<int> cls(-1, 3);
    std::vector<int> labels(n);
    for (auto& l : labels) l = cls(rng);
    labels[0] = labels[1] = 0;                      // at least one scorable query
    std::uniform_int_distribution<int> dist(0, 4);  // coarse values: many ties
    Collection c(n, labels);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j) c.set(i, j, dist(rng));
    const auto m = sfx::evaluate_retrieval(c.in);
    for (double v : {m.nn, m.first_tier, m.second_tier, m.e_measure, m.dcg, m.pr_area, m.last_place}) {
      CHECK(v >= 0.0);
      CHECK(v <= 1.0 + 1e-12);
    }
    CHECK(m.first_tier <= m.second_tier + 1e-12);
    for (std::size_t j = 1; j < 11; ++j) CHECK(m.precision_11[j] <= m.precision_11[j - 1] + 1e-12);
    for (std::size_t j = 1; j < m.pr_curve.size(); ++j) CHECK(m.pr_curve[j].first > m.pr_curve[j - 1].first);
    CHECK(m.pr_curve.back().first == Approx(1.0));
    // The mean of the class means weighted by queries is the overall mean.
    double nn = 0;
    for (const auto& cls_m : m.per_class) nn += cls_m.nn * static_cast<double>(cls_m.queries);
    CHECK(nn / static_cast<double>(m.queries) == Approx(m.nn));
  }
}

TEST_CASE("inconsistent input is rejected with a specific message", "[retrieval]") {
  SECTION("NaN distance") {
    auto c = collection_a();
    c.set(1, 4, std::nan(""));
    CHECK_THROWS_AS(sfx::evaluate_retrieval(c.in), sfx::DataError);
    CHECK_THROWS_WITH(sfx::evaluate_retrieval(c.in), Contains("(1, 4)") && Contains("NaN"));
    CHECK_THROWS_WITH(sfx::ranking(c.in, 4), Contains("(4, 1)") && Contains("NaN"));
  }
  SECTION("negative distance") {
    auto c = collection_a();
    c.set(2, 5, -1.0);
    CHECK_THROWS_WITH(sfx::evaluate_retrieval(c.in), Contains("(2, 5)") && Contains(">= 0"));
    c.set(2, 5, -kInf);
    CHECK_THROWS_WITH(sfx::evaluate_query(c.in, 2), Contains("(2, 5)"));
  }
  SECTION("asymmetric matrix") {
    auto c = collection_a();
    c.d[0 * 7 + 3] = 2.5;
    CHECK_THROWS_WITH(sfx::evaluate_retrieval(c.in), Contains("(0, 3)") && Contains("symmetric"));
    c.d[0 * 7 + 3] = kInf;
    CHECK_THROWS_WITH(sfx::evaluate_retrieval(c.in), Contains("symmetric"));
    // Rounding noise far below the tolerance is accepted.
    c.d[0 * 7 + 3] = 2.0 * (1 + 1e-13);
    CHECK_NOTHROW(sfx::evaluate_retrieval(c.in));
  }
  SECTION("labels and flags of the wrong size or range") {
    auto c = collection_a();
    c.in.labels.pop_back();
    CHECK_THROWS_WITH(sfx::evaluate_retrieval(c.in), Contains("6 labels for 7 models"));
    c = collection_a();
    c.in.labels[2] = 7;
    CHECK_THROWS_WITH(sfx::evaluate_retrieval(c.in), Contains("model 2 has class 7"));
    c.in.labels[2] = -2;
    CHECK_THROWS_WITH(sfx::ranking(c.in, 0), Contains("model 2 has class -2"));
    c = collection_a();
    c.in.is_query = {1, 1};
    CHECK_THROWS_WITH(sfx::evaluate_retrieval(c.in), Contains("2 is_query flags for 7 models"));
    c = collection_a();
    c.in.distances = nullptr;
    CHECK_THROWS_AS(sfx::evaluate_retrieval(c.in), sfx::DataError);
  }
  SECTION("no scorable query") {
    auto c = collection_a();
    c.in.labels = {0, 1, 2, 3, 4, 5, -1};
    CHECK_THROWS_WITH(sfx::evaluate_retrieval(c.in), Contains("6 single-member queries skipped"));
    RetrievalInput empty;
    CHECK_THROWS_AS(sfx::evaluate_retrieval(empty), sfx::DataError);
  }
  SECTION("bad query index or recall rank") {
    const auto c = collection_a();
    CHECK_THROWS_WITH(sfx::ranking(c.in, 7), Contains("query 7 is out of range"));
    CHECK_THROWS_WITH(sfx::evaluate_query(c.in, 9), Contains("query 9 is out of range"));
    CHECK_THROWS_AS(sfx::evaluate_retrieval(c.in, {10, 0}), sfx::ConfigError);
    CHECK_THROWS_WITH(sfx::evaluate_retrieval(c.in, {10, 0}), Contains("recall rank #2 is 0"));
  }
}

TEST_CASE("under TieRule::expected a query's scores are expectations over the orders of tied items", "[retrieval]") {
  // The collection of the previous test, query q3 (x = 2), class 1 = {3,4,5,6}: distances
  //   1: {1, 4}  2: {0, 5}  3: {2}  7: {6};   relevant 4, 5, 6;  N = 6, R = 3.
  // k = 1 is model 4, first or second of its pair: E[rank] 1.5, E[1/rank] = (1 + 1/2)/2 -> 3/4.
  // k = 2 is model 5 at place 3 or 4: E[rank] 3.5, precision 2 (1/3 + 1/4)/2 = 7/12.
  // k = 3 is model 6 at rank 6: 1/2.
  auto c = on_line({0, 1, 5, 2, 3, 4, 9}, {0, 0, 0, 1, 1, 1, 1});
  const auto q = sfx::evaluate_query(c.in, 3);
  CHECK(q.relevant_ranks == std::vector<double>{1.5, 3.5, 6});
  REQUIRE(q.precision.size() == 3);
  CHECK(q.precision[0] == Approx(0.75));
  CHECK(q.precision[1] == Approx(7.0 / 12));
  CHECK(q.precision[2] == Approx(0.5));
  CHECK(q.nn == Approx(0.5));                    // model 4 is first half of the time
  CHECK(q.first_tier == Approx((1 + 0.5) / 3));  // top 3: model 4, and model 5 half the time
  CHECK(q.second_tier == Approx(1.0));           // top 6 = everything
  CHECK(q.average_rank == Approx(11.0 / 3));
  CHECK(q.last_place == Approx(0.0));
  const double dcg = 0.5 * (1 + 1) + 0.5 * (inv_log2(3) + inv_log2(4)) + inv_log2(6);
  CHECK(q.dcg == Approx(dcg / (1 + 1 + inv_log2(3))));
  // Interpolation takes the best expected precision at or beyond each level: (3/4, 7/12, 1/2).
  CHECK(q.pr_area == Approx((0.75 + 7.0 / 12 + 0.5) / 3));
  // Without ties the two rules agree exactly.
  auto distinct = on_line({0, 1.1, 5, 2, 3.3, 4.6, 9}, {0, 0, 0, 1, 1, 1, 1});
  const auto a = sfx::evaluate_retrieval(distinct.in);
  distinct.in.ties = sfx::TieRule::index;
  require_same_scores(a, sfx::evaluate_retrieval(distinct.in));
}

TEST_CASE("TieRule::expected equals the mean over every order of the models (brute force)", "[retrieval]") {
  // Small collections with coarse distances (many ties), +inf and a distractor: every measure that
  // is a mean of per-order values must equal the average of TieRule::index over all n! orders.
  std::mt19937 rng(11);
  for (int trial = 0; trial < 12; ++trial) {
    const std::size_t n = 6;
    std::vector<int> labels = {0, 0, 0, 1, 1, trial % 2 ? -1 : 1};
    Collection c(n, labels);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j) c.set(i, j, rng() % 9 == 0 ? kInf : 1 + rng() % 3);
    std::vector<std::size_t> queries;
    for (std::size_t i = 0; i < n; ++i)
      if (labels[i] >= 0) queries.push_back(i);
    const std::vector<std::size_t> ranks = {1, 2, 3};
    std::vector<sfx::QueryMetrics> expected;
    for (std::size_t q : queries) expected.push_back(sfx::evaluate_query(c.in, q, ranks));

    // Average of the index rule over all permutations: model i becomes index perm[i].
    std::vector<std::size_t> perm(n);
    std::iota(perm.begin(), perm.end(), 0);
    std::vector<std::vector<double>> sums(queries.size());
    std::vector<std::vector<double>> interpolated_sums(queries.size());  // pr_area, precision_11
    std::size_t orders = 0;
    do {
      Collection p(n, std::vector<int>(n));
      p.in.ties = sfx::TieRule::index;
      for (std::size_t i = 0; i < n; ++i) {
        p.in.labels[perm[i]] = labels[i];
        for (std::size_t j = 0; j < n; ++j) p.d[perm[i] * n + perm[j]] = c.d[i * n + j];
      }
      for (std::size_t k = 0; k < queries.size(); ++k) {
        const auto m = sfx::evaluate_query(p.in, perm[queries[k]], ranks);
        std::vector<double> v = {m.nn, m.first_tier, m.second_tier, m.e_measure, m.dcg, m.average_rank, m.last_place};
        v.insert(v.end(), m.recall_at.begin(), m.recall_at.end());
        v.insert(v.end(), m.precision.begin(), m.precision.end());
        v.insert(v.end(), m.relevant_ranks.begin(), m.relevant_ranks.end());
        if (sums[k].empty()) sums[k].assign(v.size(), 0.0);
        for (std::size_t x = 0; x < v.size(); ++x) sums[k][x] += v[x];
        std::vector<double> w = {m.pr_area};
        w.insert(w.end(), m.precision_11.begin(), m.precision_11.end());
        if (interpolated_sums[k].empty()) interpolated_sums[k].assign(w.size(), 0.0);
        for (std::size_t x = 0; x < w.size(); ++x) interpolated_sums[k][x] += w[x];
      }
      ++orders;
    } while (std::next_permutation(perm.begin(), perm.end()));
    for (std::size_t k = 0; k < queries.size(); ++k) {
      const auto& m = expected[k];
      std::vector<double> v = {m.nn, m.first_tier, m.second_tier, m.e_measure, m.dcg, m.average_rank, m.last_place};
      v.insert(v.end(), m.recall_at.begin(), m.recall_at.end());
      v.insert(v.end(), m.precision.begin(), m.precision.end());
      v.insert(v.end(), m.relevant_ranks.begin(), m.relevant_ranks.end());
      REQUIRE(v.size() == sums[k].size());
      for (std::size_t x = 0; x < v.size(); ++x) {
        INFO("trial " << trial << ", query " << queries[k] << ", value " << x);
        CHECK(v[x] == Approx(sums[k][x] / static_cast<double>(orders)).epsilon(1e-12).margin(1e-12));
      }
      // The interpolated measures interpolate the curve of mean precisions (the documented
      // definition), which is at most the mean of the interpolated values.
      const std::size_t R = m.relevant;
      const std::size_t first_precision = 7 + ranks.size();
      std::vector<double> mean_precision(R);
      for (std::size_t j = 0; j < R; ++j)
        mean_precision[j] = sums[k][first_precision + j] / static_cast<double>(orders);
      double area = 0;
      for (std::size_t j = 0; j < R; ++j)
        area += *std::max_element(mean_precision.begin() + static_cast<std::ptrdiff_t>(j), mean_precision.end());
      area /= static_cast<double>(R);
      INFO("trial " << trial << ", query " << queries[k]);
      CHECK(m.pr_area == Approx(area).epsilon(1e-12));
      CHECK(m.pr_area <= interpolated_sums[k][0] / static_cast<double>(orders) + 1e-12);
      for (std::size_t level = 0; level <= 10; ++level) {
        double best = 0;
        for (std::size_t j = 0; j < R; ++j)
          if (10 * (j + 1) >= level * R) best = std::max(best, mean_precision[j]);
        CHECK(m.precision_11[level] == Approx(best).epsilon(1e-12).margin(1e-12));
        CHECK(m.precision_11[level] <= interpolated_sums[k][1 + level] / static_cast<double>(orders) + 1e-12);
      }
    }
  }
}

TEST_CASE("interpolated precision under ties: the maximum of expected precisions, below the expected maximum",
          "[retrieval]") {
  // Two relevant items and one other, all at the same distance from the query: the three orders
  // give PR areas 1, 5/6 and 2/3 (mean 5/6); the curve of expected precisions is
  // E[1/r_1] = (1 + 1 + 1/2) / 3 = 5/6 and E[2/r_2] = (1 + 2/3 + 2/3) / 3 = 7/9, so its area is
  // (5/6 + 7/9) / 2 = 29/36 and its precision at recall 0 is 5/6 (the expected maximum: 8/9).
  Collection c(4, {0, 0, 0, 1});
  for (std::size_t i = 0; i < 4; ++i)
    for (std::size_t j = i + 1; j < 4; ++j) c.set(i, j, 1.0);
  const auto m = sfx::evaluate_query(c.in, 0);
  CHECK(m.pr_area == Approx(29.0 / 36.0).epsilon(1e-14));
  CHECK(m.precision_11[0] == Approx(5.0 / 6.0).epsilon(1e-14));
  CHECK(m.pr_area < 5.0 / 6.0);
}

TEST_CASE("under TieRule::expected the scores do not depend on the order of the models", "[retrieval]") {
  // Every model of the other class at the same distance: with ties by index the classes listed
  // first gain; with expectations a reversed collection scores the same.
  Collection c(6, {0, 0, 0, 1, 1, 1});
  for (std::size_t i = 0; i < 6; ++i)
    for (std::size_t j = i + 1; j < 6; ++j) c.set(i, j, (i < 3) == (j < 3) ? 1.0 + 0.5 * (i + j == 3) : 1.0);
  Collection reversed(6, {1, 1, 1, 0, 0, 0});
  for (std::size_t i = 0; i < 6; ++i)
    for (std::size_t j = 0; j < 6; ++j) reversed.d[(5 - i) * 6 + (5 - j)] = c.d[i * 6 + j];
  for (std::size_t i = 0; i < 6; ++i) reversed.in.labels[5 - i] = c.in.labels[i];
  const auto a = sfx::evaluate_retrieval(c.in), b = sfx::evaluate_retrieval(reversed.in);
  require_same_scores(a, b);
  require_same_scores(a.per_class[0], b.per_class[0]);
  require_same_scores(a.per_class[1], b.per_class[1]);
  c.in.ties = reversed.in.ties = sfx::TieRule::index;
  const auto ai = sfx::evaluate_retrieval(c.in), bi = sfx::evaluate_retrieval(reversed.in);
  CHECK(ai.per_class[0].nn != bi.per_class[0].nn);  // the bias the expected rule removes
}

TEST_CASE("scores are bit-identical under any order of the models", "[retrieval]") {
  // Not only close: the sweep ranks descriptors by exact score, so two orders of one collection
  // (two class files) must give the same bits, or an exact tie is broken by rounding. Summed in
  // query order, these collections differed in the last bit for some permutations.
  std::mt19937 rng(2007);
  std::uniform_int_distribution<int> level(1, 6);
  std::size_t compared = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const std::size_t n = 12 + static_cast<std::size_t>(trial);
    std::vector<int> labels(n);
    for (std::size_t i = 0; i < n; ++i) labels[i] = static_cast<int>(i % 5);
    Collection c(n, labels);
    for (std::size_t i = 0; i < n; ++i)  // few distinct values: ties and irregular fractions
      for (std::size_t j = i + 1; j < n; ++j) c.set(i, j, level(rng));
    const auto base = sfx::evaluate_retrieval(c.in, {1, 3, 7});
    for (int shuffle = 0; shuffle < 10; ++shuffle) {
      std::vector<std::size_t> pi(n);
      std::iota(pi.begin(), pi.end(), std::size_t{0});
      std::shuffle(pi.begin(), pi.end(), rng);
      std::vector<int> moved(n);
      for (std::size_t i = 0; i < n; ++i) moved[pi[i]] = labels[i];
      Collection p(n, moved);
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = i + 1; j < n; ++j) p.set(pi[i], pi[j], c.d[i * n + j]);
      const auto other = sfx::evaluate_retrieval(p.in, {1, 3, 7});
      for (const auto& [a, b] : {std::pair<const sfx::RetrievalScores*, const sfx::RetrievalScores*>{&base, &other},
                                 {&base.per_class[0], &other.per_class[0]}}) {
        REQUIRE(a->nn == b->nn);
        REQUIRE(a->first_tier == b->first_tier);
        REQUIRE(a->second_tier == b->second_tier);
        REQUIRE(a->e_measure == b->e_measure);
        REQUIRE(a->dcg == b->dcg);
        REQUIRE(a->pr_area == b->pr_area);
        REQUIRE(a->average_rank == b->average_rank);
        REQUIRE(a->last_place == b->last_place);
        REQUIRE(a->precision_11 == b->precision_11);
        REQUIRE(a->recall_at == b->recall_at);
        REQUIRE(a->pr_curve == b->pr_curve);
      }
      ++compared;
    }
  }
  CHECK(compared == 300);
}
