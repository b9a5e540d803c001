#pragma once
/// \file input_file_check.hpp
/// What the host checks of an input file a graph names (ParameterType::InputFile) before
/// anything runs: it exists, it is a regular file — a folder, a device such as /dev/zero or a
/// FIFO would make a reader fail late, read forever or block — and it can be opened for
/// reading. Header checks are the plugin's (Plugin::check_inputs).

#include <cstdint>
#include <filesystem>
#include <string>

namespace estgraph::framework {

/// The pure rule, from what stat() and open() reported: `stat_errno` (0 when stat succeeded),
/// the file's `mode` (st_mode, used when stat succeeded) and `open_errno` (0 when opening it
/// for reading succeeded; only looked at for a regular file). "" when the file can be read,
/// else e.g. "does not exist", "is a character device, not a regular file",
/// "is not readable (Permission denied)".
std::string input_file_problem(int stat_errno, std::uint32_t mode, int open_errno);

/// Applies the rule to `path` (symbolic links followed; a regular file is opened and closed,
/// never read). "" when it can be read.
std::string input_file_problem(const std::filesystem::path& path);

}  // namespace estgraph::framework
