#pragma once
/// \file buffered_text_file.hpp
/// A text file written through one fixed buffer: numbers are formatted in the shortest
/// representation that reads back to the same double (write_shortest_decimal: the text of
/// std::to_chars) straight into the buffer, which goes to the file with one fwrite whenever it
/// fills. No per-cell stream or printf.

#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace estgraph::plugins::full_results {

class BufferedTextFile {
 public:
  /// Creates (truncates) `path`; throws DataError "cannot write <path>: <reason>".
  explicit BufferedTextFile(const std::filesystem::path& path, std::size_t buffer_bytes = 1 << 20);
  ~BufferedTextFile();
  BufferedTextFile(const BufferedTextFile&) = delete;
  BufferedTextFile& operator=(const BufferedTextFile&) = delete;

  void text(std::string_view s);
  void character(char c) {
    if (used_ == buffer_.size()) drain();
    buffer_[used_++] = c;
  }
  /// Shortest round-trip decimal; "nan", "inf", "-inf" for non-finite values.
  void number(double x);
  void integer(long long x);
  /// Room for `bytes` characters written straight into the buffer (grown if it is smaller):
  /// where they go; commit(end) once they are written. One check for a run of cells.
  char* room(std::size_t bytes) {
    if (__builtin_expect(buffer_.size() - used_ < bytes, 0)) make_room(bytes);
    return buffer_.data() + used_;
  }
  void commit(const char* end) { used_ = static_cast<std::size_t>(end - buffer_.data()); }
  /// Writes everything and closes; throws DataError naming the path on a write error. The
  /// destructor closes without reporting (an exception is already on its way then).
  void close();

 private:
  /// Room for one formatted integer (numbers: kShortestDecimalBytes).
  static constexpr std::size_t kNumberBytes = 32;
  void reserve(std::size_t bytes) {
    if (buffer_.size() - used_ < bytes) drain();
  }
  void drain();
  void make_room(std::size_t bytes);

  std::filesystem::path path_;
  struct Closer {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  std::unique_ptr<std::FILE, Closer> file_;
  std::vector<char> buffer_;
  std::size_t used_ = 0;
};

}  // namespace estgraph::plugins::full_results
