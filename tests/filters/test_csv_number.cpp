// The CSV reader's number parser (fast_float) against std::from_chars, which the reader used
// before: the same double bit for bit, and the same verdict (not a number / not finite), on
// edge cases (17-digit values, subnormals, underflow and overflow, huge exponents, signed
// zeros, a leading '+', hexadecimal, inf and nan spellings) and on 400 000 random cells.
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>

#include "../../plugins/source/csv_measurements/csv_number.hpp"

using estgraph::plugins::CsvNumber;
using estgraph::plugins::parse_csv_number;

namespace {

/// The rule of the reader before fast_float: std::from_chars after one leading '+'; an error,
/// unread text, out of range or a non-finite value refuse the cell.
CsvNumber reference(const std::string& cell, double& value) {
  const char* first = cell.data();
  const char* const last = cell.data() + cell.size();
  if (last - first > 1 && first[0] == '+' && first[1] != '-') ++first;
  value = 0.0;
  const auto [end, error] = std::from_chars(first, last, value);
  if (error == std::errc::invalid_argument || end != last) return CsvNumber::NotANumber;
  if (error == std::errc::result_out_of_range || !std::isfinite(value)) return CsvNumber::NotFinite;
  return CsvNumber::Finite;
}

std::uint64_t bits(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

const char* name(CsvNumber n) {
  return n == CsvNumber::Finite ? "finite" : n == CsvNumber::NotANumber ? "not a number" : "not finite";
}

/// Same verdict as the reference, and for a finite number the same bits.
void expect_as_from_chars(const std::string& cell) {
  double expected = 0.0, parsed = 0.0;
  const CsvNumber want = reference(cell, expected);
  const CsvNumber got = parse_csv_number(cell, parsed);
  ASSERT_EQ(got, want) << "'" << cell << "': " << name(got) << ", std::from_chars: " << name(want);
  if (want == CsvNumber::Finite) ASSERT_EQ(bits(parsed), bits(expected)) << "'" << cell << "'";
}

}  // namespace

TEST(CsvNumber, EdgeCasesAsStdFromChars) {
  const char* cells[] = {
      "0", "-0", "+0", "0.0", "-0.0e-400", "0e999999", "+-1", "-+1", "+", "-", ".", "+.", "-.5", "+.5e-3", "5.", "1e",
      "1e+", "1e-", "1E5", "1e+05", "00000001.5", "1_", " 1", "1 ", "1,5",
      // 17 significant digits, halfway cases, the largest and smallest normals
      "1418.7009177892905", "0.77412146860407294", "-4.5651663173900685", "9007199254740993", "9007199254740992.5",
      "2.2250738585072011e-308", "2.2250738585072014e-308", "1.7976931348623157e308", "1.7976931348623158e308",
      "1.797693134862315807e308", "1.7976931348623159e308", "123456789012345678901234567890",
      "0.1000000000000000055511151231257827021181583404541015625", "7.2057594037927933e16",
      // subnormals and underflow
      "4.9406564584124654e-324", "4.9e-324", "5e-324", "3e-324", "2.4703282292062328e-324", "2.4703282292062327e-324",
      "2e-324", "1e-400", "-1e-400", "0.000001e-320", "1e-99999999999999999999",
      // overflow and huge exponents
      "1e308", "1e309", "-1e400", "1e99999999999999999999", "0.00001e313",
      // non-finite and hexadecimal spellings
      "inf", "-inf", "+inf", "INF", "infinity", "+Infinity", "infinit", "nan", "+nan", "NaN", "nan(123)", "nan(", "0x1p3",
      "0x10", "1p3", "1d5"};
  for (const char* cell : cells) expect_as_from_chars(cell);
}

TEST(CsvNumber, RandomCellsAsStdFromChars) {
  std::mt19937_64 random(20261224);
  char buffer[64];
  // Doubles of every magnitude (random bit patterns) printed as the writers of CSV files do.
  const char* formats[] = {"%.17g", "%.16g", "%.15g", "%.6g", "%.3e", "%.20e", "%.1f"};
  for (int i = 0; i < 200000; ++i) {
    const std::uint64_t b = random();
    double x;
    std::memcpy(&x, &b, sizeof x);
    if (!std::isfinite(x)) continue;
    std::snprintf(buffer, sizeof buffer, formats[i % 7], x);
    expect_as_from_chars(buffer);
    if (i % 4 == 0) expect_as_from_chars(std::string("+") + buffer);
  }
  // Random digit strings: up to 30 digits around a point, exponents from -360 to 360.
  std::uniform_int_distribution<int> digits(0, 30), digit(0, 9), exponent(-360, 360), coin(0, 3);
  for (int i = 0; i < 200000; ++i) {
    std::string cell = coin(random) == 0 ? "-" : coin(random) == 0 ? "+" : "";
    const int before = digits(random), after = coin(random) == 0 ? 0 : digits(random);
    for (int k = 0; k < before; ++k) cell += static_cast<char>('0' + digit(random));
    if (after > 0 || coin(random) == 0) cell += '.';
    for (int k = 0; k < after; ++k) cell += static_cast<char>('0' + digit(random));
    if (coin(random) != 0) cell += (coin(random) == 0 ? "E" : "e") + std::to_string(exponent(random));
    expect_as_from_chars(cell);
  }
}
