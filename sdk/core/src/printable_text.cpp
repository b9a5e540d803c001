#include "estgraph/printable_text.hpp"

#include <cstdio>

namespace estgraph {

namespace {

// Length of the UTF-8 sequence starting at text[i] and its code point, or 0 when invalid.
std::size_t utf8_sequence(std::string_view text, std::size_t i, char32_t& code_point) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char lead = byte(i);
  std::size_t length = 0;
  char32_t minimum = 0;
  if (lead >= 0xC2 && lead <= 0xDF) {
    length = 2, code_point = lead & 0x1F, minimum = 0x80;
  } else if (lead >= 0xE0 && lead <= 0xEF) {
    length = 3, code_point = lead & 0x0F, minimum = 0x800;
  } else if (lead >= 0xF0 && lead <= 0xF4) {
    length = 4, code_point = lead & 0x07, minimum = 0x10000;
  } else {
    return 0;
  }
  if (i + length > text.size()) return 0;
  for (std::size_t k = 1; k < length; ++k) {
    if ((byte(i + k) & 0xC0) != 0x80) return 0;
    code_point = (code_point << 6) | (byte(i + k) & 0x3F);
  }
  if (code_point < minimum || code_point > 0x10FFFF || (code_point >= 0xD800 && code_point <= 0xDFFF)) return 0;
  return length;
}

bool invisible(char32_t c) { return c == 0xFEFF || (c >= 0x200B && c <= 0x200D) || c == 0x2060 || c == 0x00A0; }

}  // namespace

std::string printable_text(std::string_view text, std::size_t max_length) {
  std::string out;
  char escape[16];
  std::size_t i = 0;
  for (; i < text.size() && i < max_length;) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c == '\t' || c == '\r' || c == '\n') {
      out += c == '\t' ? "\\t" : c == '\r' ? "\\r" : "\\n";
      ++i;
    } else if (c < 0x20 || c == 0x7F) {
      std::snprintf(escape, sizeof escape, "\\x%02X", c);
      out += escape;
      ++i;
    } else if (c < 0x80) {
      out += static_cast<char>(c);
      ++i;
    } else {
      char32_t code_point = 0;
      const std::size_t length = utf8_sequence(text, i, code_point);
      if (length == 0) {
        std::snprintf(escape, sizeof escape, "\\x%02X", c);
        out += escape;
        ++i;
      } else if (invisible(code_point)) {
        std::snprintf(escape, sizeof escape, "\\u%04X", static_cast<unsigned>(code_point));
        out += escape;
        i += length;
      } else {
        out.append(text.substr(i, length));
        i += length;
      }
    }
  }
  if (i < text.size()) out += "... (" + std::to_string(text.size()) + " bytes in all)";
  return out;
}

}  // namespace estgraph
