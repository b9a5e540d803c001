#pragma once
/// \file csv_line_reader.hpp
/// The lines of a text file read through one reused buffer, a chunk at a time (a line may span
/// chunks): reading takes the buffer's memory, whatever the size of the file. Lines end at
/// '\n' (a '\r' before it is left to the caller); the last line may lack it. A UTF-8
/// byte-order mark at the start of the file is skipped.
///
/// Errors are DataErrors worded as the readers of whole files word them:
///   <path>: cannot open the CSV file: <why> (estgraph/input_file.hpp)
///   <path>:<line>:1: the line is longer than 1048576 bytes (docs/limits.md); is this a CSV text file?

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace estgraph::plugins {

class CsvLineReader {
 public:
  /// Bytes read from the file at a time (the buffer grows beyond it only for a longer line).
  static constexpr std::size_t kDefaultChunkBytes = std::size_t{1} << 16;

  /// Opens `path` (a regular file of at most kMaxDataFileBytes).
  explicit CsvLineReader(std::string path, std::size_t chunk_bytes = kDefaultChunkBytes);
  /// Opens `path` at byte `begin`, the start of line `lines_before` + 1 (a split point of
  /// count_lines()), to read the lines from there up to byte `end` (the next split point, or
  /// the end of the file for UINTMAX_MAX).
  CsvLineReader(std::string path, std::size_t chunk_bytes, std::uintmax_t begin, std::uintmax_t end, int lines_before);

  /// Where a file may be cut into parts read on their own: the start of a line.
  struct SplitPoint {
    std::uintmax_t offset = 0;  ///< byte offset of the line's first byte
    int lines_before = 0;       ///< lines before it
  };

  /// The lines of the file, counted in one pass over it before the first next(): an upper
  /// bound of its data rows, to size a data set once. With `parts` > 1, also records up to
  /// parts − 1 split points (split_points()) near k / parts of the file's bytes.
  std::size_t count_lines(int parts = 1);
  const std::vector<SplitPoint>& split_points() const { return splits_; }
  /// Reads no byte at or beyond `end` (a split point; the part's lines then end there).
  void stop_at(std::uintmax_t end);

  /// The next line (without '\n'), valid until the next call; false at the end of the file.
  bool next(std::string_view& line);
  /// 1-based number of the line next() returned last.
  int line_number() const { return line_number_; }
  const std::string& path() const { return path_; }
  std::size_t chunk_bytes() const { return chunk_bytes_; }

 private:
  /// Moves the unread bytes to the front of the buffer and appends what the file has next;
  /// false at the end of the file.
  bool refill();
  /// Reads up to `size` bytes to `to`, counting them against the file size limit.
  std::size_t read_some(char* to, std::size_t size);
  [[noreturn]] void refuse(const std::string& problem) const;
  [[noreturn]] void throw_line_too_long(int number) const;

  std::string path_;
  std::ifstream in_;
  std::unique_ptr<char[]> buffer_;
  std::size_t chunk_bytes_ = 0;      // read at a time
  std::size_t capacity_ = 0;         // bytes of buffer_
  std::size_t begin_ = 0, end_ = 0;  // the unread bytes are buffer_[begin_, end_)
  bool at_end_ = false;              // of the file: buffer_ holds the rest
  std::uintmax_t bytes_read_ = 0;    // in this pass
  std::uintmax_t begin_offset_ = 0;  // of the first byte this reader reads
  std::uintmax_t end_offset_ = UINTMAX_MAX;  // reading stops there
  int line_number_ = 0;
  std::vector<SplitPoint> splits_;
};

}  // namespace estgraph::plugins
