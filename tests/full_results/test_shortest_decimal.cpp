// estgraph::write_shortest_decimal against the independent reference it promises to equal:
// the text of std::to_chars(first, last, x) (libstdc++'s Ryu), on random bit patterns (every
// exponent, subnormals), filter-like values, integers, decimal fractions and the powers of 2
// and 10 with their neighbours, numbers of every digit count 1..17 at every decimal exponent
// (both sides of every "%f"/"%e" boundary, and digit strings with long runs of 0 and 9 where
// the digits are written in groups of eight), subnormals and integers up to 2^53; and every
// text reads back to the same double (std::strtod). Built twice: with the SSE2 digit writer
// and with the portable one (ESTGRAPH_SHORTEST_DECIMAL_SCALAR, test_shortest_decimal_scalar).
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <string_view>

#include "estgraph/shortest_decimal.hpp"

namespace {

class AgainstToChars {
 public:
  void check(double x) {
    char mine[estgraph::kShortestDecimalBytes + 8];
    char reference[64];
    const char* mine_end = estgraph::write_shortest_decimal(mine, x);
    const char* reference_end = std::to_chars(reference, reference + sizeof reference, x).ptr;
    const std::string_view a(mine, static_cast<std::size_t>(mine_end - mine));
    const std::string_view b(reference, static_cast<std::size_t>(reference_end - reference));
    ++checked;
    if (a != b && ++differing <= 10)
      ADD_FAILURE() << "x = " << std::hexfloat << x << ": wrote '" << a << "', std::to_chars '" << b << "'";
    if (std::isfinite(x)) {
      const double back = std::strtod(std::string(a).c_str(), nullptr);
      if (std::memcmp(&back, &x, sizeof x) != 0 && ++not_round_tripping <= 10)
        ADD_FAILURE() << "'" << a << "' reads back as " << std::hexfloat << back << ", not " << x;
    }
  }
  long checked = 0, differing = 0, not_round_tripping = 0;
};

}  // namespace

TEST(ShortestDecimal, EqualsStdToCharsAndRoundTrips) {
  AgainstToChars c;
  std::mt19937_64 random(20261224);
  for (int i = 0; i < 3000000; ++i) {
    const std::uint64_t bits = random();
    double x;
    std::memcpy(&x, &bits, sizeof x);
    if (!std::isnan(x)) c.check(x);
  }
  std::normal_distribution<double> filter_like(0.0, 1000.0);
  for (int i = 0; i < 1000000; ++i) c.check(filter_like(random));
  for (long i = -100000; i <= 100000; ++i) {
    const double k = static_cast<double>(i);
    for (const double x : {k, 0.5 * k, 0.1 * k, 1e-7 * k, 1e15 * k, 1e17 * k, 1e22 * k}) c.check(x);
  }
  for (int p = -330; p <= 310; ++p) {
    const double x = std::pow(10.0, p);
    for (const double y : {x, -x, std::nextafter(x, 0.0), std::nextafter(x, HUGE_VAL)}) c.check(y);
  }
  for (int p = -1074; p <= 1023; ++p) {
    const double x = std::ldexp(1.0, p);
    c.check(x);
    c.check(std::nextafter(x, 0.0));
  }
  const double limits = std::numeric_limits<double>::max();
  for (const double x : {0.0, -0.0, std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::min(),
                         limits, -limits, HUGE_VAL, -HUGE_VAL, 9007199254740992.0, 9007199254740993.0 * 10})
    c.check(x);
  EXPECT_EQ(c.differing, 0) << "of " << c.checked;
  EXPECT_EQ(c.not_round_tripping, 0) << "of " << c.checked;
  EXPECT_GT(c.checked, 5000000);
}

TEST(ShortestDecimal, EqualsStdToCharsForEveryDigitCountAndExponent) {
  AgainstToChars c;
  std::mt19937_64 random(20261225);
  std::uniform_int_distribution<int> digit(0, 9), coin(0, 1);
  char text[64];
  for (int k = 1; k <= 17; ++k) {
    for (int exponent = -325; exponent <= 309; ++exponent) {
      for (int sample = 0; sample < 6; ++sample) {
        // d.ddd…e±X with k digits: random ones, or only 0s and 9s (zero runs across the groups
        // of eight digits, carries to the next power of ten), first digit nonzero
        const bool zeros_and_nines = sample >= 3;
        std::string digits(1, static_cast<char>('1' + digit(random) % 9));
        if (zeros_and_nines) digits[0] = coin(random) ? '9' : '1';
        for (int i = 1; i < k; ++i)
          digits += static_cast<char>('0' + (zeros_and_nines ? 9 * coin(random) : digit(random)));
        std::snprintf(text, sizeof text, "%c.%se%d", digits[0], digits.c_str() + 1, exponent);
        const double x = std::strtod(text, nullptr);
        for (const double y : {x, -x, std::nextafter(x, 0.0), std::nextafter(x, HUGE_VAL)}) c.check(y);
      }
    }
  }
  for (int i = 0; i < 200000; ++i) {  // subnormals: 0 < bits < 2^52
    const std::uint64_t bits = random() >> (12 + i % 52);
    double x;
    std::memcpy(&x, &bits, sizeof x);
    c.check(x);
  }
  std::uniform_int_distribution<std::uint64_t> below_2_to_53(0, 9007199254740992ull);
  for (int i = 0; i < 300000; ++i) {
    const auto n = below_2_to_53(random) >> (i % 53);  // integers of every size up to 2^53
    c.check(static_cast<double>(n));
  }
  for (std::uint64_t power = 1; power <= 10000000000000000000ull / 10; power *= 10)
    for (const std::uint64_t n : {power - 1, power, power + 1, 2 * power - 1, 9 * power + 1})
      if (n <= 9007199254740992ull) c.check(static_cast<double>(n));
  for (int p = 0; p <= 53; ++p)
    for (const double n : {std::ldexp(1.0, p) - 1.0, std::ldexp(1.0, p), std::ldexp(1.0, p) + 1.0}) c.check(n);
  EXPECT_EQ(c.differing, 0) << "of " << c.checked;
  EXPECT_EQ(c.not_round_tripping, 0) << "of " << c.checked;
  EXPECT_GT(c.checked, 700000);
}

TEST(ShortestDecimal, WritesTheShortestFormExamples) {
  const auto text = [](double x) {
    char out[estgraph::kShortestDecimalBytes];
    return std::string(out, estgraph::write_shortest_decimal(out, x));
  };
  EXPECT_EQ(text(0.1), "0.1");
  EXPECT_EQ(text(-0.0), "-0");
  EXPECT_EQ(text(1e-7), "1e-07");
  EXPECT_EQ(text(123456.0), "123456");
  EXPECT_EQ(text(1e20), "1e+20");
  EXPECT_EQ(text(0.001), "0.001");
  EXPECT_EQ(text(1.0 / 3.0), "0.3333333333333333");
  EXPECT_EQ(text(-1.5e-300), "-1.5e-300");
  EXPECT_EQ(text(std::numeric_limits<double>::quiet_NaN()), "nan");
}

TEST(ShortestDecimal, CsvDecimalWritesEveryNanAsNanAndOtherwiseTheShortestForm) {
  const auto csv = [](double x) {
    char out[estgraph::kShortestDecimalBytes];
    return std::string(out, estgraph::write_csv_decimal(out, x));
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(csv(nan), "nan");
  EXPECT_EQ(csv(-nan), "nan");  // std::to_chars: "-nan"
  EXPECT_EQ(csv(std::numeric_limits<double>::signaling_NaN()), "nan");
  for (const double x : {0.1, -0.0, 1e-7, 123456.0, -HUGE_VAL, 999.507594373356}) {
    char reference[64];
    EXPECT_EQ(csv(x), std::string(reference, std::to_chars(reference, reference + sizeof reference, x).ptr));
  }
}
