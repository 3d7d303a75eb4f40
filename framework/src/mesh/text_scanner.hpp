// Line-aware tokenizer over an in-memory text, shared by the strict OFF/OBJ/STL/PLY parsers, so
// that every error can name its line.
#pragma once

#include <charconv>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include <sfx/error.hpp>

namespace sfx::detail {

class TextScanner {
 public:
  // `comment` starts a comment running to the line's end; kNoComment for formats without one.
  static constexpr int kNoComment = -1;
  TextScanner(std::string_view text, std::string source, int comment = '#')
      : text_(text), source_(std::move(source)), comment_(comment) {}

  std::size_t line() const { return line_; }
  std::size_t position() const { return pos_; }
  const std::string& source() const { return source_; }
  std::string_view rest() const { return text_.substr(pos_); }
  bool at_end() const { return pos_ >= text_.size(); }

  // Moves to the next token, crossing line ends and comments; false at the end of the text.
  bool advance_to_content() {
    for (;;) {
      skip_blanks_on_line();
      if (pos_ >= text_.size()) return false;
      if (text_[pos_] != '\n') return true;
      ++pos_;
      ++line_;
    }
  }

  // The next token on the current line, or an empty view when the line (or text) ends.
  std::string_view token_on_line() {
    skip_blanks_on_line();
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !is_blank(text_[pos_]) && text_[pos_] != '\n') ++pos_;
    return text_.substr(start, pos_ - start);
  }

  bool line_has_more() {
    skip_blanks_on_line();
    return pos_ < text_.size() && text_[pos_] != '\n';
  }

  // The raw rest of the current line (without the line end), consumed.
  std::string_view rest_of_line() {
    const std::size_t start = pos_;
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
    std::string_view s = text_.substr(start, pos_ - start);
    while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
    while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
    return s;
  }

  [[noreturn]] void fail(const std::string& what) const { fail_at(line_, what); }
  [[noreturn]] void fail_at(std::size_t line, const std::string& what) const {
    throw MeshError(source_ + ":" + std::to_string(line) + ": " + what);
  }

 private:
  static bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }
  void skip_blanks_on_line() {
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (is_blank(c)) {
        ++pos_;
      } else if (static_cast<unsigned char>(c) == comment_) {
        while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
      } else {
        break;
      }
    }
  }

  std::string_view text_;
  std::string source_;
  int comment_;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;
};

// A whole token as a double (accepts a leading '+', "nan" and "inf"; validation reports those).
inline bool parse_double(std::string_view t, double& out) {
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  if (t.empty()) return false;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), out);
  return r.ec == std::errc() && r.ptr == t.data() + t.size();
}

// Why parse_double refused `t`, for messages: a number too large (or too small) for a double is
// not the same mistake as a word.
inline std::string not_a_double(std::string_view t) {
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  double ignored = 0;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), ignored);
  if (r.ec == std::errc::result_out_of_range && r.ptr == t.data() + t.size())
    return " is out of the range of a double (beyond about 1e308, or nonzero below about 1e-308)";
  return " is not a number";
}

// A whole token as a non-negative integer.
inline bool parse_unsigned(std::string_view t, std::uint64_t& out) {
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  if (t.empty()) return false;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), out);
  return r.ec == std::errc() && r.ptr == t.data() + t.size();
}

inline bool parse_signed(std::string_view t, std::int64_t& out) {
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  if (t.empty()) return false;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), out);
  return r.ec == std::errc() && r.ptr == t.data() + t.size();
}

// Shortened token for messages.
inline std::string quote(std::string_view t) {
  // Control bytes (a NUL would cut the message short on a terminal) are shown as \xNN.
  std::string s;
  for (unsigned char c : t.substr(0, 40)) {
    if (c < 0x20 || c == 0x7f) {
      static const char* const hex = "0123456789abcdef";
      s += "\\x";
      s += hex[c >> 4];
      s += hex[c & 15];
    } else {
      s += static_cast<char>(c);
    }
  }
  if (t.size() > 40) s += "...";
  return "'" + s + "'";
}

}  // namespace sfx::detail
