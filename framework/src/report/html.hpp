// Text helpers for the HTML report: escaping for element content, attributes and inline scripts.
#pragma once

#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace sfx::detail {

// &, <, >, " and ' as character references: safe in element content and quoted attributes.
std::string html_escape(std::string_view text);

// JSON for a <script type="application/json"> block: '<', '>' and '&' written as \u003c, \u003e,
// \u0026 (legal only inside JSON strings, which is the only place they can occur), so no
// "</script" or "<!--" can appear; invalid UTF-8 in names is replaced, never thrown on.
std::string script_json(const nlohmann::ordered_json& value);

// JavaScript source for an inline <script>: "</script" and "<!--" (any case) become "\x3C/script"
// and "\x3C!--", which mean the same inside strings, regular expressions and comments.
std::string script_text(std::string_view js);

// printf-style number formatting for tables: `decimals` after the point; non-finite -> "–".
std::string fixed(double value, int decimals);

}  // namespace sfx::detail
