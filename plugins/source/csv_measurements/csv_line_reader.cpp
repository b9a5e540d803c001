#include "csv_line_reader.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "estgraph/error.hpp"
#include "estgraph/input_file.hpp"

namespace estgraph::plugins {

CsvLineReader::CsvLineReader(std::string path, std::size_t chunk_bytes)
    : path_(std::move(path)), in_(open_regular_input_file(path_, "the CSV file", kMaxDataFileBytes)) {
  if (chunk_bytes == 0) throw std::invalid_argument("CsvLineReader: chunk_bytes must be positive");
  buffer_.reset(new char[chunk_bytes]);  // uninitialised: every byte used is read first
  capacity_ = chunk_bytes;
  chunk_bytes_ = chunk_bytes;
}

CsvLineReader::CsvLineReader(std::string path, std::size_t chunk_bytes, std::uintmax_t begin, std::uintmax_t end,
                             int lines_before)
    : CsvLineReader(std::move(path), chunk_bytes) {
  in_.seekg(static_cast<std::streamoff>(begin));
  if (!in_) refuse("a read error occurred");
  begin_offset_ = begin;
  end_offset_ = end;
  line_number_ = lines_before;
}

std::size_t CsvLineReader::count_lines(int parts) {
  if (line_number_ != 0 || end_ != 0) throw std::logic_error("CsvLineReader::count_lines after next()");
  splits_.clear();
  std::uintmax_t size = 0;
  if (parts > 1) {
    in_.seekg(0, std::ios::end);
    size = static_cast<std::uintmax_t>(in_.tellg());
    in_.seekg(0);
    if (!in_) refuse("a read error occurred");
  }
  // The k-th split is the first line starting after byte k * size / parts.
  const auto target = [&](std::size_t k) { return (k + 1) * size / static_cast<std::uintmax_t>(parts); };
  std::size_t newlines = 0;
  bool ends_with_newline = true;  // an empty file has no line
  std::uintmax_t offset = 0;      // of buffer_[0] in the file
  for (;;) {
    const std::size_t bytes = read_some(buffer_.get(), capacity_);
    if (bytes == 0) break;
    for (const char *c = buffer_.get(), *end = c + bytes; (c = static_cast<const char*>(std::memchr(c, '\n', static_cast<std::size_t>(end - c)))) != nullptr; ++c) {
      ++newlines;
      const std::uintmax_t next_line = offset + static_cast<std::uintmax_t>(c - buffer_.get()) + 1;
      if (splits_.size() + 1 < static_cast<std::size_t>(parts) && next_line >= target(splits_.size()) && next_line < size)
        splits_.push_back(SplitPoint{next_line, static_cast<int>(newlines)});
    }
    ends_with_newline = buffer_[bytes - 1] == '\n';
    offset += bytes;
  }
  in_.clear();
  in_.seekg(0);
  if (!in_) refuse("a read error occurred");
  bytes_read_ = 0;
  return newlines + (ends_with_newline ? 0 : 1);
}

void CsvLineReader::stop_at(std::uintmax_t end) {
  end_offset_ = end;
  // Bytes already buffered beyond it (the header's chunk of a small first part) are dropped.
  const std::uintmax_t buffered_end = begin_offset_ + bytes_read_;
  if (buffered_end > end) {
    const std::uintmax_t excess = buffered_end - end;
    if (excess > end_ - begin_) throw std::logic_error("CsvLineReader::stop_at a point already read past");
    end_ -= static_cast<std::size_t>(excess);
    bytes_read_ -= excess;
    at_end_ = false;
  }
}

bool CsvLineReader::next(std::string_view& line) {
  for (;;) {
    const void* newline = begin_ < end_ ? std::memchr(buffer_.get() + begin_, '\n', end_ - begin_) : nullptr;
    std::size_t stop;
    if (newline != nullptr) {
      stop = static_cast<std::size_t>(static_cast<const char*>(newline) - buffer_.get());
    } else {
      if (end_ - begin_ > kMaxLineBytes) throw_line_too_long(line_number_ + 1);
      if (refill()) continue;
      if (begin_ == end_) return false;  // the last line ended with '\n'
      stop = end_;                       // (refill() moved the rest to the front)
    }
    if (stop - begin_ > kMaxLineBytes) throw_line_too_long(line_number_ + 1);
    line = std::string_view(buffer_.get() + begin_, stop - begin_);
    begin_ = std::min(stop + 1, end_);
    if (++line_number_ == 1 && line.substr(0, 3) == "\xEF\xBB\xBF") line.remove_prefix(3);  // a spreadsheet's BOM
    return true;
  }
}

bool CsvLineReader::refill() {
  if (at_end_) return false;
  if (begin_ > 0) {
    std::memmove(buffer_.get(), buffer_.get() + begin_, end_ - begin_);
    end_ -= begin_;
    begin_ = 0;
  }
  // A line longer than the buffer: room for it (next() refuses one above kMaxLineBytes first).
  if (end_ == capacity_) {
    std::unique_ptr<char[]> larger(new char[2 * capacity_]);
    std::memcpy(larger.get(), buffer_.get(), end_);
    buffer_ = std::move(larger);
    capacity_ *= 2;
  }
  const std::size_t bytes = read_some(buffer_.get() + end_, capacity_ - end_);
  if (bytes == 0) {
    at_end_ = true;
    return false;
  }
  end_ += bytes;
  return true;
}

std::size_t CsvLineReader::read_some(char* to, std::size_t size) {
  const std::uintmax_t position = begin_offset_ + bytes_read_;
  if (position >= end_offset_) return 0;
  size = static_cast<std::size_t>(std::min<std::uintmax_t>(size, end_offset_ - position));
  in_.read(to, static_cast<std::streamsize>(size));
  if (in_.bad()) refuse("a read error occurred");
  const std::size_t bytes = static_cast<std::size_t>(in_.gcount());
  bytes_read_ += bytes;
  if (begin_offset_ + bytes_read_ > kMaxDataFileBytes)
    refuse("it grew past the limit of " + std::to_string(kMaxDataFileBytes) + " bytes while being read (docs/limits.md)");
  return bytes;
}

void CsvLineReader::refuse(const std::string& problem) const {
  throw DataError(path_ + ": cannot open the CSV file: " + problem);
}

void CsvLineReader::throw_line_too_long(int number) const {
  throw DataError(path_ + ":" + std::to_string(number) + ":1: the line is longer than " + std::to_string(kMaxLineBytes) +
                  " bytes (docs/limits.md); is this a CSV text file?");
}

}  // namespace estgraph::plugins
