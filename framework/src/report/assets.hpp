// The plotting libraries the report inlines (framework/report-assets/, compiled into libsfx by
// embed_assets.cmake so a page never depends on a file or the network).
#pragma once

#include <string>
#include <vector>

namespace sfx::detail {

struct ReportAsset {
  std::string name;  // file name, e.g. "vega.min.js"
  std::string text;  // the script, without its sourceMappingURL comment
};

// In load order: vega, vega-lite, vega-embed.
const std::vector<ReportAsset>& report_assets();

}  // namespace sfx::detail
