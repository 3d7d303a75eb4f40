// Stage 3 of `sfx run`: per item (a model, or a robustness variant's copy), load it (preprocess,
// or degrade and repair), evaluate f per mapping, build G^f once per mapping, then φ and the size
// function per (mapping, measuring) pair. Everything is looked up in the descriptor cache first;
// what is computed is stored there. A failure costs its item or its pair, never the run.
#include <algorithm>
#include <atomic>
#include <charconv>
#include <cmath>
#include <cstring>
#include <mutex>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <boost/filesystem.hpp>

#include <sfx/cache/cache.hpp>
#include <sfx/cache/graph_codec.hpp>
#include <sfx/geometry/mesh_context.hpp>
#include <sfx/mesh/mesh_io.hpp>
#include <sfx/persistence/diagram_io.hpp>
#include <sfx/persistence/persistence.hpp>
#include <sfx/preprocess/degrade.hpp>
#include <sfx/preprocess/preprocess.hpp>

#include "experiment/steps.hpp"
#include "progress.hpp"
#include "stages.hpp"

namespace sfx::detail {

namespace fs = boost::filesystem;

namespace {

std::string encode_field(const ScalarField& f) {
  std::string out(f.values.size() * sizeof(double), '\0');
  if (!f.values.empty()) std::memcpy(out.data(), f.values.data(), out.size());
  return out;
}

std::string encode_values(const std::vector<double>& v) {
  std::string out(v.size() * sizeof(double), '\0');
  if (!v.empty()) std::memcpy(out.data(), v.data(), out.size());
  return out;
}

std::optional<std::vector<double>> decode_values(const std::string& bytes) {
  if (bytes.size() % sizeof(double) != 0) return std::nullopt;
  std::vector<double> v(bytes.size() / sizeof(double));
  if (!v.empty()) std::memcpy(v.data(), bytes.data(), bytes.size());
  return v;
}

std::optional<ScalarField> decode_field(const std::string& bytes, std::size_t vertices) {
  if (bytes.size() != vertices * sizeof(double)) return std::nullopt;
  ScalarField f;
  f.values.resize(vertices);
  if (vertices) std::memcpy(f.values.data(), bytes.data(), bytes.size());
  return f;
}

std::string encode_report(const PreprocessReport& report) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& s : report.steps) j.push_back({{"step", s.step}, {"changes", s.changes}, {"notes", s.notes}});
  return j.dump();
}

std::optional<PreprocessReport> decode_report(const std::string& bytes) {
  const auto j = nlohmann::json::parse(bytes, nullptr, false);
  if (!j.is_array()) return std::nullopt;
  PreprocessReport report;
  try {
    for (const auto& s : j) {
      StepReport step;
      step.step = s.at("step").get<std::string>();
      step.changes = s.at("changes").get<std::map<std::string, double>>();
      step.notes = s.at("notes").get<std::vector<std::string>>();
      report.steps.push_back(std::move(step));
    }
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;
  }
  return report;
}

// A plugin's output is checked before anything downstream trusts it.
void check_values(const std::vector<double>& v, std::size_t expected, const std::string& what,
                  const std::string& unit) {
  if (v.size() != expected)
    throw PluginError(what + " returned " + std::to_string(v.size()) + " values for " + std::to_string(expected) + " " +
                      unit);
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i]))
      throw PluginError(what + " returned a non-finite value (" + std::to_string(v[i]) + ") at " +
                        (unit == "vertices" ? std::string("vertex") : unit.substr(0, unit.size() - 1)) + " " +
                        std::to_string(i));
}

// Calls a plugin; whatever it throws becomes a PluginError that names the plugin, so every
// failure line says which plugin failed on which model (a plugin's own message rarely does).
template <class F>
auto call_plugin(const char* kind, const std::string& plugin, F&& call) -> decltype(call()) {
  try {
    return call();
  } catch (const std::exception& e) {
    throw PluginError(std::string(kind) + " plugin '" + plugin + "' failed: " + e.what());
  } catch (...) {
    throw PluginError(std::string(kind) + " plugin '" + plugin + "' threw an exception that is not a std::exception");
  }
}

// The failure records of each stage, with their fields named.
ModelFailure load_failure(const std::string& item, const VariantConfig* variant, const std::string& message) {
  ModelFailure f;
  f.model = item;
  f.stage = variant ? "variant" : "load";
  f.message = message;
  if (variant) f.what = f.instance = variant->name;
  return f;
}

ModelFailure shape_failure(const std::string& item, const PluginInstance& shape, const std::string& message) {
  ModelFailure f;
  f.model = item;
  f.stage = "descriptor";
  f.what = f.instance = shape.id;
  f.plugin = shape.plugin;
  f.message = message;
  return f;
}

ModelFailure mapping_failure(const std::string& item, const PluginInstance& mapping, const std::string& message) {
  ModelFailure f;
  f.model = item;
  f.stage = "mapping";
  f.what = f.instance = mapping.id;
  f.plugin = mapping.plugin;
  f.message = message;
  return f;
}

ModelFailure skeleton_failure(const std::string& item, const PluginInstance& mapping, const std::string& message) {
  ModelFailure f;
  f.model = item;
  f.stage = "skeleton";
  f.what = f.mapping = mapping.id;
  f.message = message;
  return f;
}

ModelFailure measuring_failure(const std::string& item, const PluginInstance& measuring, const PluginInstance& mapping,
                               const std::string& message) {
  ModelFailure f;
  f.model = item;
  f.stage = "measuring";
  f.what = measuring.id + " on " + mapping.id;
  f.instance = measuring.id;
  f.plugin = measuring.plugin;
  f.mapping = mapping.id;
  f.message = message;
  return f;
}

// The cache keys of one item.
struct ItemKeys {
  std::string model;                // content hash, with what was done to the model
  std::vector<std::string> pairs;   // size function per pair ("" = not needed)
  std::vector<std::string> graphs;  // G^f per mapping ("" = not needed)
  std::vector<std::string> shapes;  // feature vector per shape descriptor ("" = not needed)
};

// Cache entries made while computing one item, stored together once it is done.
struct NewEntries {
  std::vector<std::pair<std::string, std::string>> size_functions, fields, graph_summaries, graphs, features;
};

class DescriptorStage {
 public:
  DescriptorStage(const Experiment& ex, const Dataset& ds, const RunPlan& plan, DescriptorCache* cache,
                  const RunOptions& options, const RunLog& log)
      : ex_(ex), ds_(ds), plan_(plan), cache_(cache), options_(options), log_(log) {
    const std::size_t n = plan.items.size();
    out_.size_functions.assign(n, std::vector<std::optional<SizeFunction>>(plan.pairs.size()));
    out_.graph_info.assign(n, std::vector<nlohmann::json>(ex.mappings.size()));
    out_.features.assign(n, std::vector<std::optional<std::vector<double>>>(ex.shapes.size()));
    out_.reports.resize(n);
    out_.loaded.assign(n, 0);
    out_.content_hash.resize(n);
    out_.pair_keys.resize(n);
    out_.shape_keys.resize(n);
  }

  ItemResults run() {
    const std::size_t n = plan_.items.size();
    Progress progress("descriptors", n, !options_.quiet, log_.sink);
    tbb::task_arena arena(options_.threads > 0 ? options_.threads : tbb::task_arena::automatic);
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1), [&](const tbb::blocked_range<std::size_t>& range) {
        for (std::size_t i = range.begin(); i != range.end(); ++i) {
          if (stop_) return;
          run_item(i);
          progress.tick();
        }
      });
    });
    out_.cached = cached_;
    out_.computed = computed_;
    out_.graphs_cached = graphs_cached_;
    out_.graphs_built = graphs_built_;
    out_.fields_cached = fields_cached_;
    out_.fields_computed = fields_computed_;
    // Failures in a deterministic order, whatever the thread schedule.
    std::sort(out_.failures.begin(), out_.failures.end(), [](const ModelFailure& a, const ModelFailure& b) {
      return std::tie(a.model, a.stage, a.what) < std::tie(b.model, b.stage, b.what);
    });
    return std::move(out_);
  }

 private:
  const VariantConfig* variant_of(std::size_t i) const {
    const int v = plan_.items[i].variant;
    return v < 0 ? nullptr : &ex_.robustness.variants[static_cast<std::size_t>(v)];
  }
  std::string name_of(std::size_t i) const { return plan_.item_name(ex_, ds_, i); }

  void fail(ModelFailure f) {
    std::lock_guard<std::mutex> lock(failures_mutex_);
    log_.warn("sfx: model " + f.model + " failed (" + f.stage + (f.what.empty() ? "" : ", " + f.what) +
              "): " + f.message);
    out_.failures.push_back(std::move(f));
    if (options_.strict) stop_ = true;
  }

  void run_item(std::size_t i) {
    const Model& model = ds_.models[plan_.items[i].model];
    ItemKeys keys;
    try {
      if (!fs::exists(model.path)) throw MeshError(model.path + ": file not found");
      keys.model = file_content_hash(model.path);
      out_.content_hash[i] = keys.model;
    } catch (const std::exception& e) {
      fail(load_failure(name_of(i), nullptr, e.what()));
      return;
    }
    make_keys(i, keys);
    out_.pair_keys[i] = keys.pairs;
    out_.shape_keys[i] = keys.shapes;
    std::vector<char> hit(plan_.pairs.size(), 0);
    bool refused = false;
    const bool all_cached = take_cached(i, keys, hit, refused);
    if (refused || (!all_cached && !compute(i, keys))) return;  // a failure, recorded
    cached_ += static_cast<std::size_t>(std::count(hit.begin(), hit.end(), 1));
  }

  // Everything computed from a model depends on its content and on what was done to it.
  void make_keys(std::size_t i, ItemKeys& keys) const {
    const VariantConfig* variant = variant_of(i);
    if (!plan_.preprocess_key.empty()) keys.model = cache_key({"preprocessed/1", keys.model, plan_.preprocess_key});
    if (variant)
      keys.model =
          cache_key({"variant/1", keys.model, canonical_steps(variant->degrade), canonical_steps(variant->preprocess)});
    keys.pairs.assign(plan_.pairs.size(), "");
    keys.graphs.assign(ex_.mappings.size(), "");
    for (std::size_t p = 0; p < plan_.pairs.size(); ++p) {
      if (!needed(i, p)) continue;
      const std::string& mapping_key = plan_.mapping_keys[plan_.pairs[p].mapping];
      keys.pairs[p] = cache_key({"size-function/1", keys.model, mapping_key, plan_.skeleton_key,
                                 plan_.measuring_keys[plan_.pairs[p].measuring]});
      keys.graphs[plan_.pairs[p].mapping] = cache_key({"graph/1", keys.model, mapping_key, plan_.skeleton_key});
    }
    keys.shapes.assign(ex_.shapes.size(), "");
    if (!variant)  // variant copies are retrieved by size functions only
      for (std::size_t k = 0; k < ex_.shapes.size(); ++k)
        keys.shapes[k] = cache_key({"shape-descriptor/1", keys.model, plan_.shape_keys[k]});
  }

  bool needed(std::size_t i, std::size_t p) const { return plan_.items[i].variant < 0 || plan_.variant_pair[p]; }
  bool has_report(std::size_t i) const { return variant_of(i) || !plan_.preprocess_key.empty(); }

  // Takes every size function of the item the cache has; true when it has them all (and the
  // item's preprocessing report and face count), so the mesh need not be loaded. `refused`: the
  // cached face count is over dataset.max_faces (a failure, recorded).
  bool take_cached(std::size_t i, const ItemKeys& keys, std::vector<char>& hit, bool& refused) {
    if (!cache_) return false;
    auto& sf = out_.size_functions[i];
    bool all = true;
    for (std::size_t p = 0; p < plan_.pairs.size(); ++p) {
      if (!needed(i, p)) continue;
      if (auto bytes = cache_->get("size-function", keys.pairs[p])) {
        try {
          sf[p] = decode_size_function(*bytes);
          hit[p] = 1;
        } catch (const Error&) {
          sf[p].reset();  // unreadable entry: recompute it
        }
      }
      if (!sf[p]) all = false;
    }
    for (std::size_t k = 0; k < ex_.shapes.size(); ++k) {
      if (keys.shapes[k].empty()) continue;
      if (auto bytes = cache_->get("shape-descriptor", keys.shapes[k])) out_.features[i][k] = decode_values(*bytes);
      if (!out_.features[i][k]) all = false;
    }
    std::optional<PreprocessReport> report;
    if (all && has_report(i)) {
      if (auto bytes = cache_->get("preprocess", keys.model)) report = decode_report(*bytes);
      if (!report) all = false;
    }
    if (!all) return false;
    // dataset.max_faces refuses a model whether or not its descriptors are cached: the validated
    // mesh's face count is cached with them (an older cache without it reloads).
    const auto faces = cache_->get("mesh-faces", keys.model);
    std::size_t count = 0;
    if (!faces || std::from_chars(faces->data(), faces->data() + faces->size(), count).ec != std::errc()) return false;
    try {
      check_face_limit(ds_.models[plan_.items[i].model].path, count, ex_.dataset.max_faces);
    } catch (const MeshError& e) {
      fail(load_failure(name_of(i), variant_of(i), e.what()));
      refused = true;
      return false;
    }
    for (std::size_t m = 0; m < ex_.mappings.size(); ++m)
      if (!keys.graphs[m].empty())
        if (auto g = cache_->get("graph", keys.graphs[m]))
          out_.graph_info[i][m] = nlohmann::json::parse(*g, nullptr, false);
    if (report) out_.reports[i] = std::move(*report);
    out_.loaded[i] = 1;
    return true;
  }

  // The validated (and repaired, or damaged and repaired) mesh; nullopt after a recorded failure.
  std::optional<TriangleMesh> load(std::size_t i) {
    const Model& model = ds_.models[plan_.items[i].model];
    const VariantConfig* variant = variant_of(i);
    try {
      MeshLoadOptions lo;
      lo.max_faces = ex_.dataset.max_faces;
      // Also without steps: a validation error then names the preprocess step that would fix it.
      if (!variant) return load_preprocessed(model.path, plan_.preprocess, lo, &out_.reports[i]);
      const TriangleMesh clean = load_preprocessed(model.path, plan_.preprocess, lo);
      PolygonSoup damaged = degrade(clean, degrade_steps_of(variant->degrade));
      damaged.source = model.path + " [" + variant->name + "]";
      return build_preprocessed(std::move(damaged), preprocess_steps_of(variant->preprocess), lo, &out_.reports[i]);
    } catch (const std::bad_alloc&) {
      fail(load_failure(name_of(i), variant,
                        model.path + ": out of memory while loading; the file (or its header counts) asks for more "
                                     "than this machine has; simplify or split the mesh"));
    } catch (const std::exception& e) {
      fail(load_failure(name_of(i), variant, e.what()));
    }
    return std::nullopt;
  }

  // False when the item could not be loaded (a failure, recorded).
  bool compute(std::size_t i, const ItemKeys& keys) {
    const std::optional<TriangleMesh> mesh = load(i);
    if (!mesh) return false;
    out_.loaded[i] = 1;
    const LazyMeshContext context(*mesh);  // per-mesh work shared by the plugins: the bounding box, the geodesic solver
    NewEntries entries;
    for (std::size_t m = 0; m < ex_.mappings.size(); ++m) {
      std::vector<std::size_t> todo;
      for (std::size_t p = 0; p < plan_.pairs.size(); ++p)
        if (plan_.pairs[p].mapping == m && needed(i, p) && !out_.size_functions[i][p]) todo.push_back(p);
      if (!todo.empty()) compute_mapping(i, m, todo, *mesh, context, keys, entries);
    }
    for (std::size_t k = 0; k < ex_.shapes.size(); ++k)
      if (!keys.shapes[k].empty() && !out_.features[i][k]) compute_shape(i, k, *mesh, context, keys, entries);
    store(i, keys, mesh->face_count(), entries);
    return true;
  }

  // f of mapping m: from the cache, or evaluated and checked; nullopt after a recorded failure.
  std::optional<ScalarField> field(std::size_t i, std::size_t m, const TriangleMesh& mesh, const MeshContext& context,
                                   const ItemKeys& keys, NewEntries& entries) {
    const auto& mi = ex_.mappings[m];
    try {
      const std::string key = cache_key({"field/1", keys.model, plan_.mapping_keys[m]});
      const bool keep = cache_ && ex_.cache.fields;
      if (keep)
        if (auto bytes = cache_->get("field", key))
          if (auto hit = decode_field(*bytes, mesh.vertex_count())) {
            ++fields_cached_;
            return hit;
          }
      ++fields_computed_;
      ScalarField f = call_plugin("mapping", mi.plugin, [&] { return plan_.mappings[m]->evaluate_in(mesh, context); });
      check_values(f.values, mesh.vertex_count(), "mapping plugin '" + mi.plugin + "'", "vertices");
      if (keep) entries.fields.emplace_back(key, encode_field(f));
      return f;
    } catch (const std::exception& e) {
      fail(mapping_failure(name_of(i), mi, e.what()));
    } catch (...) {  // a plugin may throw anything; it must not take the run down
      fail(mapping_failure(name_of(i), mi,
                           "mapping plugin '" + mi.plugin + "' threw an exception that is not a std::exception"));
    }
    return std::nullopt;
  }

  // G^f of mapping m: from the cache, or built; nullopt after a recorded failure.
  std::optional<SkeletalGraph> graph(std::size_t i, std::size_t m, const TriangleMesh& mesh, const ScalarField& f,
                                     const ItemKeys& keys, NewEntries& entries) {
    const auto& mi = ex_.mappings[m];
    const bool keep = cache_ && ex_.cache.skeletal_graphs;
    if (keep)
      if (auto bytes = cache_->get("skeletal-graph", keys.graphs[m])) {
        try {
          SkeletalGraph g = decode_skeletal_graph(*bytes, mesh.vertex_count());
          ++graphs_cached_;
          return g;
        } catch (const Error&) {
          // unreadable entry: rebuild it
        }
      }
    SkeletalGraph g;
    try {
      g = build_skeletal_graph(mesh, f, plan_.skeleton);
      ++graphs_built_;
    } catch (const std::exception& e) {
      fail(skeleton_failure(name_of(i), mi, e.what()));
      return std::nullopt;
    }
    if (keep) {
      try {
        entries.graphs.emplace_back(keys.graphs[m], encode_skeletal_graph(g));
      } catch (const Error& e) {  // not storable (e.g. over 2^32 elements): rebuild next time
        log_.warn("sfx: warning: " + name_of(i) + ": skeletal graph of '" + mi.id + "' not cached: " + e.what());
      }
    }
    return g;
  }

  void compute_mapping(std::size_t i, std::size_t m, const std::vector<std::size_t>& todo, const TriangleMesh& mesh,
                       const MeshContext& context, const ItemKeys& keys, NewEntries& entries) {
    const auto& mi = ex_.mappings[m];
    const std::optional<ScalarField> f = field(i, m, mesh, context, keys, entries);
    if (!f) return;
    const std::optional<SkeletalGraph> g = graph(i, m, mesh, *f, keys, entries);
    if (!g) return;
    nlohmann::json summary = {{"nodes", g->node_count()},
                              {"arcs", g->arc_count()},
                              {"cycles", independent_cycles(*g)},
                              {"refinement_rounds", g->refinement_rounds},
                              {"warnings", g->warnings}};
    out_.graph_info[i][m] = summary;
    if (cache_) entries.graph_summaries.emplace_back(keys.graphs[m], summary.dump());
    for (std::size_t p : todo) {
      const auto& si = ex_.measurings[plan_.pairs[p].measuring];
      try {
        auto phi = call_plugin("measuring", si.plugin, [&] {
          return plan_.measurings[plan_.pairs[p].measuring]->evaluate({mesh, *f, *g, &context});
        });
        check_values(phi, g->node_count(), "measuring plugin '" + si.plugin + "'", "nodes");
        auto& sf = out_.size_functions[i][p];
        sf = size_function(*g, phi);
        if (cache_) entries.size_functions.emplace_back(keys.pairs[p], encode_size_function(*sf));
        ++computed_;
      } catch (const std::exception& e) {
        fail(measuring_failure(name_of(i), si, mi, e.what()));
      } catch (...) {
        fail(measuring_failure(name_of(i), si, mi,
                               "measuring plugin '" + si.plugin + "' threw an exception that is not a std::exception"));
      }
    }
  }

  // A shape descriptor's feature vector, checked like every plugin output.
  void compute_shape(std::size_t i, std::size_t k, const TriangleMesh& mesh, const MeshContext& context,
                     const ItemKeys& keys, NewEntries& entries) {
    const auto& si = ex_.shapes[k];
    try {
      std::vector<double> v =
          call_plugin("descriptor", si.plugin, [&] { return plan_.shapes[k]->evaluate(mesh, context); });
      if (v.empty()) throw PluginError("descriptor plugin '" + si.plugin + "' returned an empty feature vector");
      check_values(v, v.size(), "descriptor plugin '" + si.plugin + "'", "entries");
      if (cache_) entries.features.emplace_back(keys.shapes[k], encode_values(v));
      out_.features[i][k] = std::move(v);
    } catch (const std::exception& e) {
      fail(shape_failure(name_of(i), si, e.what()));
    } catch (...) {
      fail(shape_failure(name_of(i), si,
                         "descriptor plugin '" + si.plugin + "' threw an exception that is not a std::exception"));
    }
  }

  // Size functions last: an entry present implies its graph summary (and the model's
  // preprocessing report) was written too.
  void store(std::size_t i, const ItemKeys& keys, std::size_t faces, const NewEntries& entries) {
    if (!cache_ || cache_write_failed_.load()) return;
    try {
      if (has_report(i)) cache_->put("preprocess", keys.model, encode_report(out_.reports[i]));
      cache_->put("mesh-faces", keys.model, std::to_string(faces));
      if (!entries.fields.empty()) cache_->put_many("field", entries.fields);
      if (!entries.graph_summaries.empty()) cache_->put_many("graph", entries.graph_summaries);
      if (!entries.graphs.empty()) cache_->put_many("skeletal-graph", entries.graphs);
      if (!entries.features.empty()) cache_->put_many("shape-descriptor", entries.features);
      if (!entries.size_functions.empty()) cache_->put_many("size-function", entries.size_functions);
    } catch (const DataError& e) {
      // A damaged file or a full disk costs the cache, not the run: results are computed anyway.
      if (!cache_write_failed_.exchange(true))
        log_.warn(std::string("sfx: warning: ") + e.what() + "; this run goes on without storing in the cache");
    }
  }

  const Experiment& ex_;
  const Dataset& ds_;
  const RunPlan& plan_;
  DescriptorCache* cache_;
  const RunOptions& options_;
  const RunLog& log_;
  ItemResults out_;
  std::mutex failures_mutex_;
  std::atomic<bool> stop_{false}, cache_write_failed_{false};
  std::atomic<std::size_t> cached_{0}, computed_{0}, graphs_cached_{0}, graphs_built_{0}, fields_cached_{0},
      fields_computed_{0};
};

}  // namespace

ItemResults compute_descriptors(const Experiment& ex, const Dataset& ds, const RunPlan& plan, DescriptorCache* cache,
                                const RunOptions& options, const RunLog& log) {
  return DescriptorStage(ex, ds, plan, cache, options, log).run();
}

}  // namespace sfx::detail
