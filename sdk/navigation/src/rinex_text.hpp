#pragma once
// Private helpers of the RINEX readers: line-by-line reading with file:line error messages and
// fixed-column field parsing (RINEX is a Fortran fixed-format text file).

#include <fstream>
#include <string>

namespace estgraph::navigation::detail {

class RinexTextFile {
 public:
  /// Opens the file; throws DataError "<file>: cannot open <what>: ..." when it cannot be read,
  /// is not a regular file (a device, a FIFO, a folder) or is larger than kMaxDataFileBytes.
  RinexTextFile(const std::string& path, const std::string& what);

  /// Reads the next line (without the line terminator, trailing '\r' removed).
  /// Returns false at end of file; a line longer than kMaxLineBytes is an error.
  bool next();
  /// Like next(), but end of file is an error naming what was expected.
  void require_next(const std::string& expected);

  const std::string& line() const { return line_; }
  int line_number() const { return line_number_; }
  const std::string& path() const { return path_; }
  /// "file:line" of the current line.
  std::string where() const;

  /// Throws DataError("<file>:<line>: expected <expected> (got '<got>')").
  [[noreturn]] void fail(const std::string& expected, const std::string& got) const;
  /// Same, with got = the whole current line.
  [[noreturn]] void fail(const std::string& expected) const;

  /// Header label in columns 61-80, trimmed.
  std::string header_label() const;

  /// Columns [column, column + width) of the current line, as written (may be shorter when
  /// the line ends early).
  std::string field(int column, int width) const;
  bool blank(int column, int width) const;
  /// A real number in the field (Fortran D exponents accepted). Blank: `blank_value` if
  /// `allow_blank`, else an error. A field cut off by the end of the line is an error.
  double real(int column, int width, const std::string& what, bool allow_blank = false,
              double blank_value = 0.0) const;
  /// An integer in the field; blank handled as for real().
  int integer(int column, int width, const std::string& what, bool allow_blank = false,
              int blank_value = 0) const;

 private:
  std::string path_;
  std::ifstream stream_;
  std::string line_;
  int line_number_ = 0;
};

std::string trim(const std::string& text);

/// Whether a text looks like a RINEX header label ("PGM / RUN BY / DATE", "ION ALPHA", ...):
/// letters, digits, blanks and / # - : , ( ) only, with at least three letters and no '.' —
/// so that a data record met before END OF HEADER is reported, not taken as a header line.
bool is_header_label(const std::string& label);

}  // namespace estgraph::navigation::detail
