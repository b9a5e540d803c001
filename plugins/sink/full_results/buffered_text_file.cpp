#include "buffered_text_file.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstring>

#include "estgraph/error.hpp"
#include "estgraph/shortest_decimal.hpp"

namespace estgraph::plugins::full_results {

BufferedTextFile::BufferedTextFile(const std::filesystem::path& path, std::size_t buffer_bytes)
    : path_(path), buffer_(std::max(buffer_bytes, 2 * kShortestDecimalBytes)) {
  file_.reset(std::fopen(path.c_str(), "wb"));
  if (!file_) throw DataError("cannot write " + path.string() + ": " + std::strerror(errno));
  // The buffer below is the only one: stdio's would copy every byte a second time.
  std::setvbuf(file_.get(), nullptr, _IONBF, 0);
}

BufferedTextFile::~BufferedTextFile() = default;

void BufferedTextFile::drain() {
  if (used_ == 0) return;
  if (std::fwrite(buffer_.data(), 1, used_, file_.get()) != used_)
    throw DataError("error while writing " + path_.string() + ": " + std::strerror(errno));
  used_ = 0;
}

void BufferedTextFile::make_room(std::size_t bytes) {
  drain();
  if (buffer_.size() < bytes) buffer_.resize(bytes);
}

void BufferedTextFile::text(std::string_view s) {
  while (!s.empty()) {
    if (used_ == buffer_.size()) drain();
    const std::size_t n = std::min(s.size(), buffer_.size() - used_);
    std::memcpy(buffer_.data() + used_, s.data(), n);
    used_ += n;
    s.remove_prefix(n);
  }
}

void BufferedTextFile::number(double x) {
  reserve(kShortestDecimalBytes);
  used_ = static_cast<std::size_t>(write_csv_decimal(buffer_.data() + used_, x) - buffer_.data());
}

void BufferedTextFile::integer(long long x) {
  reserve(kNumberBytes);
  const std::to_chars_result r = std::to_chars(buffer_.data() + used_, buffer_.data() + buffer_.size(), x);
  used_ = static_cast<std::size_t>(r.ptr - buffer_.data());
}

void BufferedTextFile::close() {
  drain();
  std::FILE* f = file_.release();
  if (std::fclose(f) != 0) throw DataError("error while writing " + path_.string() + ": " + std::strerror(errno));
}

}  // namespace estgraph::plugins::full_results
