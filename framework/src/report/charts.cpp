#include "report/charts.hpp"

#include <algorithm>
#include <cmath>

#include "report/html.hpp"

namespace sfx::detail {

namespace {

// Vega's tableau20 split into its dark then its light half, so the first ten differ the most.
const char* const kColors[] = {"#4c78a8", "#f58518", "#54a24b", "#e45756", "#b279a2", "#439894", "#b79a20",
                               "#d67195", "#9e765f", "#79706e", "#9ecae9", "#ffbf79", "#88d27a", "#ff9d98",
                               "#d6a5c9", "#83bcb6", "#f2cf5b", "#fcbfd2", "#d8b5a5", "#bab0ac"};
const char* const kCombinedColor = "#222222";

bool is_number(const ojson& j) { return j.is_number(); }

const ojson* member(const ojson* obj, const char* key) {
  if (!obj || !obj->is_object()) return nullptr;
  auto it = obj->find(key);
  return it == obj->end() ? nullptr : &*it;
}

ojson unit_axis(const char* field, const char* title) {
  return {
      {"field", field}, {"type", "quantitative"}, {"scale", {{"domain", {0, 1}}, {"nice", false}}}, {"title", title}};
}

ojson title_of(const std::string& text, const std::string& subtitle) {
  ojson t = {{"text", text}, {"anchor", "start"}};
  if (!subtitle.empty()) t["subtitle"] = subtitle;
  return t;
}

bool any_highlight(const std::vector<ChartSeries>& series) {
  return std::any_of(series.begin(), series.end(), [](const ChartSeries& s) { return s.highlight; });
}

}  // namespace

Palette::Palette(std::vector<std::string> labels) : labels_(std::move(labels)) {}

std::string Palette::color(const std::string& label) const {
  if (label == "combined") return kCombinedColor;
  const auto it = std::find(labels_.begin(), labels_.end(), label);
  const std::size_t k = it == labels_.end() ? labels_.size() : static_cast<std::size_t>(it - labels_.begin());
  return kColors[k % (sizeof kColors / sizeof kColors[0])];
}

ojson Palette::scale(const std::vector<ChartSeries>& series) const {
  ojson domain = ojson::array(), range = ojson::array();
  for (const auto& s : series) {
    domain.push_back(s.label);
    range.push_back(color(s.label));
  }
  return {{"domain", domain}, {"range", range}};
}

ojson pr_chart(const std::string& title, const std::string& subtitle, const std::vector<ChartSeries>& series,
               const Palette& palette) {
  ojson values = ojson::array();
  for (const auto& s : series) {
    const ojson* curve = member(s.scores, "pr_curve");
    if (!curve || !curve->is_array()) continue;
    for (const auto& pt : *curve)
      if (pt.is_array() && pt.size() == 2 && is_number(pt[0]) && is_number(pt[1]))
        values.push_back(
            {{"descriptor", s.label}, {"recall", pt[0]}, {"precision", pt[1]}, {"highlight", s.highlight}});
  }
  const bool faded = any_highlight(series);
  return {{"title", title_of(title, subtitle)},
          {"width", 460},
          {"height", 340},
          {"data", {{"values", values}}},
          // Not clipped: a curve at precision 1 runs along the top edge and must stay visible.
          {"mark", {{"type", "line"}, {"point", {{"filled", true}, {"size", 16}}}, {"clip", false}}},
          {"encoding",
           {{"x", unit_axis("recall", "recall")},
            {"y", unit_axis("precision", "precision")},
            {"color",
             {{"field", "descriptor"},
              {"type", "nominal"},
              {"scale", palette.scale(series)},
              {"legend", {{"title", "descriptor"}, {"labelLimit", 320}, {"symbolLimit", 400}}}}},
            {"strokeWidth", {{"condition", {{"test", "datum.highlight"}, {"value", 3.5}}}, {"value", 1.5}}},
            {"opacity", {{"condition", {{"test", "datum.highlight"}, {"value", 1}}}, {"value", faded ? 0.45 : 0.9}}},
            // Dashed, so a descriptor the combination coincides with shows through it.
            {"strokeDash",
             {{"condition", {{"test", "datum.descriptor === 'combined'"}, {"value", {7, 4}}}}, {"value", {1, 0}}}},
            {"tooltip",
             {{{"field", "descriptor"}},
              {{"field", "recall"}, {"format", ".3f"}},
              {{"field", "precision"}, {"format", ".3f"}}}}}}};
}

ojson recall_chart(const std::vector<ChartSeries>& series, const Palette& palette, std::size_t max_ranks,
                   const std::string& scope) {
  ojson values = ojson::array();
  for (const auto& s : series) {
    const ojson* rec = member(s.scores, "recall_at");
    if (!rec || !rec->is_array()) continue;
    for (std::size_t k = 0; k < rec->size() && k < max_ranks; ++k) {
      const ojson& pt = (*rec)[k];
      if (pt.is_array() && pt.size() == 2 && is_number(pt[0]) && is_number(pt[1]))
        values.push_back({{"descriptor", s.label}, {"N", pt[0]}, {"recall", 100.0 * pt[1].get<double>()}});
    }
  }
  ojson order = ojson::array();
  for (const auto& s : series) order.push_back(s.label);
  return {{"title", title_of("Percentage recall at N",
                             "share of the query's class retrieved within the first N "
                             "items, averaged over the queries (paper Fig. 14; " +
                                 scope + ")")},
          {"width", 720},
          {"height", 300},
          {"data", {{"values", values}}},
          {"mark", {{"type", "bar"}}},
          {"encoding",
           {{"x", {{"field", "N"}, {"type", "ordinal"}, {"title", "N"}, {"axis", {{"labelAngle", 0}}}}},
            {"xOffset", {{"field", "descriptor"}, {"type", "nominal"}, {"sort", order}}},
            {"y",
             {{"field", "recall"},
              {"type", "quantitative"},
              {"scale", {{"domain", {0, 100}}}},
              {"title", "percentage recall"}}},
            {"color",
             {{"field", "descriptor"},
              {"type", "nominal"},
              {"scale", palette.scale(series)},
              {"legend", {{"title", "descriptor"}, {"labelLimit", 320}, {"symbolLimit", 400}}}}},
            {"tooltip",
             {{{"field", "descriptor"}},
              {{"field", "N"}},
              {{"field", "recall"}, {"format", ".1f"}, {"title", "recall %"}}}}}}};
}

ojson score_bar_chart(const std::string& title, const std::string& subtitle, const std::string& key,
                      const std::string& axis_title, const std::vector<ChartSeries>& series, const Palette& palette) {
  ojson values = ojson::array();
  for (const auto& s : series) {
    const ojson* v = member(s.scores, key.c_str());
    if (v && v->is_number()) values.push_back({{"descriptor", s.label}, {"value", *v}});
  }
  ojson order = ojson::array();
  for (const auto& s : series) order.push_back(s.label);
  ojson x = {{"field", "value"}, {"type", "quantitative"}, {"title", axis_title}};
  if (key == "last_place") x["scale"] = {{"domain", {0, 1}}};
  const ojson y = {{"field", "descriptor"},
                   {"type", "nominal"},
                   {"sort", order},
                   {"title", nullptr},
                   {"axis", {{"labelLimit", 260}}}};
  const ojson bars = {
      {"mark", {{"type", "bar"}}},
      {"encoding",
       {{"color",
         {{"field", "descriptor"}, {"type", "nominal"}, {"scale", palette.scale(series)}, {"legend", nullptr}}},
        {"tooltip", {{{"field", "descriptor"}}, {{"field", "value"}, {"format", ".3f"}, {"title", axis_title}}}}}}};
  const ojson labels = {
      {"mark", {{"type", "text"}, {"align", "left"}, {"dx", 3}, {"fontSize", 10}}},
      {"encoding", {{"text", {{"field", "value"}, {"format", key == "last_place" ? ".3f" : ".1f"}}}}}};
  ojson spec = {{"title", title_of(title, subtitle)},
                {"width", 340},
                {"height", {{"step", 22}}},
                {"data", {{"values", values}}},
                {"encoding", {{"y", y}, {"x", x}}}};
  spec["layer"] = ojson::array({bars, labels});
  return spec;
}

ojson class_pr_chart(const std::string& title, const ojson& per_class) {
  ojson values = ojson::array(), order = ojson::array();
  if (per_class.is_object()) {
    for (const auto& [name, scores] : per_class.items()) {
      const ojson* area = member(&scores, "pr_area");
      const std::string label =
          name + (area && area->is_number() ? " (area " + fixed(area->get<double>(), 3) + ")" : "");
      order.push_back(label);
      const ojson* curve = member(&scores, "pr_curve");
      if (!curve || !curve->is_array()) continue;
      for (const auto& pt : *curve)
        if (pt.is_array() && pt.size() == 2 && is_number(pt[0]) && is_number(pt[1]))
          values.push_back({{"class", label}, {"recall", pt[0]}, {"precision", pt[1]}});
    }
  }
  const std::size_t columns = std::min<std::size_t>(5, std::max<std::size_t>(1, order.size()));
  return {{"title", title_of(title, "precision-recall of the queries of each class (paper Fig. 16)")},
          {"data", {{"values", values}}},
          {"columns", columns},
          {"facet", {{"field", "class"}, {"type", "nominal"}, {"sort", order}, {"title", nullptr}}},
          {"spec",
           {{"width", 150},
            {"height", 110},
            {"mark",
             {{"type", "line"}, {"point", {{"filled", true}, {"size", 10}}}, {"color", "#4c78a8"}, {"clip", false}}},
            {"encoding",
             {{"x", unit_axis("recall", "recall")},
              {"y", unit_axis("precision", "precision")},
              {"tooltip",
               {{{"field", "class"}},
                {{"field", "recall"}, {"format", ".3f"}},
                {{"field", "precision"}, {"format", ".3f"}}}}}}}}};
}

ojson heatmap_chart(const std::string& title, const std::string& subtitle, std::size_t n,
                    const std::vector<ClassBlock>& blocks, double color_max) {
  // Class names on the axes: one tick at the centre of each block, label looked up by position.
  ojson centers = ojson::array(), names = ojson::array(), bounds = ojson::array();
  std::size_t at = 0;
  for (const auto& b : blocks) {
    if (!b.size) continue;
    centers.push_back(static_cast<double>(at) + static_cast<double>(b.size) / 2.0);
    names.push_back(b.name);
    at += b.size;
    if (at < n) bounds.push_back({{"p", at}});
  }
  const std::string label_expr = names.dump() + "[indexof(" + centers.dump() + ", datum.value)]";
  // A whole number of pixels per cell: fractional cells leave anti-aliased seams on the canvas.
  const std::size_t target = std::clamp<std::size_t>(12 * n, 320, 800);
  const double side = static_cast<double>(std::max<std::size_t>(1, target / std::max<std::size_t>(1, n)) * n);
  ojson scale = {{"domain", {0, n}}, {"nice", false}, {"zero", false}};
  ojson yscale = scale;
  yscale["reverse"] = true;  // row 0 at the top, as a matrix is read
  auto axis = [&](double angle) {
    return ojson{{"values", centers}, {"labelExpr", label_expr}, {"title", nullptr},    {"grid", false},
                 {"ticks", false},    {"domain", false},         {"labelAngle", angle}, {"labelOverlap", true},
                 {"labelLimit", 140}, {"labelFontSize", 10}};
  };
  auto rule = [&](const char* channel, const ojson& sc) {
    return ojson{{"data", {{"values", bounds}}},
                 {"mark", {{"type", "rule"}, {"color", "#ffffff"}, {"strokeWidth", 1}, {"opacity", 0.9}}},
                 {"encoding", {{channel, {{"field", "p"}, {"type", "quantitative"}, {"scale", sc}}}}}};
  };
  ojson layers = ojson::array();
  layers.push_back(
      {{"data", {{"name", "matrix"}}},
       {"transform", {{{"calculate", "datum.c + 1"}, {"as", "c1"}}, {{"calculate", "datum.r + 1"}, {"as", "r1"}}}},
       {"mark", {{"type", "rect"}}},
       {"encoding",
        {{"x", {{"field", "c"}, {"type", "quantitative"}, {"scale", scale}, {"axis", axis(-90)}}},
         {"x2", {{"field", "c1"}}},
         {"y", {{"field", "r"}, {"type", "quantitative"}, {"scale", yscale}, {"axis", axis(0)}}},
         {"y2", {{"field", "r1"}}},
         {"color",
          {{"field", "d"},
           {"type", "quantitative"},
           {"scale", {{"scheme", "viridis"}, {"domain", {0, color_max}}, {"clamp", true}}},
           {"title", "distance"}}},
         {"tooltip",
          {{{"field", "a"}, {"title", "row model"}},
           {{"field", "ca"}, {"title", "row class"}},
           {{"field", "b"}, {"title", "column model"}},
           {{"field", "cb"}, {"title", "column class"}},
           {{"field", "d"}, {"title", "distance"}, {"format", ".4g"}}}}}}});
  if (!bounds.empty()) {
    layers.push_back(rule("x", scale));
    layers.push_back(rule("y", yscale));
  }
  return {{"title", title_of(title, subtitle)},
          {"width", side},
          {"height", side},
          {"layer", layers},
          // Cells without a colour (+inf: incomparable size functions) show this background.
          {"config", {{"view", {{"fill", "#d0d0d0"}, {"stroke", nullptr}}}}}};
}

ojson descriptor_grid_chart(const std::string& title, const std::string& subtitle, const ojson& cells,
                            const std::vector<std::string>& mappings, const std::vector<std::string>& measurings) {
  // Three panels side by side within about 1100 pixels; the measuring names only left of the first.
  const double step = std::clamp(280.0 / static_cast<double>(std::max<std::size_t>(1, mappings.size())), 10.0, 26.0);
  ojson panels = ojson::array();
  for (const auto& [field, name] :
       {std::pair<const char*, const char*>{"pr_area", "PR area"}, {"nn", "NN"}, {"ft", "FT"}}) {
    const bool first = panels.empty();
    panels.push_back({{"title", name},
                      {"width", {{"step", step}}},
                      {"height", {{"step", step}}},
                      {"mark", {{"type", "rect"}}},
                      {"encoding",
                       {{"x",
                         {{"field", "mapping"},
                          {"type", "nominal"},
                          {"sort", mappings},
                          {"title", "mapping"},
                          {"axis", {{"labelAngle", -60}, {"labelLimit", 120}}}}},
                        {"y",
                         {{"field", "measuring"},
                          {"type", "nominal"},
                          {"sort", measurings},
                          {"title", "measuring"},
                          {"axis", first ? ojson{{"labelLimit", 120}} : ojson(nullptr)}}},
                        {"color",
                         {{"field", field},
                          {"type", "quantitative"},
                          {"scale", {{"scheme", "viridis"}}},
                          {"title", name},
                          {"legend", {{"orient", "bottom"}, {"gradientLength", 120}}}}},
                        {"tooltip",
                         {{{"field", "descriptor"}},
                          {{"field", "pr_area"}, {"format", ".3f"}, {"title", "PR area"}},
                          {{"field", "nn"}, {"format", ".3f"}, {"title", "NN"}},
                          {{"field", "ft"}, {"format", ".3f"}, {"title", "FT"}}}}}}});
  }
  return {{"title", title_of(title, subtitle)},
          {"data", {{"values", cells}}},
          {"hconcat", panels},
          {"resolve", {{"scale", {{"color", "independent"}}}}},
          {"config", {{"view", {{"fill", "#eeeeee"}, {"stroke", nullptr}}}}}};
}

ojson size_function_chart(const std::string& title, const std::string& subtitle, const SizeFunction& sf, double lo,
                          double hi, std::uint32_t max_multiplicity) {
  const ojson scale = {{"domain", {lo, hi}}, {"nice", false}, {"zero", false}};
  auto axis = [&](const char* field, const char* name) {
    return ojson{{"field", field}, {"type", "quantitative"}, {"scale", scale}, {"title", name}};
  };
  ojson layers = ojson::array();
  layers.push_back({{"data", {{"values", {{{"x", lo}, {"y", lo}}, {{"x", hi}, {"y", hi}}}}}},
                    {"mark", {{"type", "line"}, {"color", "#888888"}, {"strokeDash", {4, 3}}, {"strokeWidth", 1}}},
                    {"encoding", {{"x", axis("x", "x")}, {"y", axis("y", "y")}}}});
  if (!sf.cornerlines.empty()) {
    ojson lines = ojson::array();
    for (const auto& l : sf.cornerlines) lines.push_back({{"a", l.x}, {"top", hi}, {"multiplicity", l.multiplicity}});
    layers.push_back(
        {{"data", {{"values", lines}}},
         {"mark", {{"type", "rule"}, {"color", "#e45756"}, {"strokeWidth", 2}}},
         {"encoding",
          {{"x", axis("a", "x")},
           {"y", axis("a", "y")},
           {"y2", {{"field", "top"}}},
           {"tooltip",
            {{{"field", "a"}, {"title", "cornerline x ="}, {"format", ".4g"}}, {{"field", "multiplicity"}}}}}}});
  }
  if (!sf.cornerpoints.empty()) {
    ojson points = ojson::array();
    for (const auto& p : sf.cornerpoints) points.push_back({{"x", p.x}, {"y", p.y}, {"multiplicity", p.multiplicity}});
    const std::uint32_t top = std::max<std::uint32_t>(2, max_multiplicity);
    ojson size = {{"field", "multiplicity"},
                  {"type", "quantitative"},
                  {"scale", {{"domain", {1, top}}, {"range", {36, 360}}}},
                  {"legend", nullptr}};
    layers.push_back({{"data", {{"values", points}}},
                      {"mark", {{"type", "circle"}, {"color", "#4c78a8"}, {"opacity", 0.8}}},
                      {"encoding",
                       {{"x", axis("x", "x")},
                        {"y", axis("y", "y")},
                        {"size", size},
                        {"tooltip",
                         {{{"field", "x"}, {"format", ".4g"}},
                          {{"field", "y"}, {"format", ".4g"}},
                          {{"field", "multiplicity"}}}}}}});
  }
  return {{"title", title_of(title, subtitle)}, {"width", 210}, {"height", 210}, {"layer", layers}};
}

}  // namespace sfx::detail
