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

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <boost/filesystem.hpp>

#include <sfx/core/registry.hpp>
#include <sfx/persistence/diagram_io.hpp>
#include <sfx/report/report.hpp>
#include <sfx/retrieval/metrics.hpp>

namespace sfx::detail {

namespace fs = boost::filesystem;
using ojson = nlohmann::ordered_json;

namespace {

// Runs f(0..n-1) on at most `threads` threads (0: all cores); the first exception propagates.
template <class F>
void parallel_each(std::size_t n, int threads, F f) {
  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  arena.execute([&] { tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) { f(i); }); });
}

}  // namespace

std::string descriptor_file_stem(const std::string& id) {
  std::string s;
  for (char c : id) s += (c == '/') ? std::string("__") : std::string(1, c);
  return s;
}

namespace {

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

// "queries" and every measure of the table, in its order.
void metrics_row(std::ostringstream& out, const RetrievalScores& s) {
  out << s.queries;
  for (const Metric& m : retrieval_metrics()) out << "," << fmt(m.value(s));
}
std::string metrics_header() {
  std::string h = "queries";
  for (const Metric& m : retrieval_metrics()) h += std::string(",") + m.name;
  return h;
}

// The headline measures' values, each as ",value".
void headline_cells(std::ostringstream& out, const RetrievalScores& s) {
  for (const Metric* m : headline_metrics()) out << "," << fmt(m->value(s));
}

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

}  // namespace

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
  for (const char* f : {"metrics.csv", "per_class.csv", "queries.csv", "sweep.csv", "fusion.csv", "robustness.csv",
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

namespace {

// Every output file this run writes, for the removal of an earlier run's leftovers.
using Written = std::set<std::string>;

void write_metric_tables(const RunResult& r, const fs::path& out, Written& written) {
  const Dataset& ds = r.dataset;
  std::ostringstream metrics, per_class;
  metrics << "descriptor,mapping,measuring,distance,models," << metrics_header() << "\n";
  per_class << "descriptor,class," << metrics_header() << "\n";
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
  // Per query (every labelled model of each descriptor, as in metrics.csv): which queries fail.
  std::ostringstream queries;
  queries << "descriptor,model,class";
  for (const Metric* m : query_metrics()) queries << "," << m->name;
  queries << "\n";
  for (const auto& d : r.descriptors)
    for (const auto& q : d.metrics.per_query) {
      const Model& m = ds.models[d.models[q.query]];
      queries << csv_escape(d.descriptor.id()) << "," << csv_escape(m.name) << ","
              << csv_escape(ds.class_names[static_cast<std::size_t>(m.label)]);
      for (const Metric* metric : query_metrics()) queries << "," << fmt(q.*(metric->query));
      queries << "\n";
    }
  for (const auto& [name, text] : {std::pair{"metrics.csv", metrics.str()}, std::pair{"per_class.csv", per_class.str()},
                                   std::pair{"queries.csv", queries.str()}}) {
    write_file_atomic((out / name).string(), text);
    written.insert((out / name).string());
  }
}

void write_sweep_table(const RunResult& r, const fs::path& out, Written& written) {
  if (!r.sweep.enabled) return;
  std::ostringstream sweep;
  sweep << "rank,descriptor,training_score,training_pr_area,test_queries";
  for (const Metric* m : headline_metrics()) sweep << ",test_" << m->name;
  sweep << "\n";
  for (std::size_t k = 0; k < r.sweep.ranking.size(); ++k) {
    const auto& e = r.sweep.ranking[k];
    sweep << k + 1 << "," << csv_escape(e.descriptor) << "," << fmt(e.training_score) << "," << fmt(e.training.pr_area);
    if (e.tested) {
      sweep << "," << e.test.queries;
      headline_cells(sweep, e.test);
    } else {
      sweep << std::string(1 + headline_metrics().size(), ',');  // beyond sweep.top_k: not reported on the test set
    }
    sweep << "\n";
  }
  write_file_atomic((out / "sweep.csv").string(), sweep.str());
  written.insert((out / "sweep.csv").string());
}

// fusion.csv: each fused descriptor's members, weights and (with a sweep) its test-set scores;
// its scores over all models are in metrics.csv like every descriptor's.
void write_fusion_table(const RunResult& r, const fs::path& out, Written& written) {
  if (r.fusions.empty()) return;
  std::ostringstream t;
  t << "fusion,members,normalize,weighting,weights,training_queries,test_queries";
  for (const Metric* m : headline_metrics()) t << ",training_" << m->name;
  for (const Metric* m : headline_metrics()) t << ",test_" << m->name;
  t << "\n";
  for (const auto& f : r.fusions) {
    std::string weights;
    for (double w : f.weights) weights += (weights.empty() ? "" : " ") + fmt(w);
    t << csv_escape(f.id) << "," << f.members.size() << "," << f.normalize << "," << csv_escape(f.weights_chosen) << ","
      << weights;
    if (f.tested) {
      t << "," << f.training.queries << "," << f.test.queries;
      headline_cells(t, f.training);
      headline_cells(t, f.test);
    } else {
      t << std::string(2 + 2 * headline_metrics().size(), ',');  // no sweep: no training and test sets
    }
    t << "\n";
  }
  write_file_atomic((out / "fusion.csv").string(), t.str());
  written.insert((out / "fusion.csv").string());
}

void write_robustness_tables(const RunResult& r, const fs::path& out, Written& written) {
  if (!r.robustness.enabled) return;
  const Dataset& ds = r.dataset;
  std::ostringstream rob, pairs;
  rob << "variant,descriptor,queries,identified,closer_than_class,mean_original_rank";
  for (const Metric* m : headline_metrics()) rob << ",clean_" << m->name << ",degraded_" << m->name;
  rob << "\n";
  // The two nearest distances are the original's, in the clean matrix (Table 1 compares them
  // with to_original); original_rank is in the copy's own ranked list.
  pairs << "variant,descriptor,model,to_original,original_nearest_same_class,original_nearest_other_class,"
           "original_rank\n";
  for (const auto& e : r.robustness.entries) {
    rob << csv_escape(e.variant) << "," << csv_escape(e.descriptor) << "," << e.models.size();
    if (e.models.empty()) {
      rob << std::string(3 + 2 * headline_metrics().size(), ',');  // no copy scored: empty, not zeros
    } else {
      rob << "," << fmt(e.identified) << "," << fmt(e.closer_than_class) << "," << fmt(e.mean_original_rank);
      for (const Metric* m : headline_metrics())
        rob << "," << fmt(m->value(e.clean)) << "," << fmt(m->value(e.degraded));
    }
    rob << "\n";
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

// One file per descriptor, independent, so written in parallel; the folder is made first.
void write_matrices(const RunResult& r, const fs::path& out, int threads, Written& written) {
  for (const auto& d : r.descriptors)
    for (const char* ext : {".txt", ".bin"})
      written.insert((out / "matrices" / (descriptor_file_stem(d.descriptor.id()) + ext)).string());
  fs::create_directories(out / "matrices");
  parallel_each(r.descriptors.size(), threads, [&](std::size_t i) {
    const auto& d = r.descriptors[i];
    std::vector<std::string> names;
    for (auto m : d.models) names.push_back(r.dataset.models[m].name);
    const std::string stem = descriptor_file_stem(d.descriptor.id());
    write_file_atomic((out / "matrices" / (stem + ".txt")).string(), matrix_text(d.matrix, names));
    write_file_atomic((out / "matrices" / (stem + ".bin")).string(), matrix_binary(d.matrix));
  });
}

// One file per descriptor and model, in parallel per descriptor; the folders are made first.
void write_diagrams(const Experiment& ex, const RunResult& r, const fs::path& out, int threads, Written& written) {
  const auto encoding =
      ex.output.binary_diagrams == "compact" ? DescriptorEncoding::compact_single : DescriptorEncoding::exact;
  const std::vector<std::string> stems = diagram_stems(r.dataset);
  for (const auto& d : r.descriptors) {
    if (!d.descriptor.is_size_function()) continue;
    fs::create_directories(out / "diagrams" / descriptor_file_stem(d.descriptor.id()));
    for (std::size_t m : d.models) {
      const std::string base = diagram_base(out, d, stems, m).string();
      if (ex.output.diagrams) written.insert(base + ".txt");
      if (!ex.output.binary_diagrams.empty()) written.insert(base + ".sfxd");
    }
  }
  parallel_each(r.descriptors.size(), threads, [&](std::size_t i) {
    const auto& d = r.descriptors[i];
    for (std::size_t k = 0; k < d.size_functions.size(); ++k) {
      const fs::path base = diagram_base(out, d, stems, d.models[k]);
      if (ex.output.diagrams) write_file_atomic(base.string() + ".txt", to_diagram_text(d.size_functions[k]));
      if (!ex.output.binary_diagrams.empty())
        write_file_atomic(base.string() + ".sfxd", encode_size_function(d.size_functions[k], encoding));
    }
  });
}

}  // namespace

std::size_t write_outputs(const Experiment& ex, const RunResult& r,
                          const std::vector<std::vector<nlohmann::json>>& graph_info, int threads) {
  const fs::path out(r.out_dir);
  const ojson results = results_json(ex, r, graph_info);
  // results.json is the record of a finished write: gone while the others are rewritten, back last.
  // Leftovers are only looked for where it shows that sfx wrote before (never in a user's folder
  // that merely holds a file called report.html).
  boost::system::error_code ec;
  const bool earlier_run = fs::is_regular_file(out / "results.json", ec);
  fs::remove(out / "results.json", ec);
  Written written;
  write_metric_tables(r, out, written);
  write_sweep_table(r, out, written);
  write_fusion_table(r, out, written);
  write_robustness_tables(r, out, written);
  if (ex.output.matrices) write_matrices(r, out, threads, written);
  if (ex.output.diagrams || !ex.output.binary_diagrams.empty()) write_diagrams(ex, r, out, threads, written);
  if (ex.output.report) {
    write_file_atomic((out / "report.html").string(), render_report(results, r));
    written.insert((out / "report.html").string());
  }
  const std::size_t removed = earlier_run ? remove_leftovers(out, written) : 0;
  write_file_atomic((out / "results.json").string(), results.dump(2) + "\n");
  return removed;
}

}  // namespace sfx::detail
