#pragma once
/// \file input_file.hpp
/// Opening a file the user named as input (a data file, a graph, a scenario) so that a wrong
/// path can only produce an error, never a hang: a character device (/dev/zero), a FIFO, a
/// socket or a folder is refused before the first byte is read (a FIFO is never opened: that
/// would block), and a file above a stated size is refused too. Readers of line-based formats
/// read with read_bounded_line() so that one absurdly long line cannot take all the memory.
/// The limits are listed in docs/limits.md.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace estgraph {

/// Largest data file (RINEX, CSV, RTKLIB .pos) a reader accepts: 1 GiB.
inline constexpr std::uintmax_t kMaxDataFileBytes = std::uintmax_t{1} << 30;
/// Largest configuration file (graph, scenario YAML): 16 MiB.
inline constexpr std::uintmax_t kMaxConfigFileBytes = std::uintmax_t{16} << 20;
/// Longest line of a line-based data file: 1 MiB.
inline constexpr std::size_t kMaxLineBytes = std::size_t{1} << 20;

/// Why `path` cannot be read as an input file of at most `max_bytes`, or "" when it can:
/// "no such file", "it is a folder, not a regular file", "it is a character device, not a
/// regular file", "it is 3000000000 bytes, more than the limit of 1073741824 bytes
/// (docs/limits.md)", "not readable (permission denied)".
std::string input_file_problem(const std::filesystem::path& path, std::uintmax_t max_bytes);

/// Opens a regular file for binary reading after input_file_problem(); throws
/// DataError("<path>: cannot open <what>: <problem>").
std::ifstream open_regular_input_file(const std::filesystem::path& path, const std::string& what,
                                      std::uintmax_t max_bytes = kMaxDataFileBytes);

/// The whole file (same checks, same error), read in one go; a file that grew past
/// `max_bytes` while being read is refused as well.
std::string read_regular_input_file(const std::filesystem::path& path, const std::string& what,
                                    std::uintmax_t max_bytes = kMaxDataFileBytes);

/// Outcome of read_bounded_line().
enum class LineRead { Line, EndOfFile, TooLong };

/// Reads one line (without '\n'; a trailing '\r' is kept) of at most `max_bytes` bytes.
/// TooLong leaves the stream in the middle of the line: the caller reports an error.
LineRead read_bounded_line(std::istream& in, std::string& line, std::size_t max_bytes = kMaxLineBytes);

/// Removes a UTF-8 byte-order mark (EF BB BF) from the start of `text`; true if there was one.
bool strip_utf8_bom(std::string& text);

}  // namespace estgraph
