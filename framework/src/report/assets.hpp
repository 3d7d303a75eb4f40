// The plotting libraries the report inlines and their licence texts (framework/report-assets/,
// compiled into libsfx by embed_assets.cmake so a page never depends on a file or the network).
#pragma once

#include <string>
#include <vector>

namespace sfx::detail {

struct ReportAsset {
  std::string name;  // file name, e.g. "vega.min.js"
  std::string text;  // the file (a script without its sourceMappingURL comment)
};

// In load order: vega, vega-lite, vega-embed.
const std::vector<ReportAsset>& report_assets();

// LICENSE.vega, LICENSE.vega-lite, LICENSE.vega-embed and THIRD-PARTY-NOTICES (every package the
// three bundles contain, with its licence and copyright lines), as plain text.
const std::vector<ReportAsset>& report_licence_texts();

}  // namespace sfx::detail
