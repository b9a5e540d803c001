#pragma once
/// \file shortest_decimal.hpp
/// A double as the shortest decimal text that reads back to the same double, for sinks that
/// write long numeric files: exactly the text of std::to_chars(first, last, x) (C++17
/// [charconv.to.chars]: "%f" or "%e" style, whichever is shorter, "%f" on a tie; e.g. 0.1,
/// 1e-07, 12.345678901234567, 1e+20, -0), in a third of its instructions (~190 instead of
/// ~570 per number on a filter's estimates; ~820 for "%.17g"). The digits come from the
/// Dragonbox algorithm (Jeon, "Dragonbox: A New Floating-Point Binary-to-Decimal Conversion
/// Algorithm", 2020; fmt's implementation, compiled in).

#include <cstddef>

namespace estgraph {

/// Room write_shortest_decimal needs at `out` (it writes at most 24 characters, and copies
/// fixed-size blocks of digits to avoid variable-length copies).
inline constexpr std::size_t kShortestDecimalBytes = 64;

/// Writes `x` at `out` (kShortestDecimalBytes of room) and returns the end of the text.
/// Non-finite values as std::to_chars writes them: "inf", "-inf", "nan", "-nan".
char* write_shortest_decimal(char* out, double x);

/// write_shortest_decimal, but every NaN as "nan": std::to_chars writes "-nan" for a NaN with
/// the sign bit set, and a CSV reader expects one spelling. What the CSV sinks write.
inline char* write_csv_decimal(char* out, double x) {
  if (x != x) {  // NaN
    out[0] = 'n';
    out[1] = 'a';
    out[2] = 'n';
    return out + 3;
  }
  return write_shortest_decimal(out, x);
}

}  // namespace estgraph
