#include "estgraph/framework/percent_escape.hpp"

#include <cstdio>

namespace estgraph::framework {

namespace {

std::string code_of(char c) {
  char buffer[4];
  std::snprintf(buffer, sizeof buffer, "%%%02X", static_cast<unsigned char>(c));
  return buffer;
}

}  // namespace

std::string percent_encode(const std::string& text, std::string_view escaped) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    if (c == '%' || escaped.find(c) != std::string_view::npos) out += code_of(c);
    else out += c;
  }
  return out;
}

std::optional<std::string> percent_decode(const std::string& text, std::string_view escaped) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '%') {
      out += text[i];
      continue;
    }
    if (i + 2 >= text.size()) return std::nullopt;
    const std::string code = text.substr(i, 3);
    char decoded = 0;
    bool known = code == code_of('%');
    if (known) decoded = '%';
    for (char c : escaped)
      if (!known && code == code_of(c)) {
        known = true;
        decoded = c;
      }
    if (!known) return std::nullopt;
    out += decoded;
    i += 2;
  }
  return out;
}

}  // namespace estgraph::framework
