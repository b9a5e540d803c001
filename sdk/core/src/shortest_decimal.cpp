#include "estgraph/shortest_decimal.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <cwchar>
#include <exception>
#include <iterator>
#include <limits>
#include <locale>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>
#if defined(__SSE2__) && !defined(ESTGRAPH_SHORTEST_DECIMAL_SCALAR)
#include <emmintrin.h>
#endif

// fmt's Dragonbox compiled into this file (FMT_HEADER_ONLY, set by the fmt::fmt-header-only
// target), so that to_decimal is inlined instead of called in libfmt.so; hidden, so that the
// SDK library does not export a second copy of fmt's symbols. The standard headers fmt uses
// are included above, outside the hidden region. The full table of cached powers of ten
// (about 10 KB) instead of the compressed one: a load instead of ~47 instructions per
// number recovering the power from it.
#define FMT_USE_FULL_CACHE_DRAGONBOX 1
#pragma GCC visibility push(hidden)
#include <fmt/format.h>
#pragma GCC visibility pop

namespace estgraph {

namespace {

constexpr std::uint64_t kAsciiZeros = 0x3030303030303030ull;

#if !defined(__SSE2__) || defined(ESTGRAPH_SHORTEST_DECIMAL_SCALAR)
/// The eight decimal digits of n < 10^8 as byte values 0..9, the first digit in the lowest byte
/// (a little-endian store writes them in reading order). n is split into its two 4-digit
/// halves in 32-bit lanes, each half into 2-digit quarters in 16-bit lanes, each quarter into
/// tens and units in bytes; every lane divides at once by a multiplication with a rounded-up
/// reciprocal, exact in the lane's range: v/100 = ⌊v·10486/2^20⌋ for v < 10^4 (the error
/// v·(10486/2^20 − 1/100) < 0.0023 stays below the 0.01 left by v mod 100 ≤ 99), and
/// v/10 = ⌊v·103/2^10⌋ for v < 100 (error < 0.06 below 0.1); no lane's product reaches the next
/// lane (10^4·10486 < 2^27, 100·103 < 2^14).
std::uint64_t eight_digits(std::uint32_t n) {
  const std::uint64_t halves = (n / 10000) | (static_cast<std::uint64_t>(n % 10000) << 32);
  const std::uint64_t hundreds = ((halves * 10486) >> 20) & 0x0000007F0000007Full;
  const std::uint64_t quarters = hundreds | ((halves - 100 * hundreds) << 16);
  const std::uint64_t tens = ((quarters * 103) >> 10) & 0x000F000F000F000Full;
  return tens | ((quarters - 10 * tens) << 8);
}

void store(char* at, std::uint64_t eight_characters) { std::memcpy(at, &eight_characters, 8); }
#endif

/// The 16 digits of high·10^8 + low (high, low < 10^8, leading zeros included) as ASCII at
/// out[0..16).
void write_sixteen_digits(char* out, std::uint32_t high, std::uint32_t low) {
#if defined(__SSE2__) && !defined(ESTGRAPH_SHORTEST_DECIMAL_SCALAR)
  // W. Muła's SSE2 conversion ("SIMD-ized decimal conversion", as in Milo Yip's itoa-benchmark,
  // sse2.cpp), both numbers at once: each 4-digit quarter q (< 10^4), times 4, in four 16-bit
  // lanes, divided by 10^3, 10^2, 10^1, 10^0 with two high multiplications (q·8389 >> 23,
  // q·5243 >> 19, q·13108 >> 17: exact for q < 10^4), then digit i = ⌊q/10^(3-i)⌋ −
  // 10·⌊q/10^(4-i)⌋.
  const __m128i numbers = _mm_set_epi64x(low, high);
  const __m128i upper_halves = _mm_srli_epi64(_mm_mul_epu32(numbers, _mm_set1_epi32(static_cast<int>(0xd1b71759))), 45);
  const __m128i lower_halves = _mm_sub_epi32(numbers, _mm_mul_epu32(upper_halves, _mm_set1_epi32(10000)));
  // 16-bit lanes [h_upper, h_lower, 0, 0, l_upper, l_lower, 0, 0], times 4
  const __m128i halves = _mm_slli_epi16(_mm_or_si128(upper_halves, _mm_slli_epi64(lower_halves, 16)), 2);
  const __m128i high_pairs = _mm_unpacklo_epi16(halves, halves);
  const __m128i low_pairs = _mm_unpackhi_epi16(halves, halves);
  const auto digits_of = [](__m128i quarters) {  // [q×4, q×4, q×4, q×4, r×4, ...] → digits
    const __m128i divisors = _mm_setr_epi16(8389, 5243, 13108, -32768, 8389, 5243, 13108, -32768);
    const __m128i shifts = _mm_setr_epi16(1 << 7, 1 << 11, 1 << 13, -32768, 1 << 7, 1 << 11, 1 << 13, -32768);
    const __m128i prefixes = _mm_mulhi_epu16(_mm_mulhi_epu16(quarters, divisors), shifts);
    return _mm_sub_epi16(prefixes, _mm_slli_epi64(_mm_mullo_epi16(prefixes, _mm_set1_epi16(10)), 16));
  };
  const __m128i digits = _mm_packus_epi16(digits_of(_mm_unpacklo_epi32(high_pairs, high_pairs)),
                                          digits_of(_mm_unpacklo_epi32(low_pairs, low_pairs)));
  _mm_storeu_si128(reinterpret_cast<__m128i*>(out), _mm_add_epi8(digits, _mm_set1_epi8('0')));
#else
  store(out, eight_digits(high) | kAsciiZeros);
  store(out + 8, eight_digits(low) | kAsciiZeros);
#endif
}

/// The digits of d (1 ≤ d < 10^17) somewhere in digits[0..17); returns where the first is and
/// sets k to their count. Bytes after them are scratch.
const char* write_digits(char* digits, std::uint64_t d, int& k) {
  if (d >= 10000000000000000) {
    const std::uint64_t first = d / 10000000000000000, rest = d % 10000000000000000;
    digits[0] = static_cast<char>('0' + first);
    write_sixteen_digits(digits + 1, static_cast<std::uint32_t>(rest / 100000000),
                         static_cast<std::uint32_t>(rest % 100000000));
    k = 17;
    return digits;
  }
  write_sixteen_digits(digits, static_cast<std::uint32_t>(d / 100000000), static_cast<std::uint32_t>(d % 100000000));
  // Leading zeros: the bytes '0' below the first other one (d ≥ 1: one of the 16 is not '0').
  int leading_zeros = 0;
  std::uint64_t eight;
  std::memcpy(&eight, digits, 8);
  if (eight == kAsciiZeros) {
    leading_zeros = 8;
    std::memcpy(&eight, digits + 8, 8);
  }
  leading_zeros += __builtin_ctzll(eight ^ kAsciiZeros) >> 3;
  k = 16 - leading_zeros;
  return digits + leading_zeros;
}

/// Two digits 00..99 of n < 100.
void write_two(char* at, std::uint32_t n) {
  const std::uint32_t tens = (n * 103) >> 10;
  at[0] = static_cast<char>('0' + tens);
  at[1] = static_cast<char>('0' + n - 10 * tens);
}

}  // namespace

// flatten: Dragonbox's to_decimal inlined here too (GCC keeps it a call, ~10 instructions more).
__attribute__((flatten)) char* write_shortest_decimal(char* out, double x) {
  if (!std::isfinite(x)) return std::to_chars(out, out + kShortestDecimalBytes, x).ptr;
  if (std::signbit(x)) *out++ = '-';
  if (x == 0.0) {
    *out++ = '0';
    return out;
  }
  // x = ±d·10^e with the fewest digits that round-trip, closest to x (Dragonbox).
  const auto shortest = fmt::detail::dragonbox::to_decimal(std::fabs(x));
  std::uint64_t d = shortest.significand;
  int e = shortest.exponent;
  while (d % 10 == 0) {
    d /= 10;
    ++e;
  }
  char text[48];  // the k ≤ 17 digits, then scratch for the fixed-size copies below
  int k;
  const char* digits = write_digits(text, d, k);

  // std::to_chars's choice ([charconv.to.chars]: the shorter of "%f" and "%e", "%f" on a tie).
  // A point inside the digits (e < 0 < k + e) is always "%f": k + 1 characters against at
  // least k + 5 for d.ddde+XX.
  const int integer_digits = k + e;
  if (e < 0 && integer_digits > 0) {  // ddd.ddd; both copies hold ≤ 16 digits
    std::memcpy(out, digits, 16);
    out[integer_digits] = '.';
    std::memcpy(out + integer_digits + 1, digits + integer_digits, 16);
    return out + k + 1;
  }
  const int exponent = integer_digits - 1;  // of the first digit, for "%e"
  const int magnitude = exponent < 0 ? -exponent : exponent;
  const int scientific_length = k + (k > 1 ? 1 : 0) + 2 + (magnitude >= 100 ? 3 : 2);
  const int fixed_length = e >= 0 ? k + e : 2 - e;
  if (fixed_length <= scientific_length) {
    if (e >= 0) {  // ddd000
      if (e > 0 && std::fabs(x) >= 9007199254740992.0) {
        // An integer beyond 2^53 in "%f" form: std::to_chars writes its exact digits, not the
        // shortest ones padded with zeros.
        return std::to_chars(out, out + kShortestDecimalBytes, std::fabs(x)).ptr;
      }
      std::memcpy(out, digits, 24);
      out += k;
      std::memset(out, '0', 24);
      return out + e;
    }
    *out++ = '0';  // 0.000ddd
    *out++ = '.';
    std::memset(out, '0', 24);
    out += -e - k;
    std::memcpy(out, digits, 24);
    return out + k;
  }
  *out++ = digits[0];  // d.ddde±XX
  if (k > 1) {
    *out++ = '.';
    std::memcpy(out, digits + 1, 16);
    out += k - 1;
  }
  *out++ = 'e';
  *out++ = exponent < 0 ? '-' : '+';
  if (magnitude >= 100) *out++ = static_cast<char>('0' + magnitude / 100);
  write_two(out, static_cast<std::uint32_t>(magnitude % 100));
  return out + 2;
}

}  // namespace estgraph
