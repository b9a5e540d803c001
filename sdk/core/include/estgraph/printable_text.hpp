#pragma once
/// \file printable_text.hpp
/// Text taken from an input file, made safe to quote in a one-line message: control
/// characters, invisible code points (byte-order mark, zero-width space) and bytes that are not
/// UTF-8 are shown escaped, and a long text is cut. Without this, a message about a CSV column
/// whose name begins with a byte-order mark shows a name that looks exactly like the right one.

#include <cstddef>
#include <string>
#include <string_view>

namespace estgraph {

/// `text` with '\t', '\r', '\n' written as \t \r \n, other control bytes and invalid UTF-8
/// bytes as \xNN, U+FEFF / U+200B..U+200D / U+2060 as \uFEFF ..., and everything after the
/// first `max_length` bytes replaced by "... (N bytes in all)". Printable UTF-8 is kept as is.
std::string printable_text(std::string_view text, std::size_t max_length = 200);

}  // namespace estgraph
