// report.html: one self-contained page (no network) showing a run: PR curves, recall histogram,
// average rank and last-place bars, the sweep ranking, a distance-matrix heatmap and size
// function diagrams.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include <sfx/experiment/results.hpp>

namespace sfx {

// `results` is the document written to results.json; `run` gives the matrices and size functions.
std::string render_report(const nlohmann::ordered_json& results, const RunResult& run);

}  // namespace sfx
