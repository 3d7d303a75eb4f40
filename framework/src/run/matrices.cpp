// Stage 4 of `sfx run`: per descriptor, the distance matrix of its models' size functions and its
// retrieval scores over all of them.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <numeric>
#include <optional>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <sfx/cache/cache.hpp>
#include <sfx/persistence/distances.hpp>

#include "stages.hpp"

namespace sfx::detail {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// A distance is checked like every plugin output: NaN or a negative value would silently corrupt
// every ranking, so the run stops with the plugin and the descriptor named.
DistanceMatrix checked_matrix(const DescriptorResult& res, const Distance& dist, const std::string& plugin,
                              int threads) {
  auto evaluate = [&](const SizeFunction& a, const SizeFunction& b) {
    double v = 0;
    try {
      v = dist.evaluate(a, b);
    } catch (const std::exception& e) {
      throw PluginError("distance plugin '" + plugin + "' failed: " + e.what());
    } catch (...) {
      throw PluginError("distance plugin '" + plugin + "' threw an exception that is not a std::exception");
    }
    if (std::isnan(v) || v < 0)
      throw PluginError("distance plugin '" + plugin + "' returned " + std::to_string(v) +
                        "; a distance must be >= 0 or +inf (incomparable)");
    return v;
  };
  try {
    return distance_matrix(res.size_functions, evaluate, threads);
  } catch (const std::exception& e) {
    throw PluginError("descriptor " + res.descriptor.id() + ": " + e.what());
  }
}

// A shape descriptor's matrix: its own distance between feature vectors, checked as above.
DistanceMatrix feature_matrix(const std::vector<const std::vector<double>*>& features, const ShapeDescriptor& shape,
                              const std::string& id, const std::string& plugin, int threads) {
  const std::size_t n = features.size();
  DistanceMatrix m;
  m.count = n;
  m.values.assign(n * n, 0.0);
  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(std::size_t{0}, n, [&](std::size_t a) {
      for (std::size_t b = a + 1; b < n; ++b) {
        double v = 0;
        try {
          v = shape.distance(*features[a], *features[b]);
        } catch (const std::exception& e) {
          throw PluginError("descriptor " + id + ": descriptor plugin '" + plugin + "' failed: " + e.what());
        } catch (...) {
          throw PluginError("descriptor " + id + ": descriptor plugin '" + plugin +
                            "' threw an exception that is not a std::exception");
        }
        if (std::isnan(v) || v < 0)
          throw PluginError("descriptor " + id + ": descriptor plugin '" + plugin + "' returned the distance " +
                            std::to_string(v) + "; a distance must be >= 0 or +inf (incomparable)");
        m.values[a * n + b] = m.values[b * n + a] = v;
      }
    });
  });
  return m;
}

// The strict upper triangle, as raw doubles: the matrices are symmetric with a zero diagonal.
std::string encode_matrix(const DistanceMatrix& m) {
  std::string out;
  out.reserve(m.count * (m.count - (m.count ? 1 : 0)) / 2 * sizeof(double));
  for (std::size_t a = 0; a < m.count; ++a)
    out.append(reinterpret_cast<const char*>(&m.values[a * m.count + a + 1]), (m.count - a - 1) * sizeof(double));
  return out;
}

std::optional<DistanceMatrix> decode_matrix(const std::string& bytes, std::size_t n) {
  if (bytes.size() != n * (n - (n ? 1 : 0)) / 2 * sizeof(double)) return std::nullopt;
  DistanceMatrix m;
  m.count = n;
  m.values.assign(n * n, 0.0);
  std::size_t at = 0;
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a + 1; b < n; ++b, at += sizeof(double)) {
      double v;
      std::memcpy(&v, bytes.data() + at, sizeof v);
      m.values[a * n + b] = m.values[b * n + a] = v;
    }
  return m;
}

// The key of a descriptor's matrix: its distance (or shape descriptor) and, in order, the keys of
// the size functions (or feature vectors) of its models.
std::string matrix_key(const RunPlan& plan, const ItemResults& items, const Experiment& ex, std::size_t d,
                       const DescriptorResult& res) {
  std::vector<std::string> parts{"matrix/1"};
  if (res.descriptor.is_size_function()) {
    parts.push_back(plan.distance_keys[plan.distance_index(ex, res.descriptor.distance)]);
    for (std::size_t i : res.models) parts.push_back(items.pair_keys[i][plan.pair_of_descriptor[d]]);
  } else {
    parts.push_back(plan.shape_keys[plan.shape_of_descriptor[d]]);
    for (std::size_t i : res.models) parts.push_back(items.shape_keys[i][plan.shape_of_descriptor[d]]);
  }
  return cache_key(parts);
}

// The models and matrix of descriptor d.
void fill_matrix(const Experiment& ex, const Dataset& ds, const RunPlan& plan, const ItemResults& items, std::size_t d,
                 DescriptorCache* cache, int threads, DescriptorResult& res) {
  // The models first: they make the matrix's cache key.
  const std::size_t n = ds.models.size();
  const std::size_t p = plan.pair_of_descriptor[d];
  const std::size_t k = plan.shape_of_descriptor[d];
  std::vector<const std::vector<double>*> features;
  for (std::size_t i = 0; i < n; ++i) {
    if (res.descriptor.is_size_function() && items.size_functions[i][p]) {
      res.models.push_back(i);
      res.size_functions.push_back(*items.size_functions[i][p]);
    } else if (!res.descriptor.is_size_function() && items.features[i][k]) {
      res.models.push_back(i);
      features.push_back(&*items.features[i][k]);
    }
  }
  const std::string key = cache ? matrix_key(plan, items, ex, d, res) : std::string();
  if (cache)
    if (auto bytes = cache->get("matrix", key))
      if (auto m = decode_matrix(*bytes, res.models.size())) {
        res.matrix = std::move(*m);
        return;
      }
  if (res.descriptor.is_size_function()) {
    const Distance& dist = *plan.distances[plan.distance_index(ex, res.descriptor.distance)];
    res.matrix = checked_matrix(res, dist, ex.distance(res.descriptor.distance)->plugin, threads);
  } else {
    res.matrix = feature_matrix(features, *plan.shapes[k], res.descriptor.id(), ex.shapes[k].plugin, threads);
  }
  if (cache) {
    try {
      cache->put("matrix", key, encode_matrix(res.matrix));
    } catch (const DataError&) {
      // a full disk costs the cache, not the run (the descriptor stage has said so already)
    }
  }
}

// Every descriptor failed on every model (e.g. explicit skeleton levels outside every f): the
// failures say why, the retrieval error would only say that nothing was left.
void refuse_nothing_left(const EvaluatedDescriptors& out, const std::vector<ModelFailure>& failures) {
  if (out.skipped.empty() || out.skipped.size() != out.descriptors.size()) return;
  const bool none_computed =
      std::all_of(out.skipped.begin(), out.skipped.end(), [](const SkippedDescriptor& s) { return s.models == 0; });
  if (none_computed && !failures.empty())
    throw DataError("every descriptor failed on every model (" + std::to_string(failures.size()) +
                    " failures, listed above; the first: " + failures.front().model + " (" + failures.front().stage +
                    "): " + failures.front().message + "); nothing is left to compare");
  throw DataError(out.skipped.front().retrieval_error);  // no descriptor at all: the dataset is the problem
}

}  // namespace

EvaluatedDescriptors evaluate_descriptors(const Experiment& ex, const Dataset& ds, const RunPlan& plan,
                                          const ItemResults& items, DescriptorCache* cache, int threads,
                                          const RunLog& log) {
  const std::size_t n = ds.models.size();
  const auto loaded_end = items.loaded.begin() + static_cast<std::ptrdiff_t>(n);
  if (n > 0 && std::none_of(items.loaded.begin(), loaded_end, [](char ok) { return ok != 0; }))
    throw DataError("every one of the " + std::to_string(n) +
                    " models failed to load (each is listed above); "
                    "nothing is left to compare: fix the meshes, or the dataset and preprocess settings");
  const auto loaded_models =
      static_cast<std::size_t>(std::count_if(items.loaded.begin(), loaded_end, [](char ok) { return ok != 0; }));
  EvaluatedDescriptors out;
  for (std::size_t d = 0; d < ex.descriptors.size(); ++d) {
    DescriptorResult res;
    res.descriptor = ex.descriptors[d];
    fill_matrix(ex, ds, plan, items, d, cache, threads, res);
    const auto te = std::chrono::steady_clock::now();
    std::vector<std::size_t> local(res.models.size());
    std::iota(local.begin(), local.end(), 0);
    try {
      res.metrics = evaluate_subset(res.matrix, labels_of(res, ds), local, ex.evaluation);
    } catch (const DataError& e) {
      // With every loaded model the collection itself cannot be scored (the labels): stop.
      if (res.models.size() == loaded_models) throw;
      // One descriptor whose plugin failed on (nearly) every model costs that descriptor only.
      res.evaluated = false;
      const std::string reason = "only " + std::to_string(res.models.size()) + " of the " + std::to_string(n) +
                                 " models have its " +
                                 (res.descriptor.is_size_function() ? "size function" : "feature vector") +
                                 " (its failures are listed above), too few to "
                                 "score any query";
      out.skipped.push_back({res.descriptor.id(), res.models.size(), reason, e.what()});
      log.warn("sfx: warning: descriptor " + res.descriptor.id() + " is left out of the results: " + reason);
    }
    out.evaluation_seconds += seconds_since(te);
    out.descriptors.push_back(std::move(res));
  }
  refuse_nothing_left(out, items.failures);
  return out;
}

}  // namespace sfx::detail
