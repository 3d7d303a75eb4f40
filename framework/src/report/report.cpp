// render_report(): the results document and the run as one self-contained HTML page. Tables are
// written here as HTML; charts are Vega-Lite specs (report/charts.cpp) drawn in the page by the
// inlined Vega libraries (report/assets.hpp), so the page needs no file and no network.
#include <sfx/report/report.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <sstream>

#include <sfx/error.hpp>
#include <sfx/retrieval/metrics.hpp>

#include "report/assets.hpp"
#include "report/charts.hpp"
#include "report/html.hpp"

namespace sfx {

namespace {

using detail::ChartSeries;
using detail::fixed;
using detail::html_escape;
using detail::ojson;

constexpr std::size_t kMaxHeatmapModels = 500;  // 250k cells: still quick on a canvas
constexpr std::size_t kMaxDiagrams = 8;
constexpr std::size_t kMaxBarSeries = 10;
constexpr std::size_t kMaxRecallRanks = 12;  // N = 10 .. 120 as in the paper's Fig. 14
// A legend past a dozen entries is unreadable (and Vega warns): the line and bar charts draw the
// selected and fused descriptors and the best ones up to this many; the tables list them all.
constexpr std::size_t kMaxLegend = 12;
constexpr std::size_t kTopSeries = 10;

const ojson* member(const ojson& obj, const char* key) {
  if (!obj.is_object()) return nullptr;
  auto it = obj.find(key);
  return it == obj.end() ? nullptr : &*it;
}

std::string text_of(const ojson& obj, const char* key, const std::string& fallback = "") {
  const ojson* v = member(obj, key);
  if (!v || v->is_null()) return fallback;
  if (v->is_string()) return v->get<std::string>();
  return v->dump();
}

double number_of(const ojson* obj, const char* key) {
  if (!obj) return NAN;
  const ojson* v = member(*obj, key);
  return v && v->is_number() ? v->get<double>() : NAN;
}

std::string cell(double v, int decimals) { return "<td class=\"num\">" + fixed(v, decimals) + "</td>"; }

// The standard retrieval columns of a scores object: queries, then every measure of the table
// (sfx/retrieval/metrics.hpp), in its order.
std::string score_header() {
  std::string h = "<th>queries</th>";
  for (const Metric& m : retrieval_metrics()) h += std::string("<th>") + m.title + "</th>";
  return h;
}
std::string score_cells(const ojson* s) {
  if (s && s->is_null()) s = nullptr;  // not reported (a sweep entry beyond top_k): blank cells
  std::string out = "<td class=\"num\">" + (s ? text_of(*s, "queries", "0") : std::string()) + "</td>";
  for (const Metric& m : retrieval_metrics()) out += cell(number_of(s, m.name), m.decimals);
  return out;
}

std::string class_of(const Dataset& ds, std::size_t model) {
  const int label = ds.models[model].label;
  return label >= 0 && static_cast<std::size_t>(label) < ds.class_names.size() ? ds.class_names[label] : "distractor";
}

// Rounded to 4 significant digits: the heatmap is read by colour, its tooltip shows 4 digits.
ojson short_number(double v) {
  if (!std::isfinite(v)) return nullptr;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return std::strtod(buf, nullptr);
}

void check_descriptor(const DescriptorResult& d, const Dataset& ds) {
  const std::string id = d.descriptor.id();
  if (d.descriptor.is_size_function() && d.size_functions.size() != d.models.size())
    throw Error("render_report: descriptor '" + id + "' has " + std::to_string(d.models.size()) + " models but " +
                std::to_string(d.size_functions.size()) + " size functions");
  if (d.matrix.count != d.models.size() || d.matrix.values.size() != d.matrix.count * d.matrix.count)
    throw Error("render_report: descriptor '" + id + "' has " + std::to_string(d.models.size()) +
                " models but a distance matrix of size " + std::to_string(d.matrix.count) + " with " +
                std::to_string(d.matrix.values.size()) + " entries");
  for (std::size_t m : d.models)
    if (m >= ds.models.size())
      throw Error("render_report: descriptor '" + id + "' refers to model index " + std::to_string(m) +
                  " but the dataset has " + std::to_string(ds.models.size()) + " models");
}

// `must` (in that order, up to kMaxLegend), then `ranked` in order until kTopSeries of them are in or
// the legend is full; returned in `ranked` order with the rest of `must` after it.
std::vector<ChartSeries> pick_series(const std::vector<ChartSeries>& must, const std::vector<ChartSeries>& ranked) {
  std::vector<std::string> taken;
  auto has = [&](const std::string& l) { return std::find(taken.begin(), taken.end(), l) != taken.end(); };
  for (const auto& s : must)
    if (taken.size() < kMaxLegend && !has(s.label)) taken.push_back(s.label);
  std::size_t top = 0;
  for (const auto& s : ranked) {
    if (top == kTopSeries || taken.size() >= kMaxLegend) break;
    ++top;
    if (!has(s.label)) taken.push_back(s.label);
  }
  std::vector<ChartSeries> out;
  for (const auto& s : ranked)
    if (has(s.label)) out.push_back(s);
  for (const auto& s : must)
    if (has(s.label) && std::none_of(out.begin(), out.end(), [&](const ChartSeries& o) { return o.label == s.label; }))
      out.push_back(s);
  return out;
}

std::string shown_text(std::size_t shown, std::size_t total, const char* by) {
  if (shown >= total) return "every descriptor";
  return std::to_string(shown) + " of " + std::to_string(total) +
         " descriptors: the selected, the fused and the best by " + by + " (all in the metrics table)";
}

class PageBuilder {
 public:
  PageBuilder(const ojson& results, const RunResult& run) : results_(results), run_(run) {}

  std::string render();

 private:
  void add_chart(const std::string& id, ojson spec, const char* renderer = "svg", bool matrix = false) {
    charts_.push_back({{"id", id}, {"renderer", renderer}, {"matrix", matrix}, {"spec", std::move(spec)}});
    body_ << "<div class=\"chart\" id=\"" << html_escape(id) << "\"></div>\n";
  }

  void header();
  void retrieval_section();
  void sweep_section();
  void metrics_section();
  void grid_section();
  void heatmap_section();
  void diagrams_section();
  void robustness_section();
  void failures_section();
  void run_section();

  const ojson& results_;
  const RunResult& run_;
  std::ostringstream body_;
  ojson charts_ = ojson::array();
  ojson matrix_;    // compact matrix of the heatmap
  ojson pr_extra_;  // {chart, curves: {descriptor: pr_curve}}: the curves the selector can add
  const ojson* descriptors_ = nullptr;
  const ojson* sweep_ = nullptr;
  std::string selected_;  // descriptor id shown in the heatmap, per-class curves and diagrams
  const DescriptorResult* selected_run_ = nullptr;
  std::vector<ChartSeries> all_, test_, featured_;
  std::vector<ChartSeries> all_shown_, test_shown_;  // at most kMaxLegend each
  detail::Palette palette_{{}};
};

void PageBuilder::header() {
  const ojson* ex = member(results_, "experiment");
  const std::string name = ex ? text_of(*ex, "name") : "";
  const std::size_t models = run_.dataset.models.size();
  const std::size_t failed = member(results_, "failures") ? member(results_, "failures")->size() : 0;
  const ojson* cache = member(results_, "cache");
  const double total = number_of(member(results_, "timings"), "total");
  body_ << "<header><h1>" << html_escape(name.empty() ? std::string("sfx run") : name) << "</h1>\n<p class=\"meta\">";
  if (ex && !text_of(*ex, "file").empty())
    body_ << "experiment <code>" << html_escape(text_of(*ex, "file")) << "</code> · ";
  body_ << "sfx " << html_escape(text_of(results_, "sfx_version", "?")) << " · "
        << html_escape(text_of(results_, "schema", "?")) << "</p>\n<div class=\"cards\">";
  auto card = [&](const std::string& value, const std::string& label, bool warn = false) {
    body_ << "<div class=\"card" << (warn ? " warn" : "") << "\"><b>" << html_escape(value) << "</b><span>"
          << html_escape(label) << "</span></div>";
  };
  card(std::to_string(models), "models");
  card(std::to_string(run_.dataset.class_names.size()), "classes");
  card(std::to_string(descriptors_->size()), "descriptors");
  card(std::to_string(failed), failed == 1 ? "model failed" : "models failed", failed > 0);
  if (cache)
    card(text_of(*cache, "cached", "0") + " / " + text_of(*cache, "computed", "0"), "size functions cached / computed");
  if (std::isfinite(total)) card(fixed(total, 1) + " s", "total time");
  body_ << "</div>\n<nav>";
  const char* sections[][2] = {{"retrieval", "Retrieval"},     {"sweep", "Sweep"},
                               {"metrics", "Metrics"},         {"distances", "Distances"},
                               {"diagrams", "Size functions"}, {"robustness", "Robustness"},
                               {"failures", "Failures"},       {"run", "Run"}};
  for (const auto& s : sections) {
    if (std::string(s[0]) == "sweep" && !sweep_) continue;
    if (std::string(s[0]) == "robustness" && !member(results_, "robustness")) continue;
    body_ << "<a href=\"#" << s[0] << "\">" << s[1] << "</a>";
  }
  body_ << "</nav>\n<p id=\"sfx-status\" class=\"status\">Drawing the charts…</p>\n"
        << "<pre id=\"sfx-problems\" class=\"problems\" hidden></pre>\n"
        << "<noscript><p class=\"status\">The charts need JavaScript; the tables below are complete without "
           "it.</p></noscript>\n"
        << "</header>\n";
}

void PageBuilder::retrieval_section() {
  body_ << "<section id=\"retrieval\"><h2>Retrieval</h2>\n";
  if (all_.empty()) {
    body_ << "<p>No descriptor was computed, so there is nothing to rank.</p></section>\n";
    return;
  }
  body_ << "<p class=\"note\">Each chart says its queries: on <b>all models</b>, every labelled model is a query "
           "against all the others; on the <b>test set</b>, the models the sweep did not train on are queries "
           "against each other. Curves further up and to the right are better.";
  if (sweep_) body_ << " The thick lines are the descriptor selected by the sweep and the fused ones.";
  if (const ojson* dsj = member(results_, "dataset"))
    if (const ojson* models = member(*dsj, "models"); models && models->is_array() && models->size() <= 33)
      body_ << " E (the E-measure) scores the first 32 results only, so on a collection of " << models->size()
            << " models every ranked list fits in them and E is the same for every descriptor.";
  body_ << "</p>\n<div class=\"row\">\n";
  if (sweep_ && !test_.empty()) {
    const std::string n = text_of(*sweep_, "test_models", "?");
    add_chart("chart-pr-test",
              detail::pr_chart("Precision–recall on the test set",
                               n + " test models; " + shown_text(test_shown_.size(), test_.size(), "sweep rank"),
                               test_shown_, palette_));
  }
  add_chart("chart-pr-all", detail::pr_chart("Precision–recall, all models",
                                             "every model; " + shown_text(all_shown_.size(), all_.size(), "PR area"),
                                             all_shown_, palette_));
  body_ << "</div>\n";
  if (all_shown_.size() < all_.size()) {
    // The other curves, for the selector below the chart (plain script in the page, no network).
    ojson curves = ojson::object();
    body_ << "<p class=\"note\"><label>Add a descriptor to the all-models chart: <select id=\"sfx-pr-add\">"
             "<option value=\"\">(none)</option>";
    for (const auto& d : all_) {
      if (std::any_of(all_shown_.begin(), all_shown_.end(), [&](const ChartSeries& s) { return s.label == d.label; }))
        continue;
      const ojson* curve = d.scores ? member(*d.scores, "pr_curve") : nullptr;
      if (!curve || !curve->is_array()) continue;
      curves[d.label] = *curve;
      body_ << "<option>" << html_escape(d.label) << "</option>";
    }
    body_ << "</select></label> (drawn in black)</p>\n";
    pr_extra_ = {{"chart", "chart-pr-all"}, {"curves", curves}};
  }
  std::string scope = sweep_ ? "test set" : "all models";
  if (!sweep_ && all_.size() > featured_.size())
    scope += "; the " + std::to_string(featured_.size()) + " best of " + std::to_string(all_.size()) + " by PR area";
  add_chart("chart-recall", detail::recall_chart(featured_, palette_, kMaxRecallRanks, scope));
  body_ << "<div class=\"row\">\n";
  add_chart("chart-average-rank",
            detail::score_bar_chart("Average rank",
                                    "mean rank of the query's class members; lower is better (paper "
                                    "Fig. 15a; " +
                                        scope + ")",
                                    "average_rank", "average rank", featured_, palette_));
  add_chart("chart-last-place", detail::score_bar_chart("Last-place ranking",
                                                        "1 − (rank of the last relevant − R) / (N − R); higher is "
                                                        "better (paper Fig. 15b; " +
                                                            scope + ")",
                                                        "last_place", "last place", featured_, palette_));
  body_ << "</div>\n";
  for (const auto& d : *descriptors_) {
    if (text_of(d, "id") != selected_) continue;
    const ojson* metrics = member(d, "metrics");
    const ojson* per_class = metrics ? member(*metrics, "per_class") : nullptr;
    if (per_class && per_class->is_object() && !per_class->empty())
      add_chart("chart-pr-class",
                detail::class_pr_chart("Precision–recall per class: " + selected_ + " (all models)", *per_class));
  }
  grid_section();
  body_ << "</section>\n";
}

void PageBuilder::sweep_section() {
  if (!sweep_) return;
  const ojson& sw = *sweep_;
  const ojson* training = member(sw, "training_models");
  const std::size_t ntrain = training && training->is_array() ? training->size() : 0;
  body_ << "<section id=\"sweep\"><h2>Sweep</h2>\n<p class=\"note\">Descriptors ranked by <b>"
        << html_escape(text_of(sw, "criterion", "?")) << "</b> on " << ntrain << " training models, then scored on "
        << html_escape(text_of(sw, "test_models", "?")) << " test models";
  // Equal counts are the usual 50/50 split of small classes: only the flag says there was none.
  if (const ojson* held_out = member(sw, "held_out"); held_out && held_out->is_boolean() && !held_out->get<bool>())
    body_ << " (no training set was given: ranked and scored on the same models)";
  if (text_of(sw, "criterion_better") == "lower") body_ << "; for this criterion lower is better";
  body_ << ". Selected: <b>" << html_escape(text_of(sw, "selected", "none")) << "</b>";
  if (const ojson* tied = member(sw, "selected_tied_with"); tied && tied->is_array() && !tied->empty()) {
    std::string names;
    for (std::size_t k = 0; k < tied->size(); ++k)
      names += (k ? ", " : "") + ((*tied)[k].is_string() ? (*tied)[k].get<std::string>() : std::string("?"));
    body_ << ", tied on the training set with " << tied->size() << " more (" << html_escape(names)
          << "): the first in experiment order was taken";
  }
  body_ << ".</p>\n";
  body_ << "<table><thead><tr><th>rank</th><th>descriptor</th><th>training score</th><th>training PR area</th>"
        << score_header() << "</tr></thead><tbody>\n";
  const ojson* ranking = member(sw, "ranking");
  if (ranking && ranking->is_array())
    for (const auto& e : *ranking) {
      const bool first = text_of(e, "rank") == "1";
      body_ << "<tr" << (first ? " class=\"selected\"" : "") << "><td class=\"num\">" << html_escape(text_of(e, "rank"))
            << "</td><td>" << html_escape(text_of(e, "descriptor")) << "</td>"
            << cell(number_of(&e, "training_score"), 4) << cell(number_of(member(e, "training"), "pr_area"), 3)
            << score_cells(member(e, "test")) << "</tr>\n";
    }
  // Fused descriptors (`fusion:`): scored on the same test set.
  if (const ojson* fusions = member(results_, "fusions"); fusions && fusions->is_array())
    for (const auto& f : *fusions) {
      if (!member(f, "test") || member(f, "test")->is_null()) continue;
      const ojson* of = member(f, "members");
      const std::size_t k = of && of->is_array() ? of->size() : 0;
      body_ << "<tr class=\"combined\"><td>–</td><td>fusion " << html_escape(text_of(f, "id")) << ": " << k
            << " members, " << html_escape(text_of(f, "normalize")) << " normalised, weights "
            << html_escape(text_of(f, "weights_chosen")) << "</td><td></td>"
            << cell(number_of(member(f, "training"), "pr_area"), 3) << score_cells(member(f, "test")) << "</tr>\n";
    }
  body_ << "</tbody></table>\n<p class=\"note\">Test columns: PR area, nearest neighbour, first and second tier, "
           "E-measure and DCG on the test set.</p></section>\n";
}

void PageBuilder::metrics_section() {
  body_ << "<section id=\"metrics\"><h2>Metrics</h2>\n";
  if (descriptors_->empty()) {
    body_ << "<p>No descriptor was computed.</p></section>\n";
    return;
  }
  body_ << "<p class=\"note\">Each descriptor over all its models. Size-function statistics are means per model "
           "(cornerpoints and cornerlines counted with multiplicity); bytes are the exact binary form's mean, "
           "compact the largest binary32 form (within 2^-24 of the largest value).</p>\n"
        << "<table><thead><tr><th>descriptor</th><th>models</th>" << score_header()
        << "<th>cornerpoints</th><th>cornerlines</th><th>bytes</th><th>compact, max</th></tr></thead><tbody>\n";
  for (const auto& d : *descriptors_) {
    const std::string id = text_of(d, "id");
    body_ << "<tr" << (sweep_ && id == selected_ ? " class=\"selected\"" : "") << "><td>" << html_escape(id)
          << "</td><td class=\"num\">" << html_escape(text_of(d, "models")) << "</td>"
          << score_cells(member(d, "metrics")) << cell(number_of(&d, "mean_cornerpoints"), 1)
          << cell(number_of(&d, "mean_cornerlines"), 1) << cell(number_of(&d, "mean_descriptor_bytes"), 0)
          << cell(number_of(&d, "max_compact_descriptor_bytes"), 0) << "</tr>\n";
  }
  body_ << "</tbody></table>\n";
  for (const auto& d : *descriptors_) {
    const std::string id = text_of(d, "id");
    const ojson* metrics = member(d, "metrics");
    const ojson* per_class = metrics ? member(*metrics, "per_class") : nullptr;
    if (!per_class || !per_class->is_object() || per_class->empty()) continue;
    body_ << "<details" << (id == selected_ ? " open" : "") << "><summary>Per class: " << html_escape(id)
          << "</summary>\n<table><thead><tr><th>class</th>" << score_header() << "</tr></thead><tbody>\n";
    for (const auto& [cls, scores] : per_class->items())
      body_ << "<tr><td>" << html_escape(cls) << "</td>" << score_cells(&scores) << "</tr>\n";
    body_ << "</tbody></table></details>\n";
  }
  body_ << "</section>\n";
}

// Size-function descriptors of each distance on a mapping x measuring grid: which combinations
// work, at a glance, however many descriptors the run has.
void PageBuilder::grid_section() {
  std::vector<std::string> distances;
  for (const auto& d : *descriptors_)
    if (text_of(d, "kind") == "size-function" && !text_of(d, "distance").empty() &&
        std::find(distances.begin(), distances.end(), text_of(d, "distance")) == distances.end())
      distances.push_back(text_of(d, "distance"));
  if (distances.empty()) return;
  body_ << "<h3>By mapping and measuring</h3>\n<p class=\"note\">Size-function descriptors by mapping and "
           "measuring, one chart per distance (all "
           "models; brighter is better; every panel has its own colour scale). Hover a cell for its "
           "scores.</p>\n";
  for (std::size_t k = 0; k < distances.size(); ++k) {
    ojson cells = ojson::array();
    std::vector<std::string> mappings, measurings;
    for (const auto& d : *descriptors_) {
      if (text_of(d, "kind") != "size-function" || text_of(d, "distance") != distances[k]) continue;
      const std::string mapping = text_of(d, "mapping"), measuring = text_of(d, "measuring");
      if (std::find(mappings.begin(), mappings.end(), mapping) == mappings.end()) mappings.push_back(mapping);
      if (std::find(measurings.begin(), measurings.end(), measuring) == measurings.end())
        measurings.push_back(measuring);
      const ojson* m = member(d, "metrics");
      cells.push_back({{"descriptor", text_of(d, "id")},
                       {"mapping", mapping},
                       {"measuring", measuring},
                       {"pr_area", short_number(number_of(m, "pr_area"))},
                       {"nn", short_number(number_of(m, "nn"))},
                       {"ft", short_number(number_of(m, "ft"))}});
    }
    add_chart(
        "chart-grid-" + std::to_string(k),
        detail::descriptor_grid_chart("Mapping × measuring, distance " + distances[k],
                                      std::to_string(cells.size()) + " descriptors", cells, mappings, measurings));
  }
}

void PageBuilder::heatmap_section() {
  body_ << "<section id=\"distances\"><h2>Distances</h2>\n";
  if (!selected_run_ || selected_run_->models.size() < 2) {
    body_ << "<p>No distance matrix to show (fewer than two models have a size function).</p></section>\n";
    return;
  }
  const DescriptorResult& d = *selected_run_;
  const Dataset& ds = run_.dataset;
  // Rows in class order (distractors last) so each class is a block on the diagonal.
  std::vector<std::size_t> order(d.models.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  auto rank = [&](std::size_t k) {
    const int label = ds.models[d.models[k]].label;
    return label < 0 ? static_cast<long>(ds.class_names.size()) : static_cast<long>(label);
  };
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return rank(a) < rank(b); });
  const std::size_t total = order.size();
  if (total > kMaxHeatmapModels) {  // evenly spaced sample, still in class order
    std::vector<std::size_t> sample;
    for (std::size_t k = 0; k < kMaxHeatmapModels; ++k) sample.push_back(order[k * total / kMaxHeatmapModels]);
    order = sample;
  }
  const std::size_t n = order.size();
  ojson names = ojson::array(), classes = ojson::array(), rows = ojson::array();
  std::vector<detail::ClassBlock> blocks;
  std::vector<double> finite;
  for (std::size_t r = 0; r < n; ++r) {
    const std::size_t model = d.models[order[r]];
    const std::string cls = class_of(ds, model);
    names.push_back(ds.models[model].name);
    classes.push_back(cls);
    if (blocks.empty() || blocks.back().name != cls) blocks.push_back({cls, 0});
    ++blocks.back().size;
    ojson row = ojson::array();
    for (std::size_t c = 0; c < n; ++c) {
      const double v = d.matrix(order[r], order[c]);
      row.push_back(short_number(v));
      if (r != c && std::isfinite(v)) finite.push_back(v);
    }
    rows.push_back(std::move(row));
  }
  double color_max = 1;
  if (!finite.empty()) {
    const std::size_t at = std::min(finite.size() - 1, finite.size() * 98 / 100);
    std::nth_element(finite.begin(), finite.begin() + static_cast<long>(at), finite.end());
    if (finite[at] > 0) color_max = finite[at];
  }
  matrix_ = {{"descriptor", d.descriptor.id()}, {"names", names}, {"classes", classes}, {"rows", rows}};
  std::string subtitle = d.descriptor.id() + "; models grouped by class";
  if (n < total)
    subtitle +=
        "; every " + fixed(static_cast<double>(total) / n, 1) + "th of " + std::to_string(total) + " models shown";
  body_ << "<p class=\"note\">Distance between every two models under the " << (sweep_ ? "selected" : "first")
        << " descriptor; dark is close. The colour scale stops at the 98th percentile (" << fixed(color_max, 4)
        << "); grey cells are +∞ (size functions with a different number of cornerlines). Hover a cell for the "
           "models and their classes.</p>\n";
  add_chart("chart-heatmap", detail::heatmap_chart("Distance matrix", subtitle, n, blocks, color_max), "canvas", true);
  body_ << "</section>\n";
}

void PageBuilder::diagrams_section() {
  body_ << "<section id=\"diagrams\"><h2>Size functions</h2>\n";
  if (!selected_run_ || selected_run_->models.empty() || selected_run_->size_functions.empty()) {
    body_ << "<p>No size function to show.</p></section>\n";
    return;
  }
  const DescriptorResult& d = *selected_run_;
  const Dataset& ds = run_.dataset;
  // One model per class in turn (round robin), so the diagrams show how the classes differ.
  std::map<long, std::vector<std::size_t>> by_class;
  for (std::size_t k = 0; k < d.models.size(); ++k) {
    const int label = ds.models[d.models[k]].label;
    by_class[label < 0 ? static_cast<long>(ds.class_names.size()) : label].push_back(k);
  }
  std::vector<std::size_t> picked;
  for (std::size_t round = 0; picked.size() < kMaxDiagrams; ++round) {
    bool any = false;
    for (const auto& [label, ks] : by_class)
      if (round < ks.size() && picked.size() < kMaxDiagrams) picked.push_back(ks[round]), any = true;
    if (!any) break;
  }
  double lo = INFINITY, hi = -INFINITY;
  std::uint32_t max_mult = 1;
  for (std::size_t k : picked) {
    for (const auto& p : d.size_functions[k].cornerpoints) {
      lo = std::min(lo, p.x), hi = std::max(hi, p.y);
      max_mult = std::max(max_mult, p.multiplicity);
    }
    for (const auto& l : d.size_functions[k].cornerlines) lo = std::min(lo, l.x), hi = std::max(hi, l.x);
  }
  if (!std::isfinite(lo) || !std::isfinite(hi)) lo = 0, hi = 1;
  const double pad = hi > lo ? 0.06 * (hi - lo) : std::max(0.5, 0.1 * std::abs(lo));
  lo -= pad, hi += pad;
  body_ << "<p class=\"note\">" << html_escape(d.descriptor.id())
        << ": cornerpoints (x, y) are circles sized by multiplicity, cornerlines x = a are red vertical lines, the "
           "dashed line is the diagonal x = y (paper Fig. 8, 9). All diagrams share their axes.</p>\n<div "
           "class=\"grid\">\n";
  for (std::size_t j = 0; j < picked.size(); ++j) {
    const std::size_t k = picked[j];
    const SizeFunction& sf = d.size_functions[k];
    std::size_t points = 0, lines = 0;
    for (const auto& p : sf.cornerpoints) points += p.multiplicity;
    for (const auto& l : sf.cornerlines) lines += l.multiplicity;
    const std::string subtitle = class_of(ds, d.models[k]) + " · " + std::to_string(points) + " cornerpoints, " +
                                 std::to_string(lines) + (lines == 1 ? " cornerline" : " cornerlines");
    add_chart("chart-sf-" + std::to_string(j),
              detail::size_function_chart(ds.models[d.models[k]].name, subtitle, sf, lo, hi, max_mult));
  }
  body_ << "</div></section>\n";
}

// Paper §7.2 / Table 1: each damaged (and repaired) copy queries the clean models in place of its
// original; its scores stand beside the clean scores of the same queries.
void PageBuilder::robustness_section() {
  const ojson* rob = member(results_, "robustness");
  if (!rob) return;
  body_ << "<section id=\"robustness\"><h2>Robustness</h2>\n<p class=\"note\">Each variant damages (and "
           "optionally repairs) copies of the models; a copy then queries the clean collection in place of its "
           "original, so its relevant items are the original's. <b>identified</b>: the original ranks first; "
           "<b>closer than class</b>: the copy is nearer its original than the original's nearest class-mate "
           "(the paper's Table 1 claim).</p>\n";
  const ojson* variants = member(*rob, "variants");
  if (variants && variants->is_array()) {
    body_ << "<table><thead><tr><th>variant</th><th>degrade</th><th>repair</th><th>copies</th><th>failed</th>"
             "</tr></thead><tbody>\n";
    auto steps_text = [](const ojson* steps) {
      std::string out;
      if (!steps || !steps->is_array()) return out;
      for (const auto& st : *steps) out += (out.empty() ? "" : ", ") + text_of(st, "step");
      return out;
    };
    for (const auto& v : *variants) {
      std::size_t copies = 0, failed = 0;
      if (const ojson* ms = member(v, "models"))
        for (const auto& m : *ms) ++copies, failed += m.value("ok", false) ? 0 : 1;
      body_ << "<tr><td>" << html_escape(text_of(v, "name")) << "</td><td>"
            << html_escape(steps_text(member(v, "degrade"))) << "</td><td>"
            << html_escape(steps_text(member(v, "preprocess"))) << "</td><td class=\"num\">" << copies
            << "</td><td class=\"num\">" << failed << "</td></tr>\n";
    }
    body_ << "</tbody></table>\n";
  }
  body_ << "<table><thead><tr><th>variant</th><th>descriptor</th><th>queries</th><th>identified</th>"
           "<th>closer than class</th><th>mean rank of original</th><th>PR area clean</th><th>PR area variant</th>"
           "<th>NN clean</th><th>NN variant</th><th>FT clean</th><th>FT variant</th></tr></thead><tbody>\n";
  if (const ojson* entries = member(*rob, "entries"))
    for (const auto& e : *entries) {
      const ojson* c = member(e, "clean");
      const ojson* g = member(e, "degraded");
      body_ << "<tr><td>" << html_escape(text_of(e, "variant")) << "</td><td>" << html_escape(text_of(e, "descriptor"))
            << "</td><td class=\"num\">" << html_escape(text_of(e, "queries")) << "</td>"
            << cell(number_of(&e, "identified"), 3) << cell(number_of(&e, "closer_than_class"), 3)
            << cell(number_of(&e, "mean_original_rank"), 2) << cell(number_of(c, "pr_area"), 3)
            << cell(number_of(g, "pr_area"), 3) << cell(number_of(c, "nn"), 3) << cell(number_of(g, "nn"), 3)
            << cell(number_of(c, "ft"), 3) << cell(number_of(g, "ft"), 3) << "</tr>\n";
    }
  body_ << "</tbody></table></section>\n";
}

void PageBuilder::failures_section() {
  body_ << "<section id=\"failures\"><h2>Failures</h2>\n";
  const ojson* failures = member(results_, "failures");
  if (!failures || !failures->is_array() || failures->empty()) {
    body_ << "<p>No model failed.</p></section>\n";
    return;
  }
  body_ << "<p class=\"note\">" << failures->size() << (failures->size() == 1 ? " model" : " models")
        << " failed; a failed model is left out of every descriptor that needs it.</p>\n"
        << "<table><thead><tr><th>model</th><th>stage</th><th>instance "
           "(plugin)</th><th>reason</th></tr></thead><tbody>\n";
  for (const auto& f : *failures) {
    // "area (area) on f1": the instance, its plugin, and the mapping whose G^f it measured.
    std::string where = text_of(f, "instance");
    if (const std::string plugin = text_of(f, "plugin"); !plugin.empty()) where += " (" + plugin + ")";
    if (const std::string mapping = text_of(f, "mapping"); !mapping.empty())
      where += where.empty() ? mapping : " on " + mapping;
    body_ << "<tr><td>" << html_escape(text_of(f, "model")) << "</td><td>" << html_escape(text_of(f, "stage"))
          << "</td><td>" << html_escape(where) << "</td><td class=\"msg\">" << html_escape(text_of(f, "message"))
          << "</td></tr>\n";
  }
  body_ << "</tbody></table></section>\n";
}

void PageBuilder::run_section() {
  body_ << "<section id=\"run\"><h2>Run</h2>\n<div class=\"row\">\n";
  if (const ojson* timings = member(results_, "timings"); timings && timings->is_object() && !timings->empty()) {
    body_ << "<table class=\"small\"><thead><tr><th>stage</th><th>seconds</th></tr></thead><tbody>\n";
    for (const auto& [stage, v] : timings->items())
      if (stage != "total")
        body_ << "<tr><td>" << html_escape(stage) << "</td>" << cell(v.is_number() ? v.get<double>() : NAN, 2)
              << "</tr>\n";
    if (const ojson* t = member(*timings, "total"))
      body_ << "<tr class=\"total\"><td>total</td>" << cell(t->is_number() ? t->get<double>() : NAN, 2) << "</tr>\n";
    body_ << "</tbody></table>\n";
  }
  if (const ojson* cache = member(results_, "cache"))
    body_ << "<table class=\"small\"><thead><tr><th>size functions</th><th>count</th></tr></thead><tbody>"
          << "<tr><td>taken from the cache</td><td class=\"num\">" << html_escape(text_of(*cache, "cached", "0"))
          << "</td></tr><tr><td>computed</td><td class=\"num\">" << html_escape(text_of(*cache, "computed", "0"))
          << "</td></tr></tbody></table>\n";
  body_ << "</div>\n";
  if (const ojson* plugins = member(results_, "plugins"); plugins && plugins->is_array() && !plugins->empty()) {
    body_ << "<table><thead><tr><th>instance</th><th>kind</th><th>plugin</th><th>version</th><th>library</th>"
             "<th>parameters</th></tr></thead><tbody>\n";
    for (const auto& p : *plugins) {
      std::string params;
      if (const ojson* ps = member(p, "params"); ps && ps->is_object())
        for (const auto& [k, v] : ps->items())
          params += (params.empty() ? "" : ", ") + k + " = " + (v.is_string() ? v.get<std::string>() : v.dump());
      body_ << "<tr><td>" << html_escape(text_of(p, "id")) << "</td><td>" << html_escape(text_of(p, "kind"))
            << "</td><td>" << html_escape(text_of(p, "plugin")) << "</td><td>" << html_escape(text_of(p, "version"))
            << "</td><td><code>" << html_escape(text_of(p, "library")) << "</code></td><td>" << html_escape(params)
            << "</td></tr>\n";
    }
    body_ << "</tbody></table>\n";
  }
  if (const ojson* ex = member(results_, "experiment"); ex && !text_of(*ex, "skeleton").empty())
    body_ << "<p class=\"note\">Skeleton: <code>" << html_escape(text_of(*ex, "skeleton")) << "</code></p>\n";
  if (const ojson* dsj = member(results_, "dataset"); dsj && !text_of(*dsj, "root").empty())
    body_ << "<p class=\"note\">Dataset: <code>" << html_escape(text_of(*dsj, "root")) << "</code></p>\n";
  body_ << "</section>\n";
}

const char* const kStyle = R"css(
:root { --ink: #1f2933; --muted: #5f6b7a; --line: #d9dee5; --band: #f3f5f8; --accent: #2f6690; }
* { box-sizing: border-box; }
body { margin: 0; font: 14px/1.45 system-ui, -apple-system, "Segoe UI", Roboto, "DejaVu Sans", sans-serif;
       color: var(--ink); background: #fff; }
header { background: var(--band); border-bottom: 1px solid var(--line); padding: 18px 32px 10px; }
h1 { margin: 0 0 4px; font-size: 24px; }
h2 { font-size: 19px; margin: 0 0 10px; padding-bottom: 4px; border-bottom: 2px solid var(--accent); }
section { padding: 18px 32px 8px; }
.meta, .note { color: var(--muted); margin: 4px 0 10px; }
.cards { display: flex; flex-wrap: wrap; gap: 10px; margin: 10px 0; }
.card { background: #fff; border: 1px solid var(--line); border-radius: 6px; padding: 6px 14px; min-width: 110px; }
.card b { display: block; font-size: 18px; }
.card span { color: var(--muted); font-size: 12px; }
.card.warn { border-color: #d9822b; background: #fff6ec; }
nav a { margin-right: 14px; color: var(--accent); text-decoration: none; font-weight: 600; }
nav a:hover { text-decoration: underline; }
.status { color: var(--muted); font-size: 12px; margin: 8px 0 0; }
.problems { color: #a61b1b; background: #fdecec; padding: 8px; white-space: pre-wrap; }
.row { display: flex; flex-wrap: wrap; gap: 24px; align-items: flex-start; }
.grid { display: flex; flex-wrap: wrap; gap: 12px; }
.chart { margin: 8px 0 14px; }
table { border-collapse: collapse; margin: 6px 0 14px; font-size: 13px; }
th, td { border: 1px solid var(--line); padding: 3px 8px; text-align: left; vertical-align: top; }
th { background: var(--band); font-weight: 600; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
td.msg { max-width: 640px; }
tbody tr:nth-child(even) { background: #fafbfc; }
tr.selected td { background: #e5f0f9; font-weight: 600; }
tr.combined td, tr.total td { background: #f1f1f1; font-style: italic; }
table.small { font-size: 12px; }
details { margin: 4px 0; }
summary { cursor: pointer; color: var(--accent); font-weight: 600; }
code { font-size: 12px; }
footer { color: var(--muted); font-size: 12px; padding: 16px 32px 24px; border-top: 1px solid var(--line); }
)css";

// Draws every chart with vega-embed and reports any error or warning on the page itself (and in
// body[data-sfx-*] attributes, which scripts/check_report.sh reads from the rendered DOM).
const char* const kScript = R"js(
(function () {
  'use strict';
  var problems = [];
  function problem(text) {
    problems.push(String(text));
    var el = document.getElementById('sfx-problems');
    el.hidden = false;
    el.textContent = 'Problems while drawing the charts:\n' + problems.join('\n');
    document.body.setAttribute('data-sfx-problems', String(problems.length));
  }
  ['error', 'warn'].forEach(function (level) {
    var original = console[level].bind(console);
    console[level] = function () {
      problem(level + ': ' + Array.prototype.map.call(arguments, String).join(' '));
      original.apply(null, arguments);
    };
  });
  window.addEventListener('error', function (e) { problem('error: ' + e.message); });
  window.addEventListener('unhandledrejection', function (e) { problem('error: ' + (e.reason && e.reason.message || e.reason)); });
  var status = document.getElementById('sfx-status');
  if (typeof vegaEmbed !== 'function') { problem('the plotting library did not load'); return; }
  var data = JSON.parse(document.getElementById('sfx-data').textContent);
  function cells(m) {
    var out = [], n = m.names.length;
    for (var r = 0; r < n; ++r)
      for (var c = 0; c < n; ++c)
        out.push({r: r, c: c, d: m.rows[r][c], a: m.names[r], b: m.names[c], ca: m.classes[r], cb: m.classes[c]});
    return out;
  }
  // The selector under the all-models PR chart redraws it with one more curve, from a copy of
  // the spec taken before the first drawing.
  var extra = data.pr_extra, select = document.getElementById('sfx-pr-add');
  if (extra && select) {
    var base = null;
    data.charts.forEach(function (c) { if (c.id === extra.chart) base = JSON.stringify(c.spec); });
    select.addEventListener('change', function () {
      var spec = JSON.parse(base), id = select.value;
      if (id && extra.curves[id]) {
        extra.curves[id].forEach(function (p) {
          spec.data.values.push({descriptor: id, recall: p[0], precision: p[1], highlight: true});
        });
        spec.encoding.color.scale.domain.push(id);
        spec.encoding.color.scale.range.push('#000000');
      }
      vegaEmbed('#' + extra.chart, spec, {actions: false, mode: 'vega-lite', renderer: 'svg'})
        .catch(function (err) { problem(extra.chart + ': ' + (err && err.message || err)); });
    });
  }
  var drawn = 0;
  var jobs = data.charts.map(function (chart) {
    var spec = chart.spec;
    if (chart.matrix) spec.datasets = {matrix: cells(data.matrix)};
    return vegaEmbed('#' + chart.id, spec, {actions: false, mode: 'vega-lite', renderer: chart.renderer})
      .then(function () { ++drawn; document.getElementById(chart.id).setAttribute('data-rendered', 'true'); })
      .catch(function (err) { problem(chart.id + ': ' + (err && err.message || err)); });
  });
  Promise.all(jobs).then(function () {
    status.textContent = drawn + ' of ' + data.charts.length + ' charts drawn.';
    document.body.setAttribute('data-sfx-rendered', String(drawn));
    document.body.setAttribute('data-sfx-charts', String(data.charts.length));
    var v = document.getElementById('sfx-versions');
    if (v) v.textContent = 'Charts drawn with Vega ' + vega.version + ', Vega-Lite ' + vegaLite.version +
      ' and vega-embed ' + vegaEmbed.version + ' (BSD-3-Clause), inlined in this page.';
  });
})();
)js";

std::string PageBuilder::render() {
  if (!results_.is_object())
    throw Error("render_report: the results document is " + std::string(results_.type_name()) +
                ", expected the object written by results_json (schema sfx-results/1)");
  descriptors_ = member(results_, "descriptors");
  if (!descriptors_ || !descriptors_->is_array())
    throw Error("render_report: the results document has no 'descriptors' array (expected schema sfx-results/1)");
  for (const auto& d : *descriptors_)
    if (!d.is_object() || !member(d, "id") || !member(d, "id")->is_string())
      throw Error("render_report: an entry of 'descriptors' has no string 'id' (expected schema sfx-results/1)");
  if (const ojson* sw = member(results_, "sweep"); sw && sw->is_object()) sweep_ = sw;
  for (const auto& d : run_.descriptors) check_descriptor(d, run_.dataset);

  // The descriptor the page looks at closely: the sweep's choice, else the first one.
  if (sweep_) selected_ = text_of(*sweep_, "selected");
  if (selected_.empty() && !descriptors_->empty()) selected_ = text_of(descriptors_->front(), "id");
  for (const auto& d : run_.descriptors)
    if (d.descriptor.id() == selected_) selected_run_ = &d;
  if (!selected_run_ && !run_.descriptors.empty()) selected_run_ = &run_.descriptors.front();

  for (const auto& d : *descriptors_)
    all_.push_back({text_of(d, "id"), member(d, "metrics"), sweep_ && text_of(d, "id") == selected_});
  std::vector<std::string> fused;  // results "fusions" and descriptors of kind fusion
  if (const ojson* fusions = member(results_, "fusions"); fusions && fusions->is_array())
    for (const auto& f : *fusions) fused.push_back(text_of(f, "id"));
  for (const auto& d : *descriptors_)
    if (text_of(d, "kind") == "fusion" && std::find(fused.begin(), fused.end(), text_of(d, "id")) == fused.end())
      fused.push_back(text_of(d, "id"));
  const auto is_fused = [&](const std::string& id) { return std::find(fused.begin(), fused.end(), id) != fused.end(); };

  // All models: the selected, the fused, then the best by PR area, in that order of precedence.
  {
    std::vector<ChartSeries> by_area = all_;
    std::stable_sort(by_area.begin(), by_area.end(), [](const ChartSeries& a, const ChartSeries& b) {
      const double x = number_of(a.scores, "pr_area"), y = number_of(b.scores, "pr_area");
      return (std::isnan(y) ? -1.0 : y) < (std::isnan(x) ? -1.0 : x);
    });
    std::vector<ChartSeries> must;
    for (const auto& s : all_)
      if (s.label == selected_ && sweep_) must.push_back(s);
    for (const auto& s : all_)
      if (is_fused(s.label) && s.label != selected_) must.push_back(s);
    all_shown_ = pick_series(must, by_area);
  }
  std::vector<std::string> colour_order;
  if (sweep_) {
    if (const ojson* ranking = member(*sweep_, "ranking"); ranking && ranking->is_array())
      for (const auto& e : *ranking) {
        const ojson* test = member(e, "test");
        if (!test || test->is_null()) continue;  // beyond sweep.top_k: not scored on the test set
        test_.push_back({text_of(e, "descriptor"), test, text_of(e, "rank") == "1"});
      }
    const std::size_t ranked = test_.size();
    std::vector<ChartSeries> fused_test;
    if (const ojson* fusions = member(results_, "fusions"); fusions && fusions->is_array())
      for (const auto& f : *fusions)
        if (const ojson* test = member(f, "test"); test && !test->is_null()) {
          test_.push_back({text_of(f, "id"), test, true});
          fused_test.push_back(test_.back());
        }
    std::vector<ChartSeries> must = fused_test;
    if (ranked) must.insert(must.begin(), test_.front());
    // Shown in rank order, the fused after the ranked ones.
    std::vector<ChartSeries> ranked_only(test_.begin(), test_.begin() + static_cast<long>(ranked));
    test_shown_ = pick_series(must, ranked_only);
    for (std::size_t k = 0; k < test_.size(); ++k)
      if ((k < 5 || k >= ranked) && featured_.size() < kMaxLegend) featured_.push_back(test_[k]);
    for (const auto& s : fused_test) colour_order.push_back(s.label);
    for (const auto& s : test_shown_) colour_order.push_back(s.label);
  } else {
    featured_ = all_;
    std::stable_sort(featured_.begin(), featured_.end(), [](const ChartSeries& a, const ChartSeries& b) {
      const double x = number_of(a.scores, "pr_area"), y = number_of(b.scores, "pr_area");
      return (std::isnan(y) ? -1.0 : y) < (std::isnan(x) ? -1.0 : x);
    });
    if (featured_.size() > kMaxBarSeries) featured_.resize(kMaxBarSeries);
    for (const auto& s : featured_) colour_order.push_back(s.label);
  }
  // The drawn series first, so the palette's 20 colours go to them before the rest.
  for (const auto& s : all_shown_) colour_order.push_back(s.label);
  for (const auto& s : all_) colour_order.push_back(s.label);
  {
    std::vector<std::string> unique;
    for (const auto& l : colour_order)
      if (std::find(unique.begin(), unique.end(), l) == unique.end()) unique.push_back(l);
    colour_order = unique;
  }
  palette_ = detail::Palette(colour_order);

  header();
  retrieval_section();
  sweep_section();
  metrics_section();
  heatmap_section();
  diagrams_section();
  robustness_section();
  failures_section();
  run_section();

  const ojson* ex = member(results_, "experiment");
  const std::string name = ex ? text_of(*ex, "name") : "";
  std::ostringstream page;
  page << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
       << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
       << "<meta name=\"generator\" content=\"sfx " << html_escape(text_of(results_, "sfx_version", "")) << "\">\n"
       << "<title>" << html_escape(name.empty() ? std::string("sfx run") : name) << " · sfx report</title>\n"
       << "<style>" << kStyle << "</style>\n</head>\n<body>\n"
       << body_.str() << "<footer><p>Written by sfx from results.json; every number on this page is in that file. "
       << "<span id=\"sfx-versions\"></span> <a href=\"#licences\" "
       << "onclick=\"document.getElementById('licences').open = true\">Third-party licences</a></p>\n";
  // The inlined libraries' licences travel with every page, collapsed (the footer link opens them).
  page << "<details id=\"licences\"><summary>Third-party licences</summary>\n<p>This page inlines Vega, Vega-Lite "
       << "and vega-embed, which bundle d3 modules and other packages; their licences and copyright notices:</p>\n";
  for (const auto& text : detail::report_licence_texts())
    page << "<p><b>" << html_escape(text.name) << "</b></p>\n<pre style=\"white-space: pre-wrap\">"
         << html_escape(text.text) << "</pre>\n";
  page << "</details></footer>\n";
  ojson data = {{"charts", charts_}};
  if (!matrix_.is_null()) data["matrix"] = matrix_;
  if (!pr_extra_.is_null()) data["pr_extra"] = pr_extra_;
  page << "<script type=\"application/json\" id=\"sfx-data\">" << detail::script_json(data) << "</script>\n";
  for (const auto& asset : detail::report_assets())
    page << "<script data-asset=\"" << html_escape(asset.name) << "\">" << detail::script_text(asset.text)
         << "</script>\n";
  page << "<script>" << kScript << "</script>\n</body>\n</html>\n";
  return page.str();
}

}  // namespace

std::string render_report(const nlohmann::ordered_json& results, const RunResult& run) {
  return PageBuilder(results, run).render();
}

}  // namespace sfx
