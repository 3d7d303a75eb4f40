#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sfx/error.hpp>
#include <sfx/retrieval/retrieval.hpp>
#include <sstream>
#include <string>

namespace sfx {

namespace {

constexpr double kSymmetryTolerance = 1e-9;  // relative to the largest finite distance
constexpr std::size_t kEMeasureDepth = 32;   // PSB: the user sees about one page of results

std::string entry_name(std::size_t i, std::size_t j) {
  return "retrieval: distance matrix entry (" + std::to_string(i) + ", " + std::to_string(j) + ")";
}

std::string number(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

double at(const RetrievalInput& in, std::size_t i, std::size_t j) { return in.distances[i * in.n + j]; }

bool is_query(const RetrievalInput& in, std::size_t i) {
  return in.labels[i] >= 0 && (in.is_query.empty() || in.is_query[i] != 0);
}

void check_shape(const RetrievalInput& in) {
  if (in.labels.size() != in.n)
    throw DataError("retrieval: " + std::to_string(in.labels.size()) + " labels for " + std::to_string(in.n) +
                    " models; give one class index (or -1) per model");
  if (!in.is_query.empty() && in.is_query.size() != in.n)
    throw DataError("retrieval: " + std::to_string(in.is_query.size()) + " is_query flags for " + std::to_string(in.n) +
                    " models; give one flag per model or none");
  if (in.n > 0 && in.distances == nullptr)
    throw DataError("retrieval: no distance matrix for " + std::to_string(in.n) +
                    " models; pass n x n row-major distances");
  for (std::size_t i = 0; i < in.n; ++i) {
    const int label = in.labels[i];
    // Labels index per_class, so they must be dense: a huge id would allocate a huge vector.
    if (label < -1 || (label >= 0 && static_cast<std::size_t>(label) >= in.n))
      throw DataError("retrieval: model " + std::to_string(i) + " has class " + std::to_string(label) +
                      "; classes are numbered 0.." + std::to_string(in.n == 0 ? 0 : in.n - 1) +
                      ", or -1 for a distractor");
    if (label == -1 && !in.is_query.empty() && in.is_query[i] != 0)
      throw DataError("retrieval: model " + std::to_string(i) +
                      " is marked as a query but has no class (-1); a distractor has no relevant "
                      "items, so clear its is_query flag or give it a class");
  }
}

void check_row(const RetrievalInput& in, std::size_t i) {
  for (std::size_t j = 0; j < in.n; ++j) {
    if (j == i) continue;
    const double d = at(in, i, j);
    if (std::isnan(d))
      throw DataError(entry_name(i, j) + " is NaN; every pair of models needs a distance >= 0 or +inf (incomparable)");
    if (d < 0)
      throw DataError(entry_name(i, j) + " is " + number(d) +
                      "; distances must be >= 0 (use +inf for incomparable models)");
  }
}

void check_matrix(const RetrievalInput& in) {
  double largest = 0;
  for (std::size_t i = 0; i < in.n; ++i) {
    check_row(in, i);
    for (std::size_t j = 0; j < in.n; ++j)
      if (j != i && std::isfinite(at(in, i, j))) largest = std::max(largest, at(in, i, j));
  }
  const double tolerance = kSymmetryTolerance * largest;
  for (std::size_t i = 0; i < in.n; ++i)
    for (std::size_t j = i + 1; j < in.n; ++j) {
      const double a = at(in, i, j), b = at(in, j, i);
      const bool same = std::isinf(a) || std::isinf(b) ? a == b : std::abs(a - b) <= tolerance;
      if (!same)
        throw DataError(entry_name(i, j) + " is " + number(a) + " but entry (" + std::to_string(j) + ", " +
                        std::to_string(i) + ") is " + number(b) +
                        "; the matrix must be symmetric (compute one triangle and mirror it)");
    }
}

std::vector<std::size_t> checked_ranks(const std::vector<std::size_t>& ranks) {
  if (ranks.empty()) return default_recall_ranks();
  for (std::size_t i = 0; i < ranks.size(); ++i)
    if (ranks[i] == 0)
      throw ConfigError("retrieval: recall rank #" + std::to_string(i + 1) + " is 0; recall at N needs N >= 1");
  return ranks;
}

std::vector<std::size_t> ranking_unchecked(const RetrievalInput& in, std::size_t q) {
  std::vector<std::size_t> order;
  order.reserve(in.n == 0 ? 0 : in.n - 1);
  for (std::size_t j = 0; j < in.n; ++j)
    if (j != q) order.push_back(j);
  const double* row = in.distances + q * in.n;
  // +inf compares greater than every finite value and equal to itself, so it sorts last and
  // ties among incomparable models fall back to the index like any other tie.
  std::sort(order.begin(), order.end(),
            [row](std::size_t a, std::size_t b) { return row[a] < row[b] || (row[a] == row[b] && a < b); });
  return order;
}

std::vector<std::size_t> class_sizes(const RetrievalInput& in, std::size_t classes) {
  std::vector<std::size_t> sizes(classes, 0);
  for (int label : in.labels)
    if (label >= 0) ++sizes[static_cast<std::size_t>(label)];
  return sizes;
}

std::size_t class_count(const RetrievalInput& in) {
  int largest = -1;
  for (int label : in.labels) largest = std::max(largest, label);
  return static_cast<std::size_t>(largest + 1);
}

// A run of equally distant items in a query's list: `start` items come before it. Under
// TieRule::expected every order of its items is equally likely, and every score is the
// expectation over those orders; under TieRule::index each item is a group of its own.
struct Group {
  std::size_t start = 0, size = 0, relevant = 0;
};

std::vector<Group> groups_of(const RetrievalInput& in, std::size_t q, const std::vector<std::size_t>& order) {
  const double* row = in.distances + q * in.n;
  const bool merge = in.ties == TieRule::expected;
  std::vector<Group> groups;
  for (std::size_t i = 0; i < order.size(); ++i) {
    // +inf == +inf, so the incomparable models form one group too.
    if (i == 0 || !merge || row[order[i]] != row[order[i - 1]]) groups.push_back({i, 0, 0});
    ++groups.back().size;
    groups.back().relevant += in.labels[order[i]] == in.labels[q];
  }
  return groups;
}

// Expected number of relevant items among the top `depth`: a group cut by the depth contributes
// its relevant share of the places it gets.
double hits_within(const std::vector<Group>& groups, std::size_t depth) {
  double hits = 0;
  for (const Group& g : groups) {
    if (g.start >= depth) break;
    if (g.start + g.size <= depth)
      hits += static_cast<double>(g.relevant);
    else
      hits += static_cast<double>(g.relevant) * static_cast<double>(depth - g.start) / static_cast<double>(g.size);
  }
  return hits;
}

double log_binomial(std::size_t n, std::size_t k) {
  return std::lgamma(static_cast<double>(n) + 1) - std::lgamma(static_cast<double>(k) + 1) -
         std::lgamma(static_cast<double>(n - k) + 1);
}

QueryMetrics score_query(const RetrievalInput& in, std::size_t q, std::size_t relevant,
                         const std::vector<std::size_t>& recall_ranks) {
  QueryMetrics m;
  m.query = q;
  m.relevant = relevant;
  const std::size_t total = in.n - 1;  // N
  const std::vector<Group> groups = groups_of(in, q, ranking_unchecked(in, q));
  const double R = static_cast<double>(relevant);

  // The k-th relevant item: its expected rank and its expected precision k / r_k. It is the j-th
  // of the group's r relevant items, whose place t among the group's g follows the order
  // statistic P(t) = C(t-1, j-1) C(g-t, r-j) / C(g, r).
  m.relevant_ranks.reserve(relevant);
  m.precision.reserve(relevant);
  double dcg = 0;
  const auto gain = [](std::size_t rank) { return rank == 1 ? 1.0 : 1.0 / std::log2(static_cast<double>(rank)); };
  for (const Group& g : groups) {
    if (g.relevant == 0) continue;
    const std::size_t before = m.precision.size();
    if (g.relevant == g.size) {  // no uncertainty: the ranks are the group's places
      for (std::size_t j = 1; j <= g.size; ++j) {
        m.relevant_ranks.push_back(static_cast<double>(g.start + j));
        m.precision.push_back(static_cast<double>(before + j) / static_cast<double>(g.start + j));
        dcg += gain(g.start + j);
      }
      continue;
    }
    const double share = static_cast<double>(g.relevant) / static_cast<double>(g.size);
    for (std::size_t t = 1; t <= g.size; ++t) dcg += share * gain(g.start + t);
    const double all = log_binomial(g.size, g.relevant);
    for (std::size_t j = 1; j <= g.relevant; ++j) {
      const std::size_t k = before + j;
      m.relevant_ranks.push_back(static_cast<double>(g.start) + static_cast<double>(j) *
                                                                    static_cast<double>(g.size + 1) /
                                                                    static_cast<double>(g.relevant + 1));
      // P(t + 1) / P(t) = t / (t - j + 1) * (g - t - r + j) / (g - t), from P(j) = C(g-j, r-j) / C(g, r);
      // in logarithms when P(j) is below the double range (groups of thousands).
      const double g_ = static_cast<double>(g.size), r_ = static_cast<double>(g.relevant), j_ = static_cast<double>(j);
      double log_p = log_binomial(g.size - j, g.relevant - j) - all, p = std::exp(log_p);
      const bool in_logs = log_p < -700;
      double precision = 0;
      for (std::size_t t = j; t <= g.size - g.relevant + j; ++t) {
        const double t_ = static_cast<double>(t);
        precision += (in_logs ? std::exp(log_p) : p) * static_cast<double>(k) / static_cast<double>(g.start + t);
        if (t == g.size - g.relevant + j) break;
        const double ratio = t_ / (t_ - j_ + 1) * (g_ - t_ - r_ + j_) / (g_ - t_);
        if (in_logs)
          log_p += std::log(ratio);
        else
          p *= ratio;
      }
      m.precision.push_back(precision);
    }
  }

  m.nn = hits_within(groups, 1);
  m.first_tier = hits_within(groups, relevant) / R;
  m.second_tier = hits_within(groups, std::min(2 * relevant, total)) / R;
  const std::size_t depth = std::min(kEMeasureDepth, total);
  m.e_measure = 2.0 * hits_within(groups, depth) / static_cast<double>(depth + relevant);

  double ideal = 0;
  for (std::size_t k = 0; k < relevant; ++k) ideal += gain(k + 1);
  m.dcg = dcg / ideal;

  // Interpolated precision at recall level k/R is the best (expected) precision at any level >= k/R.
  std::vector<double> best_from(relevant);
  double best = 0;
  for (std::size_t k = relevant; k-- > 0;) best_from[k] = best = std::max(best, m.precision[k]);
  m.pr_area = std::accumulate(best_from.begin(), best_from.end(), 0.0) / R;
  m.precision_11.resize(11);
  for (std::size_t j = 0; j <= 10; ++j) {
    // First k (1-based) with k/R >= j/10, in integers to avoid 0.3 * 10 > 3 rounding.
    const std::size_t k = std::max<std::size_t>(1, (j * relevant + 9) / 10);
    m.precision_11[j] = best_from[k - 1];
  }

  for (std::size_t depth_n : recall_ranks) m.recall_at.push_back(hits_within(groups, std::min(depth_n, total)) / R);

  const auto& r = m.relevant_ranks;
  m.average_rank = std::accumulate(r.begin(), r.end(), 0.0) / R;
  m.last_place = total == relevant ? 1.0 : 1.0 - (r.back() - R) / static_cast<double>(total - relevant);
  return m;
}

// A recall level k/R kept as a reduced fraction so that equal levels of different class sizes
// merge exactly and ceil(level * R') is computed in integers.
struct Level {
  std::size_t num, den;
};

// The mean of one quantity over the queries, summed in increasing order of value: the result then
// depends only on the multiset of per-query values, not on the order of the models (that of the
// class file). Summed in query order, two orders of the same collection gave scores one ulp apart,
// which flipped the sweep's selection between two descriptors that tie exactly.
template <typename Value>
double mean_of(const std::vector<const QueryMetrics*>& qs, Value value, std::vector<double>& scratch) {
  scratch.clear();
  for (const QueryMetrics* q : qs) scratch.push_back(value(*q));
  std::sort(scratch.begin(), scratch.end());
  double sum = 0;
  for (double v : scratch) sum += v;
  return sum / static_cast<double>(qs.size());
}

RetrievalScores average(const std::vector<const QueryMetrics*>& qs, std::size_t skipped,
                        const std::vector<std::size_t>& recall_ranks) {
  RetrievalScores s;
  s.queries = qs.size();
  s.skipped = skipped;
  s.recall_at_ranks = recall_ranks;
  s.precision_11.assign(11, 0.0);
  s.recall_at.assign(recall_ranks.size(), 0.0);
  if (qs.empty()) return s;

  std::vector<double> scratch;
  scratch.reserve(qs.size());
  s.nn = mean_of(
      qs, [](const QueryMetrics& q) { return q.nn; }, scratch);
  s.first_tier = mean_of(
      qs, [](const QueryMetrics& q) { return q.first_tier; }, scratch);
  s.second_tier = mean_of(
      qs, [](const QueryMetrics& q) { return q.second_tier; }, scratch);
  s.e_measure = mean_of(
      qs, [](const QueryMetrics& q) { return q.e_measure; }, scratch);
  s.dcg = mean_of(
      qs, [](const QueryMetrics& q) { return q.dcg; }, scratch);
  s.pr_area = mean_of(
      qs, [](const QueryMetrics& q) { return q.pr_area; }, scratch);
  s.average_rank = mean_of(
      qs, [](const QueryMetrics& q) { return q.average_rank; }, scratch);
  s.last_place = mean_of(
      qs, [](const QueryMetrics& q) { return q.last_place; }, scratch);
  for (std::size_t j = 0; j < 11; ++j)
    s.precision_11[j] = mean_of(
        qs, [j](const QueryMetrics& q) { return q.precision_11[j]; }, scratch);
  for (std::size_t i = 0; i < recall_ranks.size(); ++i)
    s.recall_at[i] = mean_of(
        qs, [i](const QueryMetrics& q) { return q.recall_at[i]; }, scratch);

  std::vector<Level> levels;
  for (const QueryMetrics* q : qs)
    for (std::size_t k = 1; k <= q->relevant; ++k) {
      const std::size_t g = std::gcd(k, q->relevant);
      levels.push_back({k / g, q->relevant / g});
    }
  std::sort(levels.begin(), levels.end(), [](const Level& a, const Level& b) { return a.num * b.den < b.num * a.den; });
  levels.erase(std::unique(levels.begin(), levels.end(),
                           [](const Level& a, const Level& b) { return a.num == b.num && a.den == b.den; }),
               levels.end());
  s.pr_curve.reserve(levels.size());
  for (const Level& level : levels) {
    const double mean = mean_of(
        qs,
        [&](const QueryMetrics& q) {
          const std::size_t k = (level.num * q.relevant + level.den - 1) / level.den;  // ceil
          return q.precision[k - 1];
        },
        scratch);
    s.pr_curve.emplace_back(static_cast<double>(level.num) / static_cast<double>(level.den), mean);
  }
  return s;
}

}  // namespace

std::vector<std::size_t> default_recall_ranks() {
  std::vector<std::size_t> ranks;
  for (std::size_t r = 10; r <= 120; r += 10) ranks.push_back(r);
  return ranks;
}

std::vector<std::size_t> ranking(const RetrievalInput& input, std::size_t query) {
  check_shape(input);
  if (query >= input.n)
    throw DataError("retrieval: query " + std::to_string(query) + " is out of range; the collection has " +
                    std::to_string(input.n) + " models");
  check_row(input, query);
  return ranking_unchecked(input, query);
}

QueryMetrics evaluate_query(const RetrievalInput& input, std::size_t query,
                            const std::vector<std::size_t>& recall_ranks) {
  check_shape(input);
  const auto ranks = checked_ranks(recall_ranks);
  if (query >= input.n)
    throw DataError("retrieval: query " + std::to_string(query) + " is out of range; the collection has " +
                    std::to_string(input.n) + " models");
  const int label = input.labels[query];
  if (label < 0)
    throw DataError("retrieval: model " + std::to_string(query) + " is a distractor (class -1) and cannot be a query");
  check_row(input, query);
  const std::size_t size = class_sizes(input, class_count(input))[static_cast<std::size_t>(label)];
  if (size < 2)
    throw DataError("retrieval: model " + std::to_string(query) + " is the only member of class " +
                    std::to_string(label) + ", so it has no relevant items to retrieve");
  return score_query(input, query, size - 1, ranks);
}

RetrievalMetrics evaluate_retrieval(const RetrievalInput& input, const std::vector<std::size_t>& recall_ranks) {
  check_shape(input);
  const auto ranks = checked_ranks(recall_ranks);
  check_matrix(input);
  const std::size_t classes = class_count(input);
  const auto sizes = class_sizes(input, classes);

  std::vector<QueryMetrics> scored;
  std::vector<std::size_t> skipped_in(classes, 0);
  for (std::size_t q = 0; q < input.n; ++q) {
    if (!is_query(input, q)) continue;
    const auto c = static_cast<std::size_t>(input.labels[q]);
    if (sizes[c] < 2) {
      ++skipped_in[c];
      continue;
    }
    scored.push_back(score_query(input, q, sizes[c] - 1, ranks));
  }
  const std::size_t skipped = std::accumulate(skipped_in.begin(), skipped_in.end(), std::size_t{0});
  if (scored.empty())
    throw DataError("retrieval: none of the " + std::to_string(input.n) +
                    " models is a query with another member of its class (" + std::to_string(skipped) +
                    " single-member queries skipped); label at least two models alike");

  std::vector<const QueryMetrics*> all;
  std::vector<std::vector<const QueryMetrics*>> by_class(classes);
  for (const QueryMetrics& q : scored) {
    all.push_back(&q);
    by_class[static_cast<std::size_t>(input.labels[q.query])].push_back(&q);
  }
  RetrievalMetrics metrics;
  static_cast<RetrievalScores&>(metrics) = average(all, skipped, ranks);
  metrics.per_class.reserve(classes);
  for (std::size_t c = 0; c < classes; ++c) metrics.per_class.push_back(average(by_class[c], skipped_in[c], ranks));
  metrics.per_query.reserve(scored.size());
  for (const QueryMetrics& q : scored)
    metrics.per_query.push_back(
        {q.query, q.nn, q.first_tier, q.second_tier, q.e_measure, q.dcg, q.pr_area, q.average_rank, q.last_place});
  return metrics;
}

RetrievalScores average_queries(const std::vector<QueryMetrics>& queries,
                                const std::vector<std::size_t>& recall_ranks) {
  const auto ranks = checked_ranks(recall_ranks);
  std::vector<const QueryMetrics*> all;
  for (const QueryMetrics& q : queries) {
    if (q.recall_at.size() != ranks.size())
      throw DataError("retrieval: a query was scored with " + std::to_string(q.recall_at.size()) +
                      " recall ranks, not the " + std::to_string(ranks.size()) + " asked for");
    all.push_back(&q);
  }
  return average(all, 0, ranks);
}

}  // namespace sfx
