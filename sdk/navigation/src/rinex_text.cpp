#include "rinex_text.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "estgraph/error.hpp"
#include "estgraph/input_file.hpp"
#include "estgraph/printable_text.hpp"

namespace estgraph::navigation::detail {

std::string trim(const std::string& text) {
  const auto first = text.find_first_not_of(" \t");
  if (first == std::string::npos) return {};
  const auto last = text.find_last_not_of(" \t");
  return text.substr(first, last - first + 1);
}

bool is_header_label(const std::string& label) {
  int letters = 0;
  for (char c : label) {
    if (c >= 'A' && c <= 'Z') {
      ++letters;
    } else if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == ' ' || c == '/' || c == '#' ||
                 c == '-' || c == ':' || c == ',' || c == '(' || c == ')' || c == '_')) {
      return false;
    }
  }
  return letters >= 3;
}

RinexTextFile::RinexTextFile(const std::string& path, const std::string& what)
    : path_(path), stream_(open_regular_input_file(path, what, kMaxDataFileBytes)) {}

bool RinexTextFile::next() {
  const LineRead read = read_bounded_line(stream_, line_, kMaxLineBytes);
  if (read == LineRead::EndOfFile) {
    line_.clear();
    return false;
  }
  ++line_number_;
  if (read == LineRead::TooLong)
    throw DataError(where() + ": the line is longer than " + std::to_string(kMaxLineBytes) +
                    " bytes (docs/limits.md); is this a text file of the expected format?");
  if (!line_.empty() && line_.back() == '\r') line_.pop_back();
  return true;
}

void RinexTextFile::require_next(const std::string& expected) {
  if (!next()) {
    throw DataError(path_ + ":" + std::to_string(line_number_ + 1) + ": expected " + expected +
                    " (got end of file)");
  }
}

std::string RinexTextFile::where() const { return path_ + ":" + std::to_string(line_number_); }

void RinexTextFile::fail(const std::string& expected, const std::string& got) const {
  throw DataError(where() + ": expected " + expected + " (got '" + printable_text(got) + "')");
}

void RinexTextFile::fail(const std::string& expected) const { fail(expected, line_); }

std::string RinexTextFile::header_label() const {
  return line_.size() > 60 ? trim(line_.substr(60)) : std::string();
}

std::string RinexTextFile::field(int column, int width) const {
  if (static_cast<std::size_t>(column) >= line_.size()) return {};
  return line_.substr(static_cast<std::size_t>(column), static_cast<std::size_t>(width));
}

bool RinexTextFile::blank(int column, int width) const {
  return trim(field(column, width)).empty();
}

double RinexTextFile::real(int column, int width, const std::string& what, bool allow_blank,
                           double blank_value) const {
  const std::string raw = field(column, width);
  std::string text = trim(raw);
  const std::string position = " in columns " + std::to_string(column + 1) + "-" +
                               std::to_string(column + width);
  if (text.empty()) {
    if (allow_blank) return blank_value;
    fail(what + position, raw);
  }
  for (char& c : text) {
    if (c == 'D' || c == 'd') c = 'E';
  }
  errno = 0;
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(value)) {
    fail(what + position + " to be a number", raw);
  }
  return value;
}

int RinexTextFile::integer(int column, int width, const std::string& what, bool allow_blank,
                           int blank_value) const {
  const std::string raw = field(column, width);
  const std::string text = trim(raw);
  const std::string position = " in columns " + std::to_string(column + 1) + "-" +
                               std::to_string(column + width);
  if (text.empty()) {
    if (allow_blank) return blank_value;
    fail(what + position, raw);
  }
  errno = 0;
  char* end = nullptr;
  const long value = std::strtol(text.c_str(), &end, 10);
  if (end == text.c_str() || *end != '\0' || errno == ERANGE) {
    fail(what + position + " to be an integer", raw);
  }
  return static_cast<int>(value);
}

}  // namespace estgraph::navigation::detail
