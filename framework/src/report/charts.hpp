// Vega-Lite specifications of the report's charts, built from the results document (scores as
// written by results_json) and from the run (matrices, size functions). Every spec carries its
// data inline, except the heatmap, whose cells the page expands from a compact matrix.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <sfx/size_function.hpp>

namespace sfx::detail {

using ojson = nlohmann::ordered_json;

// One line/bar group: a descriptor (or the combined one) and its scores object
// ({pr_area, nn, ..., pr_curve, recall_at, average_rank, last_place}).
struct ChartSeries {
  std::string label;
  const ojson* scores = nullptr;
  bool highlight = false;
};

// One colour per label, the same in every chart.
class Palette {
 public:
  explicit Palette(std::vector<std::string> labels);
  std::string color(const std::string& label) const;
  ojson scale(const std::vector<ChartSeries>& series) const;  // {domain, range} in series order

 private:
  std::vector<std::string> labels_;
};

// Precision-recall curves, one line per series; highlighted series drawn thick, the rest faded.
ojson pr_chart(const std::string& title, const std::string& subtitle, const std::vector<ChartSeries>& series,
               const Palette& palette);

// Percentage recall at N (paper Fig. 14): bars grouped by N, at most `max_ranks` values of N.
// `scope` names the queries ("test set", "all models") in the subtitle.
ojson recall_chart(const std::vector<ChartSeries>& series, const Palette& palette, std::size_t max_ranks,
                   const std::string& scope);

// One bar per series of scores[key] (paper Fig. 15: key = average_rank or last_place).
ojson score_bar_chart(const std::string& title, const std::string& subtitle, const std::string& key,
                      const std::string& axis_title, const std::vector<ChartSeries>& series, const Palette& palette);

// Precision-recall per class (paper Fig. 16) from a per_class object {class: scores}.
ojson class_pr_chart(const std::string& title, const ojson& per_class);

// A distance-matrix heatmap over the dataset named "matrix" (cells {r, c, d, a, b, ca, cb}).
// `blocks` are the class names in display order with their sizes (summing to n).
struct ClassBlock {
  std::string name;
  std::size_t size = 0;
};
ojson heatmap_chart(const std::string& title, const std::string& subtitle, std::size_t n,
                    const std::vector<ClassBlock>& blocks, double color_max);

// Size-function descriptors of one distance laid out mapping (x) by measuring (y), one panel per
// score (PR area, NN, FT), each with its own colour scale. `cells` are {descriptor, mapping,
// measuring, pr_area, nn, ft}; the axes keep the given orders.
ojson descriptor_grid_chart(const std::string& title, const std::string& subtitle, const ojson& cells,
                            const std::vector<std::string>& mappings, const std::vector<std::string>& measurings);

// A size function's diagram (paper Fig. 8/9): cornerpoints as circles sized by multiplicity,
// cornerlines x = a as vertical lines from the diagonal up, the diagonal dashed; both axes on
// [lo, hi] so several diagrams compare at a glance.
ojson size_function_chart(const std::string& title, const std::string& subtitle, const SizeFunction& sf, double lo,
                          double hi, std::uint32_t max_multiplicity);

}  // namespace sfx::detail
