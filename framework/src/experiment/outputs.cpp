#include "outputs.hpp"

#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <boost/filesystem.hpp>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <sfx/diagram_io.hpp>
#include <sfx/registry.hpp>
#include <sfx/report.hpp>

namespace sfx::detail {

namespace fs = boost::filesystem;
using ojson = nlohmann::ordered_json;

namespace {

// True when `path` already holds exactly `content`.
bool holds(const std::string& path, const std::string& content) {
  boost::system::error_code ec;
  const auto size = fs::file_size(path, ec);
  if (ec || size != content.size()) return false;
  std::ifstream in(path, std::ios::binary);
  std::string existing(content.size(), '\0');
  return in.read(existing.data(), static_cast<std::streamsize>(existing.size())) && existing == content;
}

// Runs f(0..n-1) on at most `threads` threads (0: all cores); the first exception propagates.
template <class F>
void parallel_each(std::size_t n, int threads, F f) {
  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  arena.execute([&] { tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) { f(i); }); });
}

}  // namespace

namespace {

// What a symbolic link at `path` points to, through every hop (the link itself is kept, and the
// file it names is replaced); `path` when it is not a link.
fs::path link_target(const std::string& path) {
  fs::path p = path;
  for (int hop = 0; hop < 40; ++hop) {
    boost::system::error_code ec;
    if (!fs::is_symlink(fs::symlink_status(p, ec)) || ec) return p;
    fs::path next = fs::read_symlink(p, ec);
    if (ec) return p;
    if (next.is_relative()) next = p.parent_path() / next;
    p = next;
  }
  throw Error(path + ": too many levels of symbolic links");
}

}  // namespace

void write_file_atomic(const std::string& requested, const std::string& content) {
  boost::system::error_code status_ec;
  const fs::file_status status = fs::status(requested, status_ec);  // follows links
  if (fs::exists(status) && !fs::is_regular_file(status)) {
    if (fs::is_directory(status)) throw Error(requested + ": is a folder; give a file name");
    // A device, FIFO or socket (e.g. /dev/stdout) cannot be replaced by a rename: write into it.
    std::ofstream out(requested, std::ios::binary);
    if (!out) throw Error(requested + ": cannot write");
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) throw Error(requested + ": write failed (device full or closed?)");
    return;
  }
  const std::string path = link_target(requested).string();
  // A rerun that changed nothing rewrites nothing: reading a small file back is much cheaper than
  // a new inode and a rename, and on a cached sweep the ~20k diagram files were most of the time.
  if (holds(path, content)) return;
  // A bare file name has no parent; Boost 1.74 refuses create_directories("") and (".").
  const fs::path parent = fs::path(path).parent_path();
  if (!parent.empty() && !fs::is_directory(parent)) fs::create_directories(parent);
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw Error(tmp + ": cannot write");
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) throw Error(tmp + ": write failed (disk full?)");
  }
  boost::system::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw Error(path + ": cannot move the finished file into place: " + ec.message());
}

std::size_t remove_stale_temporaries(const std::string& dir) {
  std::size_t removed = 0;
  boost::system::error_code ec;
  if (!fs::is_directory(dir, ec)) return 0;
  std::vector<fs::path> stale;
  for (fs::recursive_directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const auto pos = name.rfind(".tmp.");
    if (pos == std::string::npos || pos + 5 >= name.size()) continue;
    if (name.find_first_not_of("0123456789", pos + 5) != std::string::npos) continue;
    if (fs::is_regular_file(it->path(), ec)) stale.push_back(it->path());
  }
  for (const auto& p : stale)
    if (fs::remove(p, ec)) ++removed;
  return removed;
}

std::string descriptor_file_stem(const std::string& id) {
  std::string s;
  for (char c : id) s += (c == '/') ? std::string("__") : std::string(1, c);
  return s;
}

namespace {

// JSON has no infinity: +inf distances are written as null with a note in the schema.
ojson number(double v) { return std::isfinite(v) ? ojson(v) : ojson(nullptr); }
ojson or_null(const std::string& s) { return s.empty() ? ojson(nullptr) : ojson(s); }

ojson scores_json(const RetrievalScores& s) {
  ojson j;
  j["queries"] = s.queries;
  j["skipped"] = s.skipped;
  j["pr_area"] = number(s.pr_area);
  j["nn"] = number(s.nn);
  j["ft"] = number(s.first_tier);
  j["st"] = number(s.second_tier);
  j["e"] = number(s.e_measure);
  j["dcg"] = number(s.dcg);
  j["average_rank"] = number(s.average_rank);
  j["last_place"] = number(s.last_place);
  j["precision_11"] = s.precision_11;
  ojson curve = ojson::array();
  for (const auto& [rec, prec] : s.pr_curve) curve.push_back({rec, prec});
  j["pr_curve"] = curve;
  ojson rec = ojson::array();
  for (std::size_t k = 0; k < s.recall_at_ranks.size(); ++k) rec.push_back({s.recall_at_ranks[k], s.recall_at[k]});
  j["recall_at"] = rec;
  return j;
}

ojson metrics_json(const RetrievalMetrics& m, const Dataset& ds) {
  ojson j = scores_json(m);
  ojson per = ojson::object();
  for (std::size_t c = 0; c < m.per_class.size() && c < ds.class_names.size(); ++c)
    if (m.per_class[c].queries) per[ds.class_names[c]] = scores_json(m.per_class[c]);
  j["per_class"] = per;
  return j;
}

ojson instance_json(const PluginInstance& inst) {
  ojson params = ojson::object();
  for (const auto& [k, v] : inst.params.values()) params[k] = std::visit([](const auto& x) { return ojson(x); }, v);
  return {{"id", inst.id},
          {"kind", to_string(inst.kind)},
          {"plugin", inst.plugin},
          {"version", inst.resolved->descriptor.version},
          {"library", fs::path(inst.resolved->library_path).filename().string()},
          // The full path and the library's own version: which build of a plugin made these numbers.
          {"library_path", inst.resolved->library_path.rfind('<', 0) == 0
                               ? inst.resolved->library_path  // "<static>": linked in
                               : fs::absolute(inst.resolved->library_path).lexically_normal().string()},
          {"library_version", inst.resolved->library_version},
          {"params", params}};
}

std::string csv_escape(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += (c == '"') ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string fmt(double v) {
  if (!std::isfinite(v)) return v > 0 ? "inf" : (v < 0 ? "-inf" : "nan");
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

void metrics_row(std::ostringstream& out, const RetrievalScores& s) {
  out << s.queries << "," << fmt(s.pr_area) << "," << fmt(s.nn) << "," << fmt(s.first_tier) << ","
      << fmt(s.second_tier) << "," << fmt(s.e_measure) << "," << fmt(s.dcg) << "," << fmt(s.average_rank) << ","
      << fmt(s.last_place);
}
const char* const kMetricsHeader = "queries,pr_area,nn,ft,st,e,dcg,average_rank,last_place";

std::string matrix_text(const DistanceMatrix& m, const std::vector<std::string>& names) {
  std::string out = "# sfx distance matrix, " + std::to_string(m.count) + " x " + std::to_string(m.count) +
                    "; row/column order as in the name line\n#";
  for (const auto& nm : names) out += " " + nm;
  out += "\n";
  out.reserve(out.size() + m.count * m.count * 20);
  char buf[32];
  for (std::size_t i = 0; i < m.count; ++i) {
    for (std::size_t j = 0; j < m.count; ++j) {
      if (j) out += ' ';
      const double v = m(i, j);
      if (std::isfinite(v)) {
        // The shortest form that reads back to the same double (and cheaper to make than "%.17g").
        const auto res = std::to_chars(buf, buf + sizeof buf, v);
        out.append(buf, res.ptr);
      } else {
        out += "inf";
      }
    }
    out += '\n';
  }
  return out;
}

// Binary: "SFXDM001", u64 n, n*n little-endian doubles.
std::string matrix_binary(const DistanceMatrix& m) {
  std::string out = "SFXDM001";
  const std::uint64_t n = m.count;
  out.append(reinterpret_cast<const char*>(&n), sizeof n);
  out.append(reinterpret_cast<const char*>(m.values.data()), m.values.size() * sizeof(double));
  return out;
}

ojson report_json(const PreprocessReport& report) {
  ojson steps = ojson::array();
  for (const auto& st : report.steps) {
    ojson changes = ojson::object();
    for (const auto& [k, v] : st.changes) changes[k] = number(v);
    steps.push_back({{"step", st.step}, {"changes", changes}, {"notes", st.notes}});
  }
  return steps;
}

ojson steps_json(const std::vector<StepConfig>& steps) {
  ojson out = ojson::array();
  for (const auto& st : steps) {
    ojson params = ojson::object();
    for (const auto& [k, v] : st.params.values()) params[k] = std::visit([](const auto& x) { return ojson(x); }, v);
    out.push_back({{"step", st.name}, {"params", params}});
  }
  return out;
}

}  // namespace

ojson results_json(const Experiment& ex, const RunResult& r, const std::vector<std::vector<nlohmann::json>>& graph_info) {
  const Dataset& ds = r.dataset;
  ojson j;
  j["sfx_version"] = SFX_VERSION_STRING;
  j["schema"] = "sfx-results/1";
  j["experiment"] = {{"name", ex.name}, {"file", ex.path}, {"skeleton", ex.skeleton.canonical()}};
  ojson plugins = ojson::array();
  for (const auto* pool : {&ex.mappings, &ex.measurings, &ex.distances})
    for (const auto& inst : *pool) plugins.push_back(instance_json(inst));
  j["plugins"] = plugins;

  ojson models = ojson::array();
  for (std::size_t i = 0; i < ds.models.size(); ++i) {
    const auto& m = ds.models[i];
    ojson mj = {{"name", m.name}, {"class", m.label >= 0 ? ojson(ds.class_names[m.label]) : ojson(nullptr)}};
    if (!m.source_class.empty()) mj["distractor_of"] = m.source_class;  // its class in the class file
    ojson graphs = ojson::object();
    for (std::size_t g = 0; g < ex.mappings.size(); ++g)
      if (i < graph_info.size() && !graph_info[i][g].is_null()) graphs[ex.mappings[g].id] = graph_info[i][g];
    mj["graphs"] = graphs;
    if (i < r.preprocess.size() && !r.preprocess[i].steps.empty()) mj["preprocess"] = report_json(r.preprocess[i]);
    models.push_back(mj);
  }
  j["dataset"] = {{"root", ds.root}, {"classes", ds.class_names}, {"models", models},
                  {"identical_models", r.identical_models}};  // groups of byte-identical files

  ojson failures = ojson::array();
  for (const auto& f : r.failures)
    failures.push_back({{"model", f.model},
                        {"stage", f.stage},
                        {"instance", or_null(f.instance)},
                        {"plugin", or_null(f.plugin)},
                        {"mapping", or_null(f.mapping)},
                        {"message", f.message}});
  j["failures"] = failures;
  ojson skipped = ojson::array();
  for (const auto& d : r.skipped)
    skipped.push_back({{"descriptor", d.descriptor}, {"models", d.models}, {"reason", d.reason}});
  j["skipped_descriptors"] = skipped;

  ojson descriptors = ojson::array();
  for (const auto& d : r.descriptors) {
    std::size_t points = 0, lines = 0, bytes = 0, max_bytes = 0, compact = 0, max_compact = 0;
    for (const auto& sf : d.size_functions) {
      for (const auto& p : sf.cornerpoints) points += p.multiplicity;
      for (const auto& l : sf.cornerlines) lines += l.multiplicity;
      const std::size_t exact_size = encode_size_function(sf).size();
      const std::size_t compact_size = encode_size_function(sf, DescriptorEncoding::compact_single).size();
      bytes += exact_size;
      compact += compact_size;
      max_bytes = std::max(max_bytes, exact_size);
      max_compact = std::max(max_compact, compact_size);
    }
    const double nm = d.size_functions.empty() ? 1.0 : static_cast<double>(d.size_functions.size());
    descriptors.push_back({{"id", d.descriptor.id()},
                           {"mapping", d.descriptor.mapping},
                           {"measuring", d.descriptor.measuring},
                           {"distance", d.descriptor.distance},
                           {"models", d.models.size()},
                           {"mean_cornerpoints", points / nm},
                           {"mean_cornerlines", lines / nm},
                           {"mean_descriptor_bytes", bytes / nm},
                           {"max_descriptor_bytes", max_bytes},
                           {"mean_compact_descriptor_bytes", compact / nm},
                           {"max_compact_descriptor_bytes", max_compact},
                           {"metrics", metrics_json(d.metrics, ds)}});
  }
  j["descriptors"] = descriptors;

  if (r.sweep.enabled) {
    const auto& sw = r.sweep;
    ojson sj;
    sj["criterion"] = sw.criterion;
    sj["criterion_better"] = criterion_lower_is_better(sw.criterion) ? "lower" : "higher";
    sj["held_out"] = sw.held_out;  // false: no training set was given, both sets are every model
    auto names = [&](const std::vector<std::size_t>& idx) {
      std::vector<std::string> out;
      for (auto i : idx) out.push_back(ds.models[i].name);
      return out;
    };
    sj["training_models"] = names(sw.training_models);
    sj["test_models"] = sw.test_models.size();
    sj["top_k"] = ex.sweep.top_k;  // ranking entries beyond it have "test": null
    ojson ranking = ojson::array();
    for (std::size_t k = 0; k < sw.ranking.size(); ++k)
      ranking.push_back({{"rank", k + 1},
                         {"descriptor", sw.ranking[k].descriptor},
                         {"training_score", number(sw.ranking[k].training_score)},
                         {"training", scores_json(sw.ranking[k].training)},
                         {"test", sw.ranking[k].tested ? scores_json(sw.ranking[k].test) : ojson(nullptr)}});
    sj["ranking"] = ranking;
    if (!sw.ranking.empty()) {
      sj["selected"] = sw.ranking.front().descriptor;
      // The descriptors with exactly the selected one's training score: the first in experiment
      // order was taken.
      std::vector<std::string> tied;
      for (std::size_t k = 1; k <= sw.selection_ties; ++k) tied.push_back(sw.ranking[k].descriptor);
      sj["selected_tied_with"] = tied;
    }
    if (!sw.combined_of.empty())
      sj["combined"] = {{"of", sw.combined_of},
                        {"weights", sw.combined_weights},
                        {"training_score", number(criterion_value(sw.combined_training, sw.criterion))},
                        {"training", scores_json(sw.combined_training)},
                        {"test", scores_json(sw.combined_test)}};
    j["sweep"] = sj;
  }
  if (!ex.preprocess.empty()) j["preprocess"] = steps_json(ex.preprocess);
  if (r.robustness.enabled) {
    const auto& rr = r.robustness;
    ojson variants = ojson::array();
    for (std::size_t v = 0; v < rr.variants.size(); ++v) {
      const auto& vc = ex.robustness.variants[v];
      ojson vmodels = ojson::array();
      for (const auto& vm : rr.variant_models[v]) {
        ojson mj = {{"name", ds.models[vm.model].name}, {"ok", vm.ok}};
        if (!vm.repair.steps.empty()) mj["repair"] = report_json(vm.repair);
        vmodels.push_back(mj);
      }
      variants.push_back({{"name", vc.name},
                          {"degrade", steps_json(vc.degrade)},
                          {"preprocess", steps_json(vc.preprocess)},
                          {"models", vmodels}});
    }
    ojson entries = ojson::array();
    for (const auto& e : rr.entries) {
      ojson per_model = ojson::array();
      for (const auto& m : e.models)
        per_model.push_back({{"name", ds.models[m.model].name},
                             {"to_original", number(m.to_original)},
                             {"original_nearest_same_class", number(m.nearest_same)},
                             {"original_nearest_other_class", number(m.nearest_other)},
                             {"original_rank", m.original_rank}});
      // No copy scored (every copy failed, or its class did): no scores, rather than zeros.
      const bool scored = !e.models.empty();
      entries.push_back({{"variant", e.variant},
                         {"descriptor", e.descriptor},
                         {"queries", e.models.size()},
                         {"identified", scored ? number(e.identified) : ojson(nullptr)},
                         {"closer_than_class", scored ? number(e.closer_than_class) : ojson(nullptr)},
                         {"mean_original_rank", scored ? number(e.mean_original_rank) : ojson(nullptr)},
                         {"degraded", scored ? scores_json(e.degraded) : ojson(nullptr)},
                         {"clean", scored ? scores_json(e.clean) : ojson(nullptr)},
                         {"models", per_model}});
    }
    j["robustness"] = {{"variants", variants}, {"entries", entries}};
  }
  j["cache"] = {{"cached", r.cached},
                {"computed", r.computed},
                {"graphs_cached", r.graphs_cached},
                {"graphs_built", r.graphs_built},
                {"fields_cached", r.fields_cached},
                {"fields_computed", r.fields_computed}};
  ojson timings = ojson::object();
  for (const auto& [k, v] : r.stage_seconds) timings[k] = v;
  j["timings"] = timings;  // the only part that differs between identical runs
  return j;
}

namespace {

// The file stem of each model's diagrams: its file name up to the first '.', unless two models
// share it (cup/1.off and biped/1.off), then its whole name with '/' as "__" (and, should that
// still collide, "~<index>"), so no model's diagram overwrites another's.
std::vector<std::string> diagram_stems(const Dataset& ds) {
  auto short_stem = [](const std::string& name) {
    const std::string file = fs::path(name).filename().string();
    return file.substr(0, file.find('.'));
  };
  auto long_stem = [](const std::string& name) {
    std::string s;
    for (char c : name) s += (c == '/' || c == '\\') ? std::string("__") : std::string(1, c);
    const auto last = s.rfind("__");
    const auto dot = s.find('.', last == std::string::npos ? 0 : last + 2);
    return dot == std::string::npos ? s : s.substr(0, dot);
  };
  std::map<std::string, int> uses;
  for (const auto& m : ds.models) ++uses[short_stem(m.name)];
  std::vector<std::string> stems;
  std::set<std::string> taken;
  for (std::size_t i = 0; i < ds.models.size(); ++i) {
    std::string stem = short_stem(ds.models[i].name);
    if (uses[stem] > 1) stem = long_stem(ds.models[i].name);
    if (!taken.insert(stem).second) {
      stem += "~" + std::to_string(i);
      taken.insert(stem);
    }
    stems.push_back(stem);
  }
  return stems;
}

// diagrams/<descriptor>/<model stem>, without extension.
fs::path diagram_base(const fs::path& out, const DescriptorResult& d, const std::vector<std::string>& stems,
                      std::size_t model) {
  return out / "diagrams" / descriptor_file_stem(d.descriptor.id()) / stems[model];
}

// An earlier run's outputs that this run does not produce (a descriptor dropped, a model that now
// fails, an option turned off) would sit beside results that do not list them: removed. Only
// sfx's own names are touched: the top-level outputs, and .txt/.bin/.sfxd files in matrices/ and
// diagrams/<descriptor>/ (then the folders left empty).
std::size_t remove_leftovers(const fs::path& out, const std::set<std::string>& written) {
  std::size_t removed = 0;
  boost::system::error_code ec;
  auto drop = [&](const fs::path& p) {
    if (!written.count(p.string()) && fs::is_regular_file(p, ec) && fs::remove(p, ec)) ++removed;
  };
  for (const char* f : {"metrics.csv", "per_class.csv", "queries.csv", "sweep.csv", "robustness.csv",
                        "robustness_models.csv", "report.html"})
    drop(out / f);
  auto sweep_folder = [&](const fs::path& dir, std::initializer_list<const char*> exts) {
    if (!fs::is_directory(dir, ec)) return;
    std::vector<fs::path> files;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) files.push_back(it->path());
    for (const fs::path& p : files)
      for (const char* e : exts)
        if (p.extension() == e) drop(p);
  };
  sweep_folder(out / "matrices", {".txt", ".bin"});
  if (fs::is_directory(out / "diagrams", ec)) {
    std::vector<fs::path> folders;
    for (fs::directory_iterator it(out / "diagrams", ec), end; !ec && it != end; it.increment(ec))
      if (fs::is_directory(it->path(), ec)) folders.push_back(it->path());
    for (const fs::path& f : folders) {
      sweep_folder(f, {".txt", ".sfxd"});
      if (fs::is_empty(f, ec)) fs::remove(f, ec);
    }
  }
  for (const char* f : {"matrices", "diagrams"})
    if (fs::is_directory(out / f, ec) && fs::is_empty(out / f, ec)) fs::remove(out / f, ec);
  return removed;
}

}  // namespace

std::size_t write_outputs(const Experiment& ex, const RunResult& r,
                          const std::vector<std::vector<nlohmann::json>>& graph_info, int threads) {
  const fs::path out(r.out_dir);
  const Dataset& ds = r.dataset;
  const ojson results = results_json(ex, r, graph_info);
  // results.json is the record of a finished write: gone while the others are rewritten, back last.
  // Leftovers are only looked for where it shows that sfx wrote before (never in a user's folder
  // that merely holds a file called report.html).
  boost::system::error_code ec;
  const bool earlier_run = fs::is_regular_file(out / "results.json", ec);
  fs::remove(out / "results.json", ec);
  std::set<std::string> written;  // every file this run produces, for the removal of an earlier run's leftovers
  for (const char* f : {"metrics.csv", "per_class.csv", "queries.csv"}) written.insert((out / f).string());

  std::ostringstream metrics, per_class;
  metrics << "descriptor,mapping,measuring,distance,models," << kMetricsHeader << "\n";
  per_class << "descriptor,class," << kMetricsHeader << "\n";
  for (const auto& d : r.descriptors) {
    metrics << csv_escape(d.descriptor.id()) << "," << csv_escape(d.descriptor.mapping) << ","
            << csv_escape(d.descriptor.measuring) << "," << csv_escape(d.descriptor.distance) << "," << d.models.size()
            << ",";
    metrics_row(metrics, d.metrics);
    metrics << "\n";
    for (std::size_t c = 0; c < d.metrics.per_class.size() && c < ds.class_names.size(); ++c) {
      if (!d.metrics.per_class[c].queries) continue;
      per_class << csv_escape(d.descriptor.id()) << "," << csv_escape(ds.class_names[c]) << ",";
      metrics_row(per_class, d.metrics.per_class[c]);
      per_class << "\n";
    }
  }
  write_file_atomic((out / "metrics.csv").string(), metrics.str());
  write_file_atomic((out / "per_class.csv").string(), per_class.str());
  {
    // Per query (every labelled model of each descriptor, as in metrics.csv): which queries fail.
    std::ostringstream queries;
    queries << "descriptor,model,class,nn,ft,st,e,dcg,pr_area,average_rank,last_place\n";
    for (const auto& d : r.descriptors)
      for (const auto& q : d.metrics.per_query) {
        const Model& m = ds.models[d.models[q.query]];
        queries << csv_escape(d.descriptor.id()) << "," << csv_escape(m.name) << ","
                << csv_escape(ds.class_names[static_cast<std::size_t>(m.label)]) << "," << fmt(q.nn) << ","
                << fmt(q.first_tier) << "," << fmt(q.second_tier) << "," << fmt(q.e_measure) << "," << fmt(q.dcg)
                << "," << fmt(q.pr_area) << "," << fmt(q.average_rank) << "," << fmt(q.last_place) << "\n";
      }
    write_file_atomic((out / "queries.csv").string(), queries.str());
  }

  if (r.sweep.enabled) {
    std::ostringstream sweep;
    sweep << "rank,descriptor,training_score,training_" << "pr_area,test_queries,test_pr_area,test_nn,test_ft,test_st,test_e,test_dcg\n";
    for (std::size_t k = 0; k < r.sweep.ranking.size(); ++k) {
      const auto& e = r.sweep.ranking[k];
      sweep << k + 1 << "," << csv_escape(e.descriptor) << "," << fmt(e.training_score) << "," << fmt(e.training.pr_area);
      if (e.tested)
        sweep << "," << e.test.queries << "," << fmt(e.test.pr_area) << "," << fmt(e.test.nn) << ","
              << fmt(e.test.first_tier) << "," << fmt(e.test.second_tier) << "," << fmt(e.test.e_measure) << ","
              << fmt(e.test.dcg) << "\n";
      else
        sweep << ",,,,,,,\n";  // beyond sweep.top_k: not reported on the test set
    }
    if (!r.sweep.combined_of.empty()) {
      const auto& c = r.sweep.combined_test;
      sweep << "combined,\"" << "combined(" << r.sweep.combined_of.size() << ")\","
            << fmt(criterion_value(r.sweep.combined_training, r.sweep.criterion)) << ","
            << fmt(r.sweep.combined_training.pr_area) << "," << c.queries << ","
            << fmt(c.pr_area) << "," << fmt(c.nn) << "," << fmt(c.first_tier) << "," << fmt(c.second_tier) << ","
            << fmt(c.e_measure) << "," << fmt(c.dcg) << "\n";
    }
    write_file_atomic((out / "sweep.csv").string(), sweep.str());
    written.insert((out / "sweep.csv").string());
  }

  if (r.robustness.enabled) {
    std::ostringstream rob, pairs;
    rob << "variant,descriptor,queries,identified,closer_than_class,mean_original_rank,clean_pr_area,degraded_pr_area,"
           "clean_nn,degraded_nn,clean_ft,degraded_ft,clean_st,degraded_st,clean_e,degraded_e,clean_dcg,degraded_dcg\n";
    // The two nearest distances are the original's, in the clean matrix (Table 1 compares them
    // with to_original); original_rank is in the copy's own ranked list.
    pairs << "variant,descriptor,model,to_original,original_nearest_same_class,original_nearest_other_class,"
             "original_rank\n";
    for (const auto& e : r.robustness.entries) {
      const auto& c = e.clean;
      const auto& g = e.degraded;
      rob << csv_escape(e.variant) << "," << csv_escape(e.descriptor) << "," << e.models.size();
      if (e.models.empty())
        rob << ",,,,,,,,,,,,,,,\n";  // no copy scored: empty, not zeros
      else
        rob << "," << fmt(e.identified) << "," << fmt(e.closer_than_class) << "," << fmt(e.mean_original_rank) << ","
            << fmt(c.pr_area) << "," << fmt(g.pr_area) << "," << fmt(c.nn) << "," << fmt(g.nn) << ","
            << fmt(c.first_tier) << "," << fmt(g.first_tier) << "," << fmt(c.second_tier) << "," << fmt(g.second_tier)
            << "," << fmt(c.e_measure) << "," << fmt(g.e_measure) << "," << fmt(c.dcg) << "," << fmt(g.dcg) << "\n";
      for (const auto& m : e.models)
        pairs << csv_escape(e.variant) << "," << csv_escape(e.descriptor) << "," << csv_escape(ds.models[m.model].name)
              << "," << fmt(m.to_original) << "," << fmt(m.nearest_same) << "," << fmt(m.nearest_other) << ","
              << m.original_rank << "\n";
    }
    write_file_atomic((out / "robustness.csv").string(), rob.str());
    write_file_atomic((out / "robustness_models.csv").string(), pairs.str());
    written.insert((out / "robustness.csv").string());
    written.insert((out / "robustness_models.csv").string());
  }

  // One file per descriptor (matrices) or per descriptor and model (diagrams), independent, so
  // written in parallel; the folders are made first.
  if (ex.output.matrices) {
    for (const auto& d : r.descriptors)
      for (const char* ext : {".txt", ".bin"})
        written.insert((out / "matrices" / (descriptor_file_stem(d.descriptor.id()) + ext)).string());
    fs::create_directories(out / "matrices");
    parallel_each(r.descriptors.size(), threads, [&](std::size_t i) {
      const auto& d = r.descriptors[i];
      std::vector<std::string> names;
      for (auto m : d.models) names.push_back(ds.models[m].name);
      const std::string stem = descriptor_file_stem(d.descriptor.id());
      write_file_atomic((out / "matrices" / (stem + ".txt")).string(), matrix_text(d.matrix, names));
      write_file_atomic((out / "matrices" / (stem + ".bin")).string(), matrix_binary(d.matrix));
    });
  }
  if (ex.output.diagrams || !ex.output.binary_diagrams.empty()) {
    const auto encoding = ex.output.binary_diagrams == "compact" ? DescriptorEncoding::compact_single
                                                                 : DescriptorEncoding::exact;
    const std::vector<std::string> stems = diagram_stems(ds);
    for (const auto& d : r.descriptors) {
      fs::create_directories(out / "diagrams" / descriptor_file_stem(d.descriptor.id()));
      for (std::size_t m : d.models) {
        const std::string base = diagram_base(out, d, stems, m).string();
        if (ex.output.diagrams) written.insert(base + ".txt");
        if (!ex.output.binary_diagrams.empty()) written.insert(base + ".sfxd");
      }
    }
    parallel_each(r.descriptors.size(), threads, [&](std::size_t i) {
      const auto& d = r.descriptors[i];
      for (std::size_t k = 0; k < d.models.size(); ++k) {
        const fs::path base = diagram_base(out, d, stems, d.models[k]);
        if (ex.output.diagrams)
          write_file_atomic(base.string() + ".txt", to_diagram_text(d.size_functions[k]));
        if (!ex.output.binary_diagrams.empty())
          write_file_atomic(base.string() + ".sfxd", encode_size_function(d.size_functions[k], encoding));
      }
    });
  }
  if (ex.output.report) {
    write_file_atomic((out / "report.html").string(), render_report(results, r));
    written.insert((out / "report.html").string());
  }
  const std::size_t removed = earlier_run ? remove_leftovers(out, written) : 0;
  write_file_atomic((out / "results.json").string(), results.dump(2) + "\n");
  return removed;
}

}  // namespace sfx::detail
