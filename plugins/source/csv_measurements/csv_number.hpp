#pragma once
/// \file csv_number.hpp
/// The number syntax of a CSV cell: what std::from_chars (chars_format::general) reads —
/// decimal digits with an optional '-', fraction and exponent, "inf"/"infinity"/"nan" in any
/// case — plus one leading '+' as strtod read it. Parsed with fast_float, which gives the same
/// correctly rounded double (libstdc++ 12 implements std::from_chars with it) at a fraction of
/// the cost; what std::from_chars reports as out of range is classified the same way here.

#include <cmath>
#include <string_view>

#include <fast_float/fast_float.h>

namespace estgraph::plugins {

enum class CsvNumber {
  Finite,     ///< a finite double
  NotANumber, ///< not the syntax above, or text after the number
  NotFinite,  ///< ±inf, NaN, or out of the range of double (overflow, or underflow to zero)
};

/// Parses the whole of `cell` into `value` (unspecified unless Finite).
inline CsvNumber parse_csv_number(std::string_view cell, double& value) {
  const char* first = cell.data();
  const char* const last = cell.data() + cell.size();
  if (last - first > 1 && first[0] == '+' && first[1] != '-') ++first;  // from_chars takes no '+'
  const fast_float::from_chars_result result = fast_float::from_chars(first, last, value);
  if (result.ec != std::errc() || result.ptr != last) return CsvNumber::NotANumber;
  if (!std::isfinite(value)) return CsvNumber::NotFinite;  // std::from_chars: overflow is out of range
  if (value == 0.0) {
    // fast_float 3.x rounds an underflow to ±0 silently; std::from_chars reports it out of range
    // (any non-zero digit in the significand, e.g. 1e-400), which the reader refuses as not finite.
    for (const char* c = first; c != last && *c != 'e' && *c != 'E'; ++c)
      if (*c >= '1' && *c <= '9') return CsvNumber::NotFinite;
  }
  return CsvNumber::Finite;
}

}  // namespace estgraph::plugins
