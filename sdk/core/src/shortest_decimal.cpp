#include "estgraph/shortest_decimal.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace estgraph {

namespace {

constexpr char kDigitPairs[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

constexpr std::uint64_t kPowersOf10[] = {1ull,
                                         10ull,
                                         100ull,
                                         1000ull,
                                         10000ull,
                                         100000ull,
                                         1000000ull,
                                         10000000ull,
                                         100000000ull,
                                         1000000000ull,
                                         10000000000ull,
                                         100000000000ull,
                                         1000000000000ull,
                                         10000000000000ull,
                                         100000000000000ull,
                                         1000000000000000ull,
                                         10000000000000000ull,
                                         100000000000000000ull,
                                         1000000000000000000ull,
                                         10000000000000000000ull};

/// Decimal digits of d > 0: floor(log2(d)+1)·log10(2) (1233/4096 ≈ log10 2) is the count or
/// one less.
int digit_count(std::uint64_t d) {
  const int bits = 64 - __builtin_clzll(d);
  const int guess = (bits * 1233) >> 12;
  return guess + (d >= kPowersOf10[guess]);
}

void write_pair(char* at, std::uint32_t two_digits) { std::memcpy(at, kDigitPairs + 2 * two_digits, 2); }

void write_eight(char* at, std::uint32_t eight_digits) {
  const std::uint32_t high = eight_digits / 10000, low = eight_digits % 10000;
  write_pair(at, high / 100);
  write_pair(at + 2, high % 100);
  write_pair(at + 4, low / 100);
  write_pair(at + 6, low % 100);
}

/// The k digits of d at digits[0..k), in 32-bit pieces of eight (64-bit divisions are slow).
void write_digits(char* digits, std::uint64_t d, int k) {
  char* end = digits + k;
  while (d >= 100000000) {
    end -= 8;
    write_eight(end, static_cast<std::uint32_t>(d % 100000000));
    d /= 100000000;
  }
  auto rest = static_cast<std::uint32_t>(d);
  while (rest >= 100) {
    end -= 2;
    write_pair(end, rest % 100);
    rest /= 100;
  }
  if (rest >= 10) write_pair(end - 2, rest);
  else end[-1] = static_cast<char>('0' + rest);
}

}  // namespace

char* write_shortest_decimal(char* out, double x) {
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
  const int k = digit_count(d);
  char digits[48];  // 24-byte copies below read past the k ≤ 17 digits
  write_digits(digits, d, k);

  const int exponent = e + k - 1;  // of the first digit, for "%e"
  const int magnitude = exponent < 0 ? -exponent : exponent;
  const int scientific_length = k + (k > 1 ? 1 : 0) + 2 + (magnitude >= 100 ? 3 : 2);
  const int fixed_length = e >= 0 ? k + e : (k + e > 0 ? k + 1 : 2 - e);
  if (fixed_length <= scientific_length) {
    if (e > 0 && std::fabs(x) >= 9007199254740992.0) {
      // An integer beyond 2^53 in "%f" form: std::to_chars writes its exact digits, not the
      // shortest ones padded with zeros.
      return std::to_chars(out, out + kShortestDecimalBytes, std::fabs(x)).ptr;
    }
    if (e >= 0) {  // ddd000
      std::memcpy(out, digits, 24);
      out += k;
      std::memset(out, '0', 24);
      return out + e;
    }
    if (k + e > 0) {  // ddd.ddd
      const int integer_digits = k + e;
      std::memcpy(out, digits, 24);
      out += integer_digits;
      *out++ = '.';
      std::memcpy(out, digits + integer_digits, 24);
      return out + (k - integer_digits);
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
    std::memcpy(out, digits + 1, 24);
    out += k - 1;
  }
  *out++ = 'e';
  *out++ = exponent < 0 ? '-' : '+';
  if (magnitude >= 100) *out++ = static_cast<char>('0' + magnitude / 100);
  write_pair(out, static_cast<std::uint32_t>(magnitude % 100));
  return out + 2;
}

}  // namespace estgraph
