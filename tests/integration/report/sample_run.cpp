#include "sample_run.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <sfx/persistence/distances.hpp>
#include <sfx/retrieval/retrieval.hpp>

#include <sfx/retrieval/metrics.hpp>

#include "run/outputs.hpp"

namespace sfx::testing {

namespace {

// Deterministic noise in [-1, 1].
double wobble(std::size_t a, std::size_t b, std::size_t c) {
  return std::sin(12.9898 * static_cast<double>(a) + 78.233 * static_cast<double>(b) + 37.719 * static_cast<double>(c));
}

// Class c's pattern: c + 2 cornerpoints on a staircase, one of them of multiplicity 2 for class 1.
SizeFunction pattern(int label, std::size_t model, std::size_t descriptor, double noise) {
  SizeFunction sf;
  const std::size_t points = label < 0 ? 3 : static_cast<std::size_t>(label) + 2;
  for (std::size_t p = 0; p < points; ++p) {
    const double x = 0.1 * static_cast<double>(p) + 0.05 * label + noise * 0.04 * wobble(model, descriptor, p);
    const double gap =
        (0.15 + 0.12 * static_cast<double>(label + 1)) * std::exp(0.1 * noise * wobble(descriptor, model, p + 7));
    const double y = x + gap;
    sf.cornerpoints.push_back({x, y, static_cast<std::uint32_t>(label == 1 && p == 0 ? 2 : 1)});
  }
  std::sort(sf.cornerpoints.begin(), sf.cornerpoints.end(),
            [](const Cornerpoint& a, const Cornerpoint& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  sf.cornerlines.push_back({-0.05 + noise * 0.01 * wobble(model, model, descriptor), 1});
  return sf;
}

RetrievalMetrics evaluate_on(const DistanceMatrix& m, const std::vector<int>& labels,
                             const std::vector<std::size_t>& subset, const std::vector<std::size_t>& ranks) {
  const std::size_t n = subset.size();
  std::vector<double> d(n * n);
  RetrievalInput in;
  in.n = n;
  for (std::size_t a = 0; a < n; ++a) {
    in.labels.push_back(labels[subset[a]]);
    for (std::size_t b = 0; b < n; ++b) d[a * n + b] = m(subset[a], subset[b]);
  }
  in.distances = d.data();
  return evaluate_retrieval(in, ranks);
}

}  // namespace

SampleRun make_sample_run(bool sweep, std::size_t per_class, std::size_t descriptors) {
  SampleRun s;
  Experiment& ex = s.experiment;
  ex.name = "report sample <demo> & friends";
  ex.path = "/configs/report-sample.yaml";
  RunResult& r = s.run;
  Dataset& ds = r.dataset;
  ds.root = "/data/sample";
  ds.class_names = {"sphere", "torus", "hand</script><b>", "chair & table"};
  for (int c = 0; c < 4; ++c)
    for (std::size_t k = 0; k < per_class; ++k)
      ds.models.push_back({"c" + std::to_string(c) + "/m" + std::to_string(k) + ".off", "", c, ""});
  ds.models.push_back({"extra/distractor.off", "", -1, "chair"});
  ds.models.push_back({"extra/broken.off", "", 0, ""});
  const std::size_t broken = ds.models.size() - 1;
  r.failures.push_back(
      {ds.models[broken].name, "load", "", "extra/broken.off: face 12 refers to vertex 99 of 40", "", "", ""});
  r.failures.push_back({ds.models[0].name, "measuring", "rmin on f2", "measuring plugin 'radius-min' returned NaN",
                        "rmin", "radius-min", "f2"});

  std::vector<std::size_t> ok;
  for (std::size_t i = 0; i < ds.models.size(); ++i)
    if (i != broken) ok.push_back(i);
  const std::vector<std::size_t> ranks = {5, 10, 15, 20};
  struct Spec {
    std::string mapping, measuring, distance;
    double noise;
  };
  std::vector<Spec> specs = {{"f1", "area", "match", 1.0}, {"f2", "rmin", "match", 3.0}, {"f3", "rmin", "match", 8.0}};
  if (descriptors > 3) {
    // mappings x measurings x {match, w1} >= descriptors, filled in that order.
    specs.clear();
    const std::size_t side = static_cast<std::size_t>(std::ceil(std::sqrt(static_cast<double>(descriptors) / 2.0)));
    for (std::size_t k = 0; specs.size() < descriptors; ++k) {
      const std::size_t dist = k / (side * side), mapping = (k / side) % side, measuring = k % side;
      specs.push_back({"m" + std::to_string(mapping), "q" + std::to_string(measuring), dist ? "w1" : "match",
                       0.5 + 0.2 * static_cast<double>(mapping + 2 * measuring) + 0.5 * static_cast<double>(dist)});
    }
  }
  for (std::size_t d = 0; d < specs.size(); ++d) {
    DescriptorResult res;
    res.descriptor = {specs[d].mapping, specs[d].measuring, specs[d].distance, "", ""};
    ex.descriptors.push_back(res.descriptor);
    res.models = ok;
    for (std::size_t i : ok) {
      SizeFunction sf = pattern(ds.models[i].label, i, d, specs[d].noise);
      if (i == 3 && d == 0) sf.cornerlines.push_back({0.5, 1});  // two components: +inf to every other model
      res.size_functions.push_back(sf);
    }
    if (specs[d].distance == "w1")
      res.matrix = distance_matrix(
          res.size_functions,
          [](const SizeFunction& a, const SizeFunction& b) { return wasserstein_distance(a, b, 1); }, 1);
    else
      res.matrix = distance_matrix(res.size_functions, matching_distance, 1);
    std::vector<int> labels;
    for (std::size_t i : ok) labels.push_back(ds.models[i].label);
    std::vector<std::size_t> all(ok.size());
    std::iota(all.begin(), all.end(), 0);
    res.metrics = evaluate_on(res.matrix, labels, all, ranks);
    r.descriptors.push_back(std::move(res));
  }
  r.computed = specs.size() * ok.size() - 5;
  r.cached = 5;
  r.stage_seconds = {{"load", 0.42}, {"mapping", 3.5}, {"distances", 0.25}, {"evaluation", 0.05}, {"total", 4.6}};
  r.exit_code = 3;

  if (sweep) {
    SweepResult& sw = r.sweep;
    sw.enabled = true;
    sw.criterion = "pr_area";
    std::vector<int> labels;
    for (std::size_t i : ok) labels.push_back(ds.models[i].label);
    std::vector<std::size_t> train_pos, test_pos;  // positions in `ok`
    for (std::size_t a = 0; a < ok.size(); ++a) {
      const std::size_t i = ok[a];
      const bool train = ds.models[i].label >= 0 && i % per_class < 2;
      (train ? train_pos : test_pos).push_back(a);
      (train ? sw.training_models : sw.test_models).push_back(i);
    }
    for (const auto& res : r.descriptors) {
      SweepEntry e;
      e.descriptor = res.descriptor.id();
      e.training = evaluate_on(res.matrix, labels, train_pos, ranks);
      e.test = evaluate_on(res.matrix, labels, test_pos, ranks);
      e.training_score = metric_named(sw.criterion).value(e.training);
      sw.ranking.push_back(e);
    }
    std::stable_sort(sw.ranking.begin(), sw.ranking.end(), [&](const SweepEntry& a, const SweepEntry& b) {
      return metric_named(sw.criterion).better(a.training_score, b.training_score);
    });
    // A fusion of the first two, 0.6/0.4, as the fusion stage reports one.
    FusionResult f;
    f.id = "combined";
    f.members = {sw.ranking[0].descriptor, sw.ranking[1].descriptor};
    f.weights = {0.6, 0.4};
    f.normalize = "mean";
    f.weighting = "learned";
    f.weights_chosen = "score^2 (training pr_area +0.05 ± 0.01 per query over equal weights)";
    const auto find = [&](const std::string& id) {
      return std::find_if(r.descriptors.begin(), r.descriptors.end(),
                          [&](const DescriptorResult& d) { return d.descriptor.id() == id; });
    };
    const DistanceMatrix& m0 = find(f.members[0])->matrix;
    const DistanceMatrix& m1 = find(f.members[1])->matrix;
    DistanceMatrix mixed;
    mixed.count = m0.count;
    for (std::size_t e = 0; e < m0.values.size(); ++e) mixed.values.push_back(0.6 * m0.values[e] + 0.4 * m1.values[e]);
    f.tested = true;
    f.training = evaluate_on(mixed, labels, train_pos, ranks);
    f.test = evaluate_on(mixed, labels, test_pos, ranks);
    r.fusions.push_back(f);
    if (descriptors > 3) {
      // Equal weights of the best four, as a fused descriptor of its own (kind fusion).
      FusionResult g;
      g.id = "best-four";
      g.normalize = "mean";
      g.weighting = "equal";
      g.weights_chosen = "equal";
      DistanceMatrix sum;
      sum.count = m0.count;
      sum.values.assign(m0.values.size(), 0.0);
      for (std::size_t k = 0; k < 4; ++k) {
        g.members.push_back(sw.ranking[k].descriptor);
        g.weights.push_back(0.25);
        const DistanceMatrix& m = find(g.members.back())->matrix;
        for (std::size_t e = 0; e < sum.values.size(); ++e) sum.values[e] += 0.25 * m.values[e];
      }
      g.tested = true;
      g.training = evaluate_on(sum, labels, train_pos, ranks);
      g.test = evaluate_on(sum, labels, test_pos, ranks);
      r.fusions.push_back(g);
      DescriptorResult fused;
      fused.descriptor = {"", "", "", "", g.id};
      ex.descriptors.push_back(fused.descriptor);
      fused.models = ok;
      fused.matrix = sum;
      std::vector<std::size_t> every(ok.size());
      std::iota(every.begin(), every.end(), 0);
      fused.metrics = evaluate_on(sum, labels, every, ranks);
      r.descriptors.push_back(std::move(fused));
    }
  }
  s.results = detail::results_json(ex, r, {});
  return s;
}

}  // namespace sfx::testing
