// The HTML report: one self-contained page whose embedded chart specs carry exactly the numbers
// of results.json and of the run (matrices, size functions), with everything escaped.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <sfx/error.hpp>
#include <sfx/report/report.hpp>

#include "report/html.hpp"
#include "sample_run.hpp"

using ojson = nlohmann::ordered_json;
using sfx::testing::make_sample_run;

namespace {

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// The page's data block, parsed back (its \u003c escapes are plain JSON).
ojson page_data(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"sfx-data\">";
  const auto a = html.find(open);
  REQUIRE(a != std::string::npos);
  const auto b = html.find("</script>", a);
  REQUIRE(b != std::string::npos);
  return ojson::parse(html.substr(a + open.size(), b - a - open.size()));
}

std::map<std::string, ojson> charts_by_id(const ojson& data) {
  std::map<std::string, ojson> out;
  for (const auto& c : data.at("charts")) out[c.at("id").get<std::string>()] = c;
  return out;
}

// Chart values grouped by series label: label -> list of [x, y].
std::map<std::string, std::vector<std::pair<double, double>>> series_points(const ojson& values, const char* x,
                                                                            const char* y) {
  std::map<std::string, std::vector<std::pair<double, double>>> out;
  for (const auto& v : values) out[v.at("descriptor").get<std::string>()].push_back({v.at(x), v.at(y)});
  return out;
}

std::vector<std::pair<double, double>> pairs(const ojson& arr) {
  std::vector<std::pair<double, double>> out;
  for (const auto& p : arr) out.push_back({p.at(0), p.at(1)});
  return out;
}

const ojson& descriptor_json(const ojson& results, const std::string& id) {
  for (const auto& d : results.at("descriptors"))
    if (d.at("id") == id) return d;
  FAIL("descriptor " << id << " not in results");
  throw;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  REQUIRE(in);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST_CASE("report: the page is self-contained and inlines the vendored libraries", "[report]") {
  const auto s = make_sample_run();
  const std::string html = sfx::render_report(s.results, s.run);
  CHECK(html.rfind("<!DOCTYPE html>", 0) == 0);
  for (const char* lib : {"vega.min.js", "vega-lite.min.js", "vega-embed.min.js"}) {
    INFO(lib);
    std::string js = read_text(std::string(SFX_SOURCE_DIR) + "/framework/report-assets/" + lib);
    js = js.substr(0, js.rfind("//# sourceMappingURL="));  // the only line the build drops
    const std::string open = std::string("<script data-asset=\"") + lib + "\">";
    const auto at = html.find(open);
    REQUIRE(at != std::string::npos);
    CHECK(html.compare(at + open.size(), js.size(), js) == 0);
  }
  // Nothing is fetched: no external script, stylesheet, image, address or source map outside the
  // (unchanged) libraries.
  std::string own = html;
  for (auto at = own.find("<script data-asset="); at != std::string::npos; at = own.find("<script data-asset="))
    own.erase(at, own.find("</script>", at) + 9 - at);
  // The licence texts quote addresses as escaped plain text (the licences test checks that).
  if (const auto at = own.find("<details id=\"licences\">"); at != std::string::npos)
    own.erase(at, own.find("</details>", at) + 10 - at);
  CHECK(own.size() < 400000);
  for (const char* bad :
       {"<script src", "<link", "<img", "<iframe", "url(", "http://", "https://", "sourceMappingURL"}) {
    INFO(bad);
    CHECK(own.find(bad) == std::string::npos);
  }
  CHECK(html.find("sourceMappingURL") == std::string::npos);
  // Exactly five script elements close (data, three libraries, the page's own), although a class
  // name contains "</script>".
  CHECK(count(html, "<script") == 5);
  CHECK(count(html, "</script>") == 5);
  CHECK(html.find("hand</script>") == std::string::npos);
}

TEST_CASE("report: every page carries the inlined libraries' licences, linked from the footer", "[report]") {
  const auto s = make_sample_run(false);
  const std::string html = sfx::render_report(s.results, s.run);
  const auto footer = html.find("<footer>");
  const auto footer_end = html.find("</footer>");
  REQUIRE(footer != std::string::npos);
  REQUIRE(footer_end != std::string::npos);
  const auto link = html.find("<a href=\"#licences\"", footer);
  CHECK(link < footer_end);
  CHECK(html.find(">Third-party licences</a>", link) < footer_end);
  CHECK(count(html, "id=\"licences\"") == 1);
  const auto open = html.find("<details id=\"licences\">");  // no "open": collapsed
  REQUIRE(open != std::string::npos);
  const auto close = html.find("</details>", open);
  REQUIRE(close < footer_end);
  const std::string section = html.substr(open, close - open);

  // The four files, each whole and escaped.
  std::string notices;
  for (const char* name : {"LICENSE.vega", "LICENSE.vega-lite", "LICENSE.vega-embed", "THIRD-PARTY-NOTICES"}) {
    INFO(name);
    const std::string text = read_text(std::string(SFX_SOURCE_DIR) + "/framework/report-assets/" + name);
    CHECK(section.find(std::string("<b>") + name + "</b>") != std::string::npos);
    CHECK(section.find(sfx::detail::html_escape(text)) != std::string::npos);
    if (std::string(name) == "THIRD-PARTY-NOTICES") notices = text;
  }
  // The only markup in the section is its own (the texts' "<http://...>" are escaped).
  for (auto at = section.find('<'); at != std::string::npos; at = section.find('<', at + 1)) {
    const std::string tag = section.substr(at, section.find('>', at) + 1 - at);
    INFO(tag);
    CHECK(std::set<std::string>{"<details id=\"licences\">", "<summary>", "</summary>", "<p>", "</p>", "<b>", "</b>",
                                "<pre style=\"white-space: pre-wrap\">", "</pre>"}
              .count(tag) == 1);
  }
  // The copyright holders of the bundled packages, among them d3's and Vega's.
  for (const char* who :
       {"University of Washington Interactive Data Lab", "Mike Bostock", "Michael Bostock", "Observable, Inc.",
        "Mapbox", "Charles Karney", "Ricky Reusser", "Cynthia Brewer", "Joachim Wester", "Simon Lydell",
        "Isaac Z. Schlueter", "Interactive Data Lab and contributors", "Jason Davies", "Ariya Hidayat"}) {
    INFO(who);
    CHECK(section.find(sfx::detail::html_escape(who)) != std::string::npos);
  }
  // Every package of the notices' table: its licence group names it with its own copyright lines.
  std::istringstream rows(notices);
  std::string row;
  while (std::getline(rows, row) && row.rfind("-----", 0) != 0) {
  }
  std::set<std::string> packages;
  while (std::getline(rows, row) && !row.empty()) {
    std::istringstream cells(row);
    std::string name, version, licence, in;
    cells >> name >> version >> licence >> in;
    if (!version.empty() && version.back() == '*') version.pop_back();
    std::string copyright;
    std::getline(cells >> std::ws, copyright);
    INFO(row);
    packages.insert(name);
    const auto entry = section.find("\n" + name + " " + version + ":\n");
    REQUIRE(entry != std::string::npos);
    const std::string first = "  " + sfx::detail::html_escape(copyright.substr(0, copyright.find("; ")));
    CHECK(section.compare(entry + name.size() + version.size() + 4, first.size(), first) == 0);
  }
  for (const char* pkg : {"vega", "vega-lite", "vega-embed", "vega-util", "d3-array", "d3-scale", "d3-delaunay",
                          "delaunator", "topojson-client", "fast-json-patch", "json-stringify-pretty-compact", "semver",
                          "vega-themes", "vega-tooltip", "vega-schema-url-parser"}) {
    INFO(pkg);
    CHECK(packages.count(pkg) == 1);
  }
}

TEST_CASE("report: header, tables and failures are escaped HTML with the run's facts", "[report]") {
  const auto s = make_sample_run();
  const std::string html = sfx::render_report(s.results, s.run);
  CHECK(html.find("<h1>report sample &lt;demo&gt; &amp; friends</h1>") != std::string::npos);
  CHECK(html.find("<title>report sample &lt;demo&gt; &amp; friends · sfx report</title>") != std::string::npos);
  CHECK(html.find("<td>hand&lt;/script&gt;&lt;b&gt;</td>") != std::string::npos);  // per-class table
  CHECK(html.find("<td>chair &amp; table</td>") != std::string::npos);
  CHECK(html.find("<b>" + std::to_string(s.run.dataset.models.size()) + "</b><span>models</span>") !=
        std::string::npos);
  // Failures: the model, the stage and the reason.
  CHECK(html.find("<td>extra/broken.off</td><td>load</td>") != std::string::npos);
  CHECK(html.find("face 12 refers to vertex 99 of 40") != std::string::npos);
  CHECK(html.find("<td>measuring</td><td>rmin (radius-min) on f2</td>") != std::string::npos);
  // Sweep ranking in the order of the results, the first row marked, the fusion's row spelled out.
  std::size_t last = 0;
  for (const auto& e : s.results.at("sweep").at("ranking")) {
    const std::string row = "</td><td>" + e.at("descriptor").get<std::string>() + "</td>";
    const auto at = html.find(row, html.find("id=\"sweep\""));
    REQUIRE(at != std::string::npos);
    CHECK(at > last);
    last = at;
  }
  const std::string selected = s.results.at("sweep").at("selected");
  CHECK(html.find("<tr class=\"selected\"><td class=\"num\">1</td><td>" + selected + "</td>") != std::string::npos);
  CHECK(html.find("<td>fusion combined: 2 members, mean normalised, weights score^2 (training pr_area +0.05 ± 0.01 "
                  "per query over equal weights)</td>") != std::string::npos);
  // Metrics table: one row per descriptor with its PR area to 3 decimals.
  for (const auto& d : s.results.at("descriptors")) {
    const std::string id = d.at("id");
    const double area = d.at("metrics").at("pr_area");
    INFO(id);
    CHECK(html.find("<td>" + id + "</td><td class=\"num\">" + std::to_string(d.at("models").get<int>()) +
                    "</td><td class=\"num\">" + std::to_string(d.at("metrics").at("queries").get<int>()) +
                    "</td><td class=\"num\">" + sfx::detail::fixed(area, 3) + "</td>") != std::string::npos);
  }
  // Run: timings with total last, and cache counts.
  CHECK(html.find("<td>mapping</td><td class=\"num\">3.50</td>") != std::string::npos);
  CHECK(html.find("<tr class=\"total\"><td>total</td><td class=\"num\">4.60</td>") != std::string::npos);
  CHECK(html.find("<td>taken from the cache</td><td class=\"num\">5</td>") != std::string::npos);
}

TEST_CASE("report: precision-recall, recall and rank charts carry the results' numbers", "[report]") {
  const auto s = make_sample_run();
  const std::string html = sfx::render_report(s.results, s.run);
  const auto charts = charts_by_id(page_data(html));
  for (const auto& [id, chart] : charts) {
    INFO(id);
    CHECK(html.find("<div class=\"chart\" id=\"" + id + "\"></div>") != std::string::npos);
  }
  const ojson& sweep = s.results.at("sweep");
  const std::string selected = sweep.at("selected");

  SECTION("all-model PR curves: every descriptor, the selected one highlighted") {
    const ojson& values = charts.at("chart-pr-all").at("spec").at("data").at("values");
    const auto got = series_points(values, "recall", "precision");
    REQUIRE(got.size() == s.results.at("descriptors").size());
    for (const auto& d : s.results.at("descriptors"))
      CHECK(got.at(d.at("id")) == pairs(d.at("metrics").at("pr_curve")));
    for (const auto& v : values) CHECK(v.at("highlight").get<bool>() == (v.at("descriptor") == selected));
  }
  const ojson& fused = s.results.at("fusions").at(0);
  SECTION("test-set PR curves: the ranking plus the fused descriptor, both highlighted") {
    const ojson& values = charts.at("chart-pr-test").at("spec").at("data").at("values");
    const auto got = series_points(values, "recall", "precision");
    REQUIRE(got.size() == sweep.at("ranking").size() + 1);
    for (const auto& e : sweep.at("ranking")) CHECK(got.at(e.at("descriptor")) == pairs(e.at("test").at("pr_curve")));
    CHECK(got.at("combined") == pairs(fused.at("test").at("pr_curve")));
    for (const auto& v : values)
      CHECK(v.at("highlight").get<bool>() == (v.at("descriptor") == selected || v.at("descriptor") == "combined"));
  }
  SECTION("recall histogram: percentage recall at each N (x100 of recall_at)") {
    const ojson& values = charts.at("chart-recall").at("spec").at("data").at("values");
    std::map<std::string, std::vector<std::pair<double, double>>> got = series_points(values, "N", "recall");
    std::vector<std::pair<std::string, const ojson*>> want;
    for (const auto& e : sweep.at("ranking")) want.push_back({e.at("descriptor"), &e.at("test")});
    want.push_back({"combined", &fused.at("test")});
    REQUIRE(got.size() == want.size());
    for (const auto& [label, scores] : want) {
      std::vector<std::pair<double, double>> expect;
      for (const auto& p : scores->at("recall_at")) expect.push_back({p.at(0), 100.0 * p.at(1).get<double>()});
      CHECK(got.at(label) == expect);
    }
    CHECK(charts.at("chart-recall").at("spec").at("encoding").at("xOffset").at("field") == "descriptor");
  }
  SECTION("average rank and last place bars") {
    for (const auto& [chart, key] : {std::pair<const char*, const char*>{"chart-average-rank", "average_rank"},
                                     {"chart-last-place", "last_place"}}) {
      INFO(chart);
      std::map<std::string, double> got;
      for (const auto& v : charts.at(chart).at("spec").at("data").at("values")) got[v.at("descriptor")] = v.at("value");
      for (const auto& e : sweep.at("ranking")) CHECK(got.at(e.at("descriptor")) == e.at("test").at(key).get<double>());
      CHECK(got.at("combined") == fused.at("test").at(key).get<double>());
    }
  }
  SECTION("per-class PR curves of the selected descriptor") {
    const ojson& per_class = descriptor_json(s.results, selected).at("metrics").at("per_class");
    std::map<std::string, std::size_t> got;
    for (const auto& v : charts.at("chart-pr-class").at("spec").at("data").at("values")) ++got[v.at("class")];
    REQUIRE(got.size() == per_class.size());
    for (const auto& [cls, scores] : per_class.items()) {
      const std::string label = cls + " (area " + sfx::detail::fixed(scores.at("pr_area"), 3) + ")";
      CHECK(got.at(label) == scores.at("pr_curve").size());
    }
  }
  SECTION("a descriptor keeps its colour in every chart") {
    std::map<std::string, std::set<std::string>> colours;
    for (const char* id : {"chart-pr-test", "chart-pr-all", "chart-recall"}) {
      const ojson& scale = charts.at(id).at("spec").at("encoding").at("color").at("scale");
      for (std::size_t k = 0; k < scale.at("domain").size(); ++k) colours[scale["domain"][k]].insert(scale["range"][k]);
    }
    std::set<std::string> distinct;
    for (const auto& [label, cs] : colours) {
      CHECK(cs.size() == 1);
      distinct.insert(*cs.begin());
    }
    CHECK(distinct.size() == colours.size());
  }
}

TEST_CASE("report: the heatmap holds the selected descriptor's matrix in class order", "[report]") {
  const auto s = make_sample_run();
  const auto data = page_data(sfx::render_report(s.results, s.run));
  const auto charts = charts_by_id(data);
  REQUIRE(charts.at("chart-heatmap").at("matrix").get<bool>());
  CHECK(charts.at("chart-heatmap").at("renderer") == "canvas");
  const ojson& m = data.at("matrix");
  const std::string selected = s.results.at("sweep").at("selected");
  CHECK(m.at("descriptor") == selected);
  const sfx::DescriptorResult* d = nullptr;
  for (const auto& r : s.run.descriptors)
    if (r.descriptor.id() == selected) d = &r;
  REQUIRE(d);
  const auto& ds = s.run.dataset;
  const std::size_t n = d->models.size();
  REQUIRE(m.at("names").size() == n);
  // Each row is a model of the descriptor; map names back to positions.
  std::vector<std::size_t> pos;
  for (const auto& name : m.at("names")) {
    std::size_t k = 0;
    while (k < n && ds.models[d->models[k]].name != name) ++k;
    REQUIRE(k < n);
    pos.push_back(k);
  }
  CHECK(std::set<std::size_t>(pos.begin(), pos.end()).size() == n);
  // Grouped by class in the dataset's class order, distractors last.
  std::vector<std::string> order = ds.class_names;
  order.push_back("distractor");
  std::size_t at = 0;
  for (const auto& cls : m.at("classes")) {
    while (at < order.size() && order[at] != cls) ++at;
    CHECK(at < order.size());
  }
  // Values: the matrix to 4 significant digits, +inf as null.
  std::size_t infinite = 0;
  for (std::size_t r = 0; r < n; ++r)
    for (std::size_t c = 0; c < n; ++c) {
      const double want = d->matrix(pos[r], pos[c]);
      const ojson& got = m.at("rows").at(r).at(c);
      if (!std::isfinite(want)) {
        CHECK(got.is_null());
        ++infinite;
      } else {
        CHECK(got.get<double>() == Approx(want).epsilon(5e-4).margin(1e-12));
      }
    }
  if (selected == "f1/area/match") CHECK(infinite == 2 * (n - 1));
  // Class boundaries drawn as rules between the blocks; axis labels are the class names.
  const ojson& layers = charts.at("chart-heatmap").at("spec").at("layer");
  REQUIRE(layers.size() == 3);
  CHECK(layers[1].at("data").at("values").size() == ds.class_names.size());  // 4 classes + distractor: 4 bounds
  CHECK(layers[0].at("encoding").at("x").at("axis").at("labelExpr").get<std::string>().find("chair & table") !=
        std::string::npos);
}

TEST_CASE("report: size-function diagrams show the cornerpoints, cornerlines and diagonal", "[report]") {
  const auto s = make_sample_run();
  const auto charts = charts_by_id(page_data(sfx::render_report(s.results, s.run)));
  const std::string selected = s.results.at("sweep").at("selected");
  const sfx::DescriptorResult* d = nullptr;
  for (const auto& r : s.run.descriptors)
    if (r.descriptor.id() == selected) d = &r;
  REQUIRE(d);
  std::set<std::string> classes_shown;
  std::size_t diagrams = 0;
  for (const auto& [id, chart] : charts) {
    if (id.rfind("chart-sf-", 0) != 0) continue;
    ++diagrams;
    const ojson& spec = chart.at("spec");
    const std::string name = spec.at("title").at("text");
    std::size_t k = 0;
    while (k < d->models.size() && s.run.dataset.models[d->models[k]].name != name) ++k;
    REQUIRE(k < d->models.size());
    const sfx::SizeFunction& sf = d->size_functions[k];
    const int label = s.run.dataset.models[d->models[k]].label;
    classes_shown.insert(label < 0 ? "distractor" : s.run.dataset.class_names[label]);
    const ojson& layers = spec.at("layer");
    REQUIRE(layers.size() == 3);  // diagonal, cornerlines, cornerpoints
    const ojson& diag = layers[0].at("data").at("values");
    const double lo = diag[0].at("x"), hi = diag[1].at("x");
    CHECK(diag[0].at("y") == diag[0].at("x"));
    CHECK(diag[1].at("y") == diag[1].at("x"));
    const ojson& lines = layers[1].at("data").at("values");
    REQUIRE(lines.size() == sf.cornerlines.size());
    for (std::size_t j = 0; j < lines.size(); ++j) {
      CHECK(lines[j].at("a").get<double>() == sf.cornerlines[j].x);
      CHECK(lines[j].at("multiplicity").get<unsigned>() == sf.cornerlines[j].multiplicity);
      CHECK(lines[j].at("top").get<double>() == hi);
      CHECK(lo < sf.cornerlines[j].x);
    }
    CHECK(layers[1].at("encoding").at("y").at("field") == "a");  // from the diagonal (a, a) up
    const ojson& points = layers[2].at("data").at("values");
    REQUIRE(points.size() == sf.cornerpoints.size());
    for (std::size_t j = 0; j < points.size(); ++j) {
      CHECK(points[j].at("x").get<double>() == sf.cornerpoints[j].x);
      CHECK(points[j].at("y").get<double>() == sf.cornerpoints[j].y);
      CHECK(points[j].at("multiplicity").get<unsigned>() == sf.cornerpoints[j].multiplicity);
      CHECK(lo < sf.cornerpoints[j].x);
      CHECK(sf.cornerpoints[j].y < hi);
    }
    CHECK(layers[2].at("encoding").at("size").at("field") == "multiplicity");
  }
  // 20 models in 4 classes + a distractor: one of each class in turn, up to 8 diagrams.
  CHECK(diagrams == 8);
  CHECK(classes_shown.size() == 5);
}

TEST_CASE("report: a run without sweep or failures", "[report]") {
  auto s = make_sample_run(false);
  s.results["failures"] = ojson::array();
  const std::string html = sfx::render_report(s.results, s.run);
  const auto charts = charts_by_id(page_data(html));
  CHECK(charts.count("chart-pr-test") == 0);
  CHECK(html.find("id=\"sweep\"") == std::string::npos);
  CHECK(html.find("No model failed.") != std::string::npos);
  // No highlight without a sweep; the heatmap shows the first descriptor.
  for (const auto& v : charts.at("chart-pr-all").at("spec").at("data").at("values"))
    CHECK(!v.at("highlight").get<bool>());
  CHECK(page_data(html).at("matrix").at("descriptor") == s.results.at("descriptors").at(0).at("id"));
  // Bars: descriptors by decreasing PR area.
  std::vector<double> areas;
  for (const auto& v : charts.at("chart-recall").at("spec").at("encoding").at("xOffset").at("sort")) {
    areas.push_back(descriptor_json(s.results, v.get<std::string>()).at("metrics").at("pr_area"));
  }
  REQUIRE(areas.size() == 3);
  CHECK(std::is_sorted(areas.rbegin(), areas.rend()));
}

TEST_CASE("report: a run in which every model failed still gives a page", "[report]") {
  auto s = make_sample_run(false);
  s.run.descriptors.clear();
  s.results["descriptors"] = ojson::array();
  const std::string html = sfx::render_report(s.results, s.run);
  CHECK(page_data(html).at("charts").empty());
  CHECK(html.find("No descriptor was computed, so there is nothing to rank.") != std::string::npos);
  CHECK(html.find("No distance matrix to show") != std::string::npos);
  CHECK(html.find("No size function to show.") != std::string::npos);
  CHECK(html.find("face 12 refers to vertex 99 of 40") != std::string::npos);
  CHECK(html.find("<td>measuring</td><td>rmin (radius-min) on f2</td>") != std::string::npos);
}

TEST_CASE("report: large collections are sampled in the heatmap", "[report]") {
  sfx::RunResult run;
  run.dataset.class_names = {"a", "b"};
  sfx::DescriptorResult d;
  d.descriptor = {"m", "p", "dist", "", ""};
  const std::size_t n = 700;
  for (std::size_t i = 0; i < n; ++i) {
    run.dataset.models.push_back({"m" + std::to_string(i), "", static_cast<int>(i % 2), ""});
    d.models.push_back(i);
    d.size_functions.push_back({{{0.0, 1.0 + static_cast<double>(i), 1}}, {{0.0, 1}}});
  }
  d.matrix.count = n;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j)
      d.matrix.values.push_back(std::abs(static_cast<double>(i) - static_cast<double>(j)));
  run.descriptors.push_back(d);
  const ojson results = {{"descriptors", {{{"id", "m/p/dist"}, {"metrics", ojson::object()}}}}};
  const auto data = page_data(sfx::render_report(results, run));
  const ojson& m = data.at("matrix");
  REQUIRE(m.at("names").size() == 500);
  // Class a (even models) first, then b; the sample spans both halves evenly.
  std::size_t a = 0;
  for (const auto& c : m.at("classes")) a += c == "a";
  CHECK(a == 250);
  CHECK(m.at("classes").at(249) == "a");
  CHECK(m.at("classes").at(250) == "b");
  // Row r, column c hold |i - j| of the sampled models.
  auto index = [&](std::size_t r) { return std::stoul(m.at("names").at(r).get<std::string>().substr(1)); };
  CHECK(m.at("rows").at(3).at(400).get<double>() ==
        Approx(std::abs(static_cast<double>(index(3)) - static_cast<double>(index(400)))).epsilon(5e-4));
}

namespace {

// Every colour encoding that draws a legend (a nominal field, legend not switched off), with the
// number of distinct values its field takes in the data that reaches it.
void legend_sizes(const ojson& spec, const ojson* data, const std::string& where,
                  std::vector<std::pair<std::string, std::size_t>>& out) {
  if (!spec.is_object()) return;
  if (spec.contains("data") && spec.at("data").contains("values")) data = &spec.at("data").at("values");
  if (spec.contains("encoding") && spec.at("encoding").contains("color")) {
    const ojson& color = spec.at("encoding").at("color");
    const bool legend = !color.contains("legend") || !color.at("legend").is_null();
    if (legend && color.value("type", "") == "nominal" && color.contains("field")) {
      std::set<std::string> labels;
      if (data)
        for (const auto& v : *data) labels.insert(v.at(color.at("field").get<std::string>()).dump());
      out.push_back({where, labels.size()});
      if (color.contains("scale") && color.at("scale").contains("domain"))
        out.push_back({where + " (scale domain)", color.at("scale").at("domain").size()});
    }
  }
  for (const char* key : {"layer", "hconcat", "vconcat", "concat"})
    if (spec.contains(key))
      for (const auto& sub : spec.at(key)) legend_sizes(sub, data, where + "/" + key, out);
  if (spec.contains("spec")) legend_sizes(spec.at("spec"), data, where + "/spec", out);
}

std::set<std::string> labels_of(const ojson& chart) {
  std::set<std::string> out;
  for (const auto& v : chart.at("spec").at("data").at("values")) out.insert(v.at("descriptor").get<std::string>());
  return out;
}

}  // namespace

TEST_CASE("report: a run of 201 descriptors keeps every legend within a dozen entries", "[report]") {
  const auto s = make_sample_run(true, 5, 200);
  REQUIRE(s.results.at("descriptors").size() == 201);  // 200 size-function descriptors + best-four
  const std::string html = sfx::render_report(s.results, s.run);
  const ojson data = page_data(html);
  const auto charts = charts_by_id(data);
  const ojson& sweep = s.results.at("sweep");
  const std::string selected = sweep.at("selected");

  SECTION("no legend-bearing encoding has more than 12 series") {
    std::vector<std::pair<std::string, std::size_t>> sizes;
    for (const auto& [id, chart] : charts) legend_sizes(chart.at("spec"), nullptr, id, sizes);
    REQUIRE(sizes.size() >= 6);  // both PR charts and the recall chart, each with its scale
    for (const auto& [where, n] : sizes) {
      INFO(where);
      CHECK(n <= 12);
      CHECK(n >= 1);
    }
  }
  SECTION("all models: the selected, the fused and the 10 best by PR area") {
    std::vector<std::pair<double, std::string>> by_area;
    for (const auto& d : s.results.at("descriptors"))
      by_area.push_back({d.at("metrics").at("pr_area").get<double>(), d.at("id").get<std::string>()});
    std::stable_sort(by_area.begin(), by_area.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    std::set<std::string> want = {selected, "best-four"};
    for (std::size_t k = 0; k < 10; ++k) want.insert(by_area[k].second);
    CHECK(labels_of(charts.at("chart-pr-all")) == want);
  }
  SECTION("test set: the sweep's 10 best and both fusions") {
    std::set<std::string> want = {"combined", "best-four"};
    for (std::size_t k = 0; k < 10; ++k) want.insert(sweep.at("ranking").at(k).at("descriptor").get<std::string>());
    CHECK(want.count(selected) == 1);
    CHECK(labels_of(charts.at("chart-pr-test")) == want);
    const auto recall = labels_of(charts.at("chart-recall"));
    CHECK(recall.count("combined") == 1);
    CHECK(recall.count("best-four") == 1);
    CHECK(recall.count(selected) == 1);
  }
  SECTION("the selector offers every other descriptor's curve") {
    const ojson& extra = data.at("pr_extra");
    CHECK(extra.at("chart") == "chart-pr-all");
    const auto shown = labels_of(charts.at("chart-pr-all"));
    CHECK(extra.at("curves").size() + shown.size() == 201);
    for (const auto& d : s.results.at("descriptors")) {
      const std::string id = d.at("id");
      INFO(id);
      if (shown.count(id)) {
        CHECK_FALSE(extra.at("curves").contains(id));
      } else {
        CHECK(extra.at("curves").at(id) == d.at("metrics").at("pr_curve"));
        CHECK(html.find("<option>" + sfx::detail::html_escape(id) + "</option>") != std::string::npos);
      }
    }
    CHECK(count(html, "<option>") == extra.at("curves").size());
  }
  SECTION("the metrics table still lists every descriptor") {
    for (const auto& d : s.results.at("descriptors"))
      CHECK(html.find("<td>" + sfx::detail::html_escape(d.at("id").get<std::string>()) + "</td><td class=\"num\">" +
                      std::to_string(d.at("models").get<std::size_t>()) + "</td>") != std::string::npos);
  }
  SECTION("one mapping x measuring grid per distance with each descriptor's PR area, NN and FT") {
    std::map<std::string, const ojson*> by_id;
    for (const auto& d : s.results.at("descriptors")) by_id[d.at("id")] = &d;
    for (const auto& [id, distance] :
         {std::pair<const char*, const char*>{"chart-grid-0", "match"}, {"chart-grid-1", "w1"}}) {
      INFO(id);
      const ojson& spec = charts.at(id).at("spec");
      CHECK(spec.at("title").at("text") == std::string("Mapping × measuring, distance ") + distance);
      const ojson& cells = spec.at("data").at("values");
      REQUIRE(cells.size() == 100);
      std::set<std::pair<std::string, std::string>> places;
      for (const auto& c : cells) {
        const ojson& d = *by_id.at(c.at("descriptor"));
        CHECK(d.at("distance") == distance);
        CHECK(c.at("mapping") == d.at("mapping"));
        CHECK(c.at("measuring") == d.at("measuring"));
        places.insert(std::make_pair(c.at("mapping").get<std::string>(), c.at("measuring").get<std::string>()));
        for (const char* key : {"pr_area", "nn", "ft"})
          CHECK(c.at(key).get<double>() == Approx(d.at("metrics").at(key).get<double>()).epsilon(5e-4));
      }
      CHECK(places.size() == 100);  // no two descriptors on one cell
      std::vector<std::string> panels;
      for (const auto& p : spec.at("hconcat")) panels.push_back(p.at("encoding").at("color").at("field"));
      CHECK(panels == std::vector<std::string>{"pr_area", "nn", "ft"});
      for (const auto& p : spec.at("hconcat")) CHECK(p.at("mark").at("type") == "rect");
    }
    CHECK(charts.count("chart-grid-2") == 0);  // shapes and fusions are not on a grid
  }
}

TEST_CASE("report: the small run's grid holds its three descriptors", "[report]") {
  const auto s = make_sample_run();
  const auto charts = charts_by_id(page_data(sfx::render_report(s.results, s.run)));
  const ojson& cells = charts.at("chart-grid-0").at("spec").at("data").at("values");
  REQUIRE(cells.size() == 3);
  CHECK(cells.at(0).at("descriptor") == "f1/area/match");
  CHECK(cells.at(0).at("mapping") == "f1");
  CHECK(cells.at(0).at("measuring") == "area");
  CHECK(cells.at(2).at("pr_area").get<double>() ==
        Approx(descriptor_json(s.results, "f3/rmin/match").at("metrics").at("pr_area").get<double>()).epsilon(5e-4));
  CHECK(charts.count("chart-grid-1") == 0);
  CHECK(charts.at("chart-pr-all").at("spec").at("data").at("values").size() > 0);
}

TEST_CASE("report: inputs that are not a run are refused with a clear error", "[report]") {
  const auto s = make_sample_run();
  CHECK_THROWS_WITH(sfx::render_report(ojson::array(), s.run),
                    Catch::Contains("expected the object written by results_json"));
  ojson no_desc = s.results;
  no_desc.erase("descriptors");
  CHECK_THROWS_WITH(sfx::render_report(no_desc, s.run), Catch::Contains("no 'descriptors' array"));
  ojson bad_id = s.results;
  bad_id["descriptors"][0]["id"] = 7;
  CHECK_THROWS_WITH(sfx::render_report(bad_id, s.run), Catch::Contains("has no string 'id'"));
  auto broken = s.run;
  broken.descriptors[1].matrix.count = 3;
  CHECK_THROWS_AS(sfx::render_report(s.results, broken), sfx::Error);
  CHECK_THROWS_WITH(sfx::render_report(s.results, broken),
                    Catch::Contains("descriptor 'f2/rmin/match'") && Catch::Contains("distance matrix of size 3"));
  auto out_of_range = s.run;
  out_of_range.descriptors[0].models[0] = 999;
  CHECK_THROWS_WITH(sfx::render_report(s.results, out_of_range), Catch::Contains("model index 999"));
}

TEST_CASE("report: escaping helpers", "[report]") {
  using sfx::detail::script_json;
  using sfx::detail::script_text;
  CHECK(sfx::detail::html_escape("a<b>&\"c'") == "a&lt;b&gt;&amp;&quot;c&#39;");
  CHECK(script_text("x='</script>';y='</SCRIPT >';z='<!--';w='<scri'") ==
        "x='\\x3C/script>';y='\\x3C/SCRIPT >';z='\\x3C!--';w='<scri'");
  const ojson v = {{"name", "</script><!-- & >"}, {"n", 1.5}};
  const std::string j = script_json(v);
  CHECK(j.find('<') == std::string::npos);
  CHECK(j.find('>') == std::string::npos);
  CHECK(j.find('&') == std::string::npos);
  CHECK(ojson::parse(j) == v);
  // A name that is not UTF-8 does not stop the report.
  CHECK_NOTHROW(script_json(ojson{{"name", std::string("caf\xe9")}}));
}
