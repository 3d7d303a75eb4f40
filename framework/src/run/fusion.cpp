// Fused descriptors (beyond the paper, its §8.2: "how to automatically choose and combine the
// descriptors"). Each member's matrix over the models every member has is normalised (per-query
// ranks, row z-scores or the mean training distance), and the normalised matrices are summed with
// weights: equal, or learned on the sweep's training set. Learned weights are w_j ∝ s_j^p, s_j the
// member's training score, with p in {1, 2, 4, 8} chosen on the training set and kept only when it
// beats equal weights by more than two standard errors of the per-query difference: two models
// per class (one relevant item per query) cannot tell finer weightings apart, and a weighting the
// training set cannot tell from equal weights is not worth its risk on the test set.
#include <algorithm>
#include <cmath>
#include <numeric>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <sfx/core/text.hpp>
#include <sfx/retrieval/metrics.hpp>

#include "stages.hpp"

namespace sfx::detail {

namespace {

using Matrix = std::vector<double>;  // c x c, row-major

// Each row's entries replaced by their ranks among the row's other entries (1 = nearest; equal
// values, +inf among them, share their mean rank), divided by c - 1; then symmetrised.
Matrix rank_normalized(const Matrix& d, std::size_t c) {
  Matrix r(c * c, 0.0);
  std::vector<std::size_t> order;
  for (std::size_t a = 0; a < c; ++a) {
    order.clear();
    for (std::size_t b = 0; b < c; ++b)
      if (b != a) order.push_back(b);
    const double* row = &d[a * c];
    std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return row[x] < row[y]; });
    for (std::size_t k = 0; k < order.size();) {
      std::size_t e = k + 1;
      while (e < order.size() && row[order[e]] == row[order[k]]) ++e;
      const double mean_rank = 0.5 * static_cast<double>(k + 1 + e);  // ranks k+1 .. e
      for (std::size_t t = k; t < e; ++t) r[a * c + order[t]] = mean_rank / static_cast<double>(c - 1);
      k = e;
    }
  }
  Matrix s(c * c, 0.0);
  for (std::size_t a = 0; a < c; ++a)
    for (std::size_t b = 0; b < c; ++b) s[a * c + b] = a == b ? 0.0 : 0.5 * (r[a * c + b] + r[b * c + a]);
  return s;
}

// Each row's finite off-diagonal entries standardised (a constant row gives 0); +inf becomes one
// more than the row's largest value; then symmetrised and shifted to be >= 0 off the diagonal.
Matrix zscore_normalized(const Matrix& d, std::size_t c) {
  Matrix z(c * c, 0.0);
  for (std::size_t a = 0; a < c; ++a) {
    double sum = 0, sq = 0;
    std::size_t cnt = 0;
    for (std::size_t b = 0; b < c; ++b)
      if (b != a && std::isfinite(d[a * c + b])) sum += d[a * c + b], sq += d[a * c + b] * d[a * c + b], ++cnt;
    const double mean = cnt ? sum / static_cast<double>(cnt) : 0.0;
    const double var = cnt ? std::max(0.0, sq / static_cast<double>(cnt) - mean * mean) : 0.0;
    const double sd = std::sqrt(var);
    double top = 0;
    for (std::size_t b = 0; b < c; ++b) {
      const double v = d[a * c + b];
      if (b == a || !std::isfinite(v)) continue;
      z[a * c + b] = sd > 0 ? (v - mean) / sd : 0.0;
      top = std::max(top, z[a * c + b]);
    }
    for (std::size_t b = 0; b < c; ++b)
      if (b != a && !std::isfinite(d[a * c + b])) z[a * c + b] = top + 1;
  }
  Matrix s(c * c, 0.0);
  double low = 0;
  for (std::size_t a = 0; a < c; ++a)
    for (std::size_t b = 0; b < c; ++b)
      if (a != b) low = std::min(low, s[a * c + b] = 0.5 * (z[a * c + b] + z[b * c + a]));
  for (std::size_t a = 0; a < c; ++a)
    for (std::size_t b = 0; b < c; ++b)
      if (a != b) s[a * c + b] -= low;  // distances are >= 0
  return s;
}

// Divided by the mean finite distance between the `scale_rows` models (as sweep.combine did).
Matrix mean_normalized(const Matrix& d, std::size_t c, const std::vector<std::size_t>& scale_rows) {
  double sum = 0;
  std::size_t cnt = 0;
  for (std::size_t a : scale_rows)
    for (std::size_t b : scale_rows)
      if (a != b && std::isfinite(d[a * c + b])) sum += d[a * c + b], ++cnt;
  const double scale = (cnt && sum > 0) ? sum / static_cast<double>(cnt) : 1.0;
  Matrix s(d);
  for (double& v : s) v /= scale;
  return s;
}

// The members of a fusion: descriptor indices into `descriptors`.
std::vector<std::size_t> fusion_members(const FusionConfig& f, const std::vector<DescriptorResult>& descriptors,
                                        const SweepResult& sweep) {
  std::vector<std::size_t> out;
  if (f.members == FusionConfig::Members::top) {
    for (std::size_t k = 0; k < sweep.ranking.size() && k < f.top; ++k)
      for (std::size_t d = 0; d < descriptors.size(); ++d)
        if (descriptors[d].descriptor.id() == sweep.ranking[k].descriptor) out.push_back(d);
    return out;
  }
  for (std::size_t d = 0; d < descriptors.size(); ++d) {
    const auto& de = descriptors[d].descriptor;
    if (!descriptors[d].evaluated || !de.fusion.empty()) continue;
    bool take = f.members == FusionConfig::Members::all ||
                (f.members == FusionConfig::Members::size_functions && de.is_size_function());
    if (f.members == FusionConfig::Members::list)
      for (const auto& pattern : f.member_ids) take |= glob_match(pattern, de.id());
    if (take) out.push_back(d);
  }
  return out;
}

// The models every member has (sorted dataset indices).
std::vector<std::size_t> common_models(const std::vector<DescriptorResult>& descriptors,
                                       const std::vector<std::size_t>& members) {
  std::vector<std::size_t> common = descriptors[members.front()].models;
  for (std::size_t d : members) {
    std::vector<std::size_t> kept;
    std::set_intersection(common.begin(), common.end(), descriptors[d].models.begin(), descriptors[d].models.end(),
                          std::back_inserter(kept));
    common.swap(kept);
  }
  return common;
}

// Positions in `common` of the models of `set` that are in it.
std::vector<std::size_t> positions_among(const std::vector<std::size_t>& common, const std::vector<std::size_t>& set) {
  std::vector<std::size_t> pos;
  for (std::size_t a = 0; a < common.size(); ++a)
    if (std::binary_search(set.begin(), set.end(), common[a])) pos.push_back(a);
  return pos;
}

struct Fuser {
  std::size_t count = 0;
  std::vector<Matrix> normalized;  // per member
  std::vector<int> labels;         // per common model

  DistanceMatrix mix(const std::vector<double>& w) const {
    DistanceMatrix m;
    m.count = count;
    m.values.assign(count * count, 0.0);
    for (std::size_t j = 0; j < normalized.size(); ++j)
      if (w[j] > 0)
        for (std::size_t e = 0; e < count * count; ++e) m.values[e] += w[j] * normalized[j][e];
    return m;
  }
};

// A member's training score, oriented so that higher is better.
double merit(const Metric& criterion, double v) {
  return criterion.lower_is_better ? 1.0 / std::max(v, 1e-9) : std::max(v, 0.0);
}

// The per-query criterion values of a fused matrix on the training positions, oriented.
std::vector<double> training_values(const Experiment& ex, const Fuser& fuser, const std::vector<double>& w,
                                    const std::vector<std::size_t>& train, const Metric& criterion) {
  const RetrievalMetrics m = evaluate_subset(fuser.mix(w), fuser.labels, train, ex.evaluation);
  std::vector<double> out;
  for (const auto& q : m.per_query)
    out.push_back(criterion.lower_is_better ? -(q.*criterion.query) : q.*criterion.query);
  return out;
}

struct Choice {
  std::vector<double> weights;
  std::string how;
};

Choice learn_weights(const Experiment& ex, const Fuser& fuser, const std::vector<std::size_t>& train,
                     const Metric& criterion) {
  const std::size_t k = fuser.normalized.size();
  const std::vector<double> equal(k, 1.0 / static_cast<double>(k));
  std::vector<double> scores(k);
  for (std::size_t j = 0; j < k; ++j) {
    DistanceMatrix one;
    one.count = fuser.count;
    one.values = fuser.normalized[j];
    scores[j] = merit(criterion, criterion.value(evaluate_subset(one, fuser.labels, train, ex.evaluation)));
  }
  const std::vector<double> base = training_values(ex, fuser, equal, train, criterion);
  Choice best{equal, ""};
  double best_gain = 0, best_se = 0;
  int best_p = 0;
  for (int p : {1, 2, 4, 8}) {
    std::vector<double> w(k);
    double total = 0;
    for (std::size_t j = 0; j < k; ++j) total += w[j] = std::pow(scores[j], p);
    if (!(total > 0)) continue;
    for (double& x : w) x /= total;
    const std::vector<double> v = training_values(ex, fuser, w, train, criterion);
    const std::size_t nq = std::min(v.size(), base.size());
    if (nq < 2) continue;
    double mean = 0, sq = 0;
    for (std::size_t q = 0; q < nq; ++q) mean += v[q] - base[q];
    mean /= static_cast<double>(nq);
    for (std::size_t q = 0; q < nq; ++q) sq += (v[q] - base[q] - mean) * (v[q] - base[q] - mean);
    const double se = std::sqrt(sq / static_cast<double>(nq - 1) / static_cast<double>(nq));
    if (mean > best_gain) best_gain = mean, best_se = se, best_p = p, best.weights = w;
  }
  char buf[160];
  if (best_p == 0) {
    best.weights = equal;
    best.how = "equal (no score^p weighting beat equal weights on the training set)";
  } else if (!(best_gain > 2 * best_se)) {
    std::snprintf(buf, sizeof buf, "equal (score^%d gained %.4g ± %.2g per training query: within 2 standard errors)",
                  best_p, best_gain, best_se);
    best.weights = equal;
    best.how = buf;
  } else {
    std::snprintf(buf, sizeof buf, "score^%d (training %s %+.4g ± %.2g per query over equal weights)", best_p,
                  criterion.name, best_gain, best_se);
    best.how = buf;
  }
  return best;
}

// Fuses and scores one fusion; false when it has fewer than two members (warned).
bool fuse(const Experiment& ex, const Dataset& ds, const FusionConfig& f,
          const std::vector<DescriptorResult>& descriptors, const SweepResult& sweep, int threads, const RunLog& log,
          FusionResult& out, DescriptorResult& res) {
  const std::vector<std::size_t> members = fusion_members(f, descriptors, sweep);
  if (members.size() < 2) {
    log.warn("sfx: warning: fusion '" + f.name + "' has " + std::to_string(members.size()) +
             " evaluated member(s); a fusion needs two or more, so it is left out");
    return false;
  }
  const std::vector<std::size_t> common = common_models(descriptors, members);
  const std::vector<std::size_t> train = positions_among(common, sweep.training_models);
  const std::vector<std::size_t> test = positions_among(common, sweep.test_models);
  std::vector<std::size_t> scale_rows = sweep.enabled && sweep.held_out ? train : std::vector<std::size_t>{};
  if (scale_rows.empty()) scale_rows.resize(common.size()), std::iota(scale_rows.begin(), scale_rows.end(), 0);
  Fuser fuser;
  fuser.count = common.size();
  fuser.normalized.resize(members.size());
  for (std::size_t m : common) fuser.labels.push_back(ds.models[m].label);
  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(std::size_t{0}, members.size(), [&](std::size_t j) {
      const DescriptorResult& part = descriptors[members[j]];
      const auto pos = positions_in(part, common);
      const std::size_t c = common.size();
      Matrix d(c * c);
      for (std::size_t a = 0; a < c; ++a)
        for (std::size_t b = 0; b < c; ++b) d[a * c + b] = part.matrix(pos[a], pos[b]);
      switch (f.normalize) {
        case FusionConfig::Normalize::rank:
          fuser.normalized[j] = rank_normalized(d, c);
          break;
        case FusionConfig::Normalize::zscore:
          fuser.normalized[j] = zscore_normalized(d, c);
          break;
        case FusionConfig::Normalize::mean:
          fuser.normalized[j] = mean_normalized(d, c, scale_rows);
          break;
      }
    });
  });
  const Metric& criterion = metric_named(sweep.enabled ? sweep.criterion : ex.sweep.criterion);
  Choice choice{std::vector<double>(members.size(), 1.0 / static_cast<double>(members.size())), "equal"};
  if (f.weights == FusionConfig::Weights::learned) choice = learn_weights(ex, fuser, train, criterion);
  out.id = f.name;
  for (std::size_t d : members) out.members.push_back(descriptors[d].descriptor.id());
  out.weights = choice.weights;
  out.normalize = to_string(f.normalize);
  out.weighting = to_string(f.weights);
  out.weights_chosen = choice.how;
  res.descriptor.fusion = f.name;
  res.models = common;
  res.matrix = fuser.mix(choice.weights);
  std::vector<std::size_t> all(common.size());
  std::iota(all.begin(), all.end(), 0);
  res.metrics = evaluate_subset(res.matrix, fuser.labels, all, ex.evaluation);
  if (sweep.enabled && !train.empty() && !test.empty()) {
    out.tested = true;
    out.training = evaluate_subset(res.matrix, fuser.labels, train, ex.evaluation);
    out.test = evaluate_subset(res.matrix, fuser.labels, test, ex.evaluation);
  }
  return true;
}

}  // namespace

FusedDescriptors run_fusions(const Experiment& ex, const Dataset& ds, const std::vector<DescriptorResult>& descriptors,
                             const SweepResult& sweep, int threads, const RunLog& log) {
  FusedDescriptors out;
  for (const FusionConfig& f : ex.fusions) {
    FusionResult fr;
    DescriptorResult res;
    try {
      if (!fuse(ex, ds, f, descriptors, sweep, threads, log, fr, res)) continue;
    } catch (const DataError& e) {
      log.warn("sfx: warning: fusion '" + f.name + "' cannot be scored: " + std::string(e.what()) + "; it is left out");
      continue;
    }
    out.fusions.push_back(std::move(fr));
    out.descriptors.push_back(std::move(res));
  }
  return out;
}

}  // namespace sfx::detail
