// Small text helpers shared by error messages.
#pragma once

#include <string>
#include <vector>

namespace sfx {

// Edit distance with adjacent transpositions (optimal string alignment): 'aera' is 1 from 'area'.
std::size_t edit_distance(const std::string& a, const std::string& b);

// The candidates closest to `name` (at most `limit`, only reasonably close ones), best first:
// for "did you mean ..." hints.
std::vector<std::string> closest_names(const std::string& name, const std::vector<std::string>& candidates,
                                       std::size_t limit = 3);

// "; did you mean 'x'?" with the candidate closest to `name`, or "" when none is close: the one
// spelling of that hint in every message.
std::string did_you_mean(const std::string& name, const std::vector<std::string>& candidates);

// Whether `text` matches `pattern`, where '*' stands for any run of characters (e.g. "f3/*/w1").
bool glob_match(const std::string& pattern, const std::string& text);

// "a, b or c"
std::string join_alternatives(const std::vector<std::string>& items, const std::string& last_sep = " or ");

}  // namespace sfx
