#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <sfx/core/files.hpp>
#include <sfx/run/pipeline.hpp>

namespace sfx::detail {

// Writes every output of a run into r.out_dir, each file atomically (temporary + rename), on at
// most `threads` threads (0: all cores). A file that already holds the same bytes is left alone.
// results.json is removed first and written last, so its presence means the whole set was
// written; where a results.json shows an earlier run, its outputs that this run does not produce
// are removed. Returns how many.
std::size_t write_outputs(const Experiment& ex, const RunResult& r,
                          const std::vector<std::vector<nlohmann::json>>& graph_info, int threads);

// The results document (also the input of the HTML report).
nlohmann::ordered_json results_json(const Experiment& ex, const RunResult& r,
                                    const std::vector<std::vector<nlohmann::json>>& graph_info);

// "f3/rmin/match" -> "f3__rmin__match": one file name per descriptor.
std::string descriptor_file_stem(const std::string& id);

}  // namespace sfx::detail
