// Retrieval evaluation (paper §7.1, §7.4 and the Princeton Shape Benchmark measures of Shilane et
// al. 2004): every model of a labelled collection is used as a query against all the others and
// the ranked lists are scored. Pure functions of a distance matrix and class labels.
//
// Conventions (followed exactly by every function below):
//  * Ranked list. For query q the list holds every model j != q (the query is excluded), so
//    N = n - 1 items are ranked; ranks are 1-based. Items are ordered by d(q, j) ascending; +inf
//    (incomparable) sorts after every finite distance.
//  * Ties (RetrievalInput::ties). Equal distances are common with the matching distance (a
//    bottleneck: every model lacking the query's most persistent feature is at the same distance
//    from it; in the SHREC 2007 sweep's f1/f2 descriptors a median 36% of the pairs tie with
//    another pair of the same query). TieRule::expected (the default) considers every order of
//    each run of tied items equally likely (McSherry & Najork, ECIR 2008), so the scores do not
//    depend on the order of the models in the collection. Every measure that is a sum over ranks
//    (nn, tiers, e_measure, dcg, recall_at, average_rank, last_place, the raw precisions) is its
//    exact expectation over those orders: hits within a depth count a cut run's relevant share of
//    the places it gets, r_k is the expected rank of the k-th relevant item, and its precision is
//    E[k / r_k] (the order statistic of its place in its run). The interpolated measures
//    (precision_11, pr_area) are not: they interpolate the curve of expected precisions, i.e. take
//    the maximum of expected precisions, which is at most the expected maximum (the expectation
//    of a maximum has no closed form over the orders of long runs), but they are just as
//    independent of the models' order.
//    TieRule::index breaks ties by the smaller model index instead (what
//    most benchmark scripts do; it favours the classes listed first). Without ties both agree
//    exactly. ranking() always lists ties by index.
//  * Relevance. Item j is relevant to q when labels[j] == labels[q] >= 0. The class size C counts
//    the query, so a query has R = C - 1 relevant items. Distractors (label -1) are ranked but are
//    never relevant and never queries.
//  * Queries. Every labelled model, or when is_query is given, those with is_query[i] != 0
//    (asking a distractor to be a query is an error). A query whose class has a single member
//    (R = 0) is not scored and is counted in `skipped`. Every average below is the plain mean over
//    the scored queries (each query weighs the same).
//  * nn: 1 if the rank-1 item is relevant, else 0.
//  * first_tier / second_tier: (relevant items among the top K) / R with K = R resp.
//    K = min(2R, N).
//  * e_measure: over the top K = min(32, N) items, with P = hits / K and recall = hits / R,
//    2 / (1/P + 1/recall) = 2 hits / (K + R); 0 when no relevant item is in the top K.
//  * dcg: G_i = 1 if the rank-i item is relevant; DCG = G_1 + sum_{i=2..N} G_i / log2(i) over the
//    whole list, divided by the ideal DCG 1 + sum_{i=2..R} 1 / log2(i) (all R relevant first).
//  * Precision-recall. With r_k the rank of the k-th relevant item (k = 1..R), the query's curve
//    is the points (k / R, k / r_k) (with ties: their expectations, see above). Its interpolated precision at recall r
//    is max { k / r_k : k / R >= r }.
//    - precision_11[j] (j = 0..10): the mean over queries of the interpolated precision at j / 10.
//    - pr_curve: for each recall level r in the union over queries of {k / R} (ascending, equal
//      fractions merged), the mean over queries of the precision at the first rank where the
//      query's recall reaches r, i.e. k / r_k with k = ceil(r R). When every query has the same R
//      (uniform classes, e.g. within one class) this is exactly the mean of the raw points.
//    - pr_area: the exact area under the mean interpolated curve over recall in [0, 1]: the
//      interpolated curve of a query is a step function, constant on ((k-1)/R, k/R], so its area
//      is (1/R) sum_k max_{k' >= k} k' / r_k'; the area of the mean curve is the mean of the areas.
//      (Not the trapezoid on precision_11; perfect retrieval gives 1 for both.)
//  * recall_at[i]: the mean over queries of (relevant items among the top min(recall_at_ranks[i],
//    N)) / R, as a fraction in [0, 1] (x100 gives the paper's "percentage recall", Fig. 14).
//  * average_rank: per query the mean rank of its R relevant items, then the mean over queries
//    (paper Fig. 15a; lower is better; perfect retrieval gives (R + 1) / 2).
//  * last_place: L = 1 - (Rank_l - R) / (N - R), Rank_l the rank of the last relevant item
//    (paper Fig. 15b, [70]); L = 1 when N == R (every ranked item is relevant).
//
// Errors: sfx::DataError for an inconsistent collection (labels or is_query of the wrong length, a
// label below -1 or not below n, a distractor marked as query, a NaN, negative or -inf distance,
// an asymmetric matrix, no scorable query at all); sfx::ConfigError for a recall rank of 0.
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace sfx {

enum class TieRule {
  expected,  // every order of equally distant items equally likely; scores are expectations
  index,     // equally distant items in index order
};

struct RetrievalInput {
  std::size_t n = 0;                   // models in the collection
  const double* distances = nullptr;   // n x n row-major, symmetric (relative tolerance 1e-9),
                                       // >= 0 or +inf (incomparable), no NaN; diagonal unused
  std::vector<int> labels;             // class index per model in [0, n), -1 = no class (distractor)
  std::vector<std::uint8_t> is_query;  // empty = every labelled model is a query; else n flags
  TieRule ties = TieRule::expected;
};

// Scores averaged over a set of queries (a whole collection or the queries of one class).
// When queries == 0 every number is 0 and the vectors hold zeros.
struct RetrievalScores {
  std::size_t queries = 0;  // scored queries
  std::size_t skipped = 0;  // queries not scored because their class has a single member
  double nn = 0, first_tier = 0, second_tier = 0, e_measure = 0, dcg = 0;
  double pr_area = 0;
  std::vector<double> precision_11;                 // recall 0, 0.1, ..., 1
  std::vector<std::pair<double, double>> pr_curve;  // (recall, precision), recall ascending
  std::vector<std::size_t> recall_at_ranks;         // the N of "recall at N"
  std::vector<double> recall_at;                    // one per recall_at_ranks entry
  double average_rank = 0;
  double last_place = 0;
};
using ClassMetrics = RetrievalScores;

// One scored query's numbers (QueryMetrics without its curves), to find the queries that fail.
struct QueryScores {
  std::size_t query = 0;  // model index in the collection
  double nn = 0, first_tier = 0, second_tier = 0, e_measure = 0, dcg = 0, pr_area = 0;
  double average_rank = 0, last_place = 0;
};

struct RetrievalMetrics : RetrievalScores {
  std::vector<ClassMetrics> per_class;  // indexed by class: size = largest label + 1
  std::vector<QueryScores> per_query;   // every scored query, by model index
};

// The scores of one query (same conventions; the averages above are means of these).
struct QueryMetrics {
  std::size_t query = 0;
  std::size_t relevant = 0;            // R = C - 1
  std::vector<double> relevant_ranks;  // r_1 < ... < r_R (1-based; expected ranks under ties)
  double nn = 0, first_tier = 0, second_tier = 0, e_measure = 0, dcg = 0;
  double pr_area = 0;
  std::vector<double> precision;     // k / r_k at recall k / R, k = 1..R
  std::vector<double> precision_11;  // interpolated, recall 0, 0.1, ..., 1
  std::vector<double> recall_at;     // one per recall rank
  double average_rank = 0;
  double last_place = 0;
};

// The paper's recall thresholds N = 10, 20, ..., 120 (Fig. 14); used when recall_ranks is empty.
std::vector<std::size_t> default_recall_ranks();

// Runs every query and averages, overall and per class.
RetrievalMetrics evaluate_retrieval(const RetrievalInput& input, const std::vector<std::size_t>& recall_ranks = {});

// One query. Throws DataError if `query` is out of range, a distractor, or alone in its class.
QueryMetrics evaluate_query(const RetrievalInput& input, std::size_t query,
                            const std::vector<std::size_t>& recall_ranks = {});

// The mean of queries scored one by one with evaluate_query (e.g. queries from outside the
// collection substituted for one of its models), with the same recall ranks.
RetrievalScores average_queries(const std::vector<QueryMetrics>& queries,
                                const std::vector<std::size_t>& recall_ranks = {});

// The ordered result list for `query` (any model, distractors included): N = n - 1 model indices,
// equally distant ones by index.
// Checks the shape of the input and the query's row only.
std::vector<std::size_t> ranking(const RetrievalInput& input, std::size_t query);

}  // namespace sfx
