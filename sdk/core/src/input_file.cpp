#include "estgraph/input_file.hpp"

#include <cerrno>
#include <cstring>
#include <istream>

#include "estgraph/error.hpp"

namespace estgraph {

namespace fs = std::filesystem;

namespace {

const char* type_name(fs::file_type type) {
  switch (type) {
    case fs::file_type::directory: return "a folder";
    case fs::file_type::character: return "a character device";
    case fs::file_type::block: return "a block device";
    case fs::file_type::fifo: return "a FIFO (named pipe)";
    case fs::file_type::socket: return "a socket";
    default: return "not a regular file";
  }
}

std::string refusal(const fs::path& path, const std::string& what, const std::string& problem) {
  return path.string() + ": cannot open " + what + ": " + problem;
}

}  // namespace

std::string input_file_problem(const fs::path& path, std::uintmax_t max_bytes) {
  std::error_code ec;
  // status() follows symbolic links: a link to a regular file is fine, a link to /dev/zero is not.
  const fs::file_status status = fs::status(path, ec);
  if (ec || status.type() == fs::file_type::not_found) {
    if (ec && ec != std::errc::no_such_file_or_directory) return ec.message();
    return "no such file";
  }
  if (status.type() != fs::file_type::regular) {
    const std::string kind = type_name(status.type());
    return "it is " + kind + (kind == "not a regular file" ? "" : ", not a regular file");
  }
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) return ec.message();
  if (size > max_bytes)
    return "it is " + std::to_string(size) + " bytes, more than the limit of " + std::to_string(max_bytes) +
           " bytes (docs/limits.md)";
  return "";
}

std::ifstream open_regular_input_file(const fs::path& path, const std::string& what, std::uintmax_t max_bytes) {
  const std::string problem = input_file_problem(path, max_bytes);
  if (!problem.empty()) throw DataError(refusal(path, what, problem));
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int error = errno;
    throw DataError(refusal(path, what, error != 0 ? std::string("not readable (") + std::strerror(error) + ")"
                                                   : std::string("not readable")));
  }
  return in;
}

std::string read_regular_input_file(const fs::path& path, const std::string& what, std::uintmax_t max_bytes) {
  std::ifstream in = open_regular_input_file(path, what, max_bytes);
  std::string content;
  // Sized once from the file: growing by doubling would copy (and page in) the text again and
  // again. A file that grows meanwhile still reads to its end, within max_bytes.
  std::error_code size_error;
  const std::uintmax_t size = fs::file_size(path, size_error);
  if (!size_error && size <= max_bytes) content.reserve(static_cast<std::size_t>(size));
  char buffer[1 << 16];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
    content.append(buffer, static_cast<std::size_t>(in.gcount()));
    if (content.size() > max_bytes)
      throw DataError(refusal(path, what, "it grew past the limit of " + std::to_string(max_bytes) +
                                              " bytes while being read (docs/limits.md)"));
  }
  if (in.bad()) throw DataError(refusal(path, what, "a read error occurred"));
  return content;
}

LineRead read_bounded_line(std::istream& in, std::string& line, std::size_t max_bytes) {
  line.clear();
  std::streambuf* buffer = in.rdbuf();
  if (buffer == nullptr) return LineRead::EndOfFile;
  bool any = false;
  for (;;) {
    const int c = buffer->sbumpc();
    if (c == std::char_traits<char>::eof()) {
      in.setstate(std::ios::eofbit);
      return any ? LineRead::Line : LineRead::EndOfFile;
    }
    any = true;
    if (c == '\n') return LineRead::Line;
    if (line.size() >= max_bytes) return LineRead::TooLong;
    line.push_back(static_cast<char>(c));
  }
}

bool strip_utf8_bom(std::string& text) {
  if (text.size() >= 3 && text.compare(0, 3, "\xEF\xBB\xBF") == 0) {
    text.erase(0, 3);
    return true;
  }
  return false;
}

}  // namespace estgraph
