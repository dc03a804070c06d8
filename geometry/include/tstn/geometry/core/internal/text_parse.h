// Locale-independent number parsing and line splitting for the text mesh formats, so that every
// reader reports the same kinds of errors the same way.
#pragma once

#include <charconv>
#include <cmath>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace tstn::geometry::internal {

inline bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

// Splits a line into whitespace-separated tokens (views into the line).
inline void split_tokens(std::string_view line, std::vector<std::string_view>& tokens) {
  tokens.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_space(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !is_space(line[i])) ++i;
    if (i > start) tokens.push_back(line.substr(start, i - start));
  }
}

// Parses the whole token as a double (a leading '+' allowed). False on any other character.
inline bool parse_double(std::string_view token, double& value) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  const char* end = token.data() + token.size();
  const auto result = std::from_chars(token.data(), end, value);
  return result.ec == std::errc() && result.ptr == end;
}

// Parses the whole token as an integer (a leading '+' allowed).
template <typename Int>
bool parse_int(std::string_view token, Int& value) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  const char* end = token.data() + token.size();
  const auto result = std::from_chars(token.data(), end, value);
  return result.ec == std::errc() && result.ptr == end;
}

// `text` with A to Z lowered, whatever the locale: extensions and names compared without case.
inline std::string ascii_lower(std::string text) {
  for (char& c : text) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  return text;
}

// A path's extension in lower case: ".PLY" reads as ".ply".
inline std::string lower_extension(const std::filesystem::path& path) { return ascii_lower(path.extension().string()); }

// Whether `text` holds an ASCII control character (below 0x20, or DEL): a name with one cannot go
// on a line of a text file, or be shown as it is.
inline bool has_control_characters(std::string_view text) {
  for (char c : text) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) return true;
  }
  return false;
}

// A token as an error message may quote it: at most 64 characters, and bytes that are not
// printable ASCII (a NUL cut messages short, raw non-UTF-8 bytes garbled terminals) as \xNN.
inline std::string printable(std::string_view token) {
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (std::size_t i = 0; i < token.size() && i < 64; ++i) {
    const unsigned char c = static_cast<unsigned char>(token[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  if (token.size() > 64) out += "...";
  return out;
}

// The 1-based line of a byte offset into `text` (parsers such as nlohmann's report offsets).
inline long line_of_offset(std::string_view text, std::size_t offset) {
  const std::size_t end = offset < text.size() ? offset : text.size();
  long line = 1;
  for (std::size_t i = 0; i < end; ++i) line += text[i] == '\n';
  return line;
}

// Shortest text that reads back as exactly `value`.
inline void append_double(std::string& out, double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out.append(buffer, result.ptr);
}

inline void append_int(std::string& out, long value) {
  char buffer[24];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out.append(buffer, result.ptr);
}

// Iterates over the lines of a text buffer, counting them from 1.
class LineReader {
 public:
  explicit LineReader(std::string_view text) : text_(text) {}
  bool next(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    const std::size_t end = text_.find('\n', pos_);
    const std::size_t stop = end == std::string_view::npos ? text_.size() : end;
    line = text_.substr(pos_, stop - pos_);
    pos_ = end == std::string_view::npos ? text_.size() : end + 1;
    ++line_number_;
    return true;
  }
  long line_number() const { return line_number_; }
  std::size_t position() const { return pos_; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  long line_number_ = 0;
};

}  // namespace tstn::geometry::internal
