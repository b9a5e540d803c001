#pragma once
/// \file percent_escape.hpp
/// Percent-escaping of the few characters a line-based file cannot hold in a field (the
/// results marker: CR and LF in file names; the run journal: also TAB, its separator):
/// '%' and each character of `escaped` become %XX (two upper-case hex digits).

#include <optional>
#include <string>
#include <string_view>

namespace estgraph::framework {

std::string percent_encode(const std::string& text, std::string_view escaped);

/// The inverse; nullopt if `text` holds a '%' that does not start the escape of '%' or of a
/// character of `escaped`.
std::optional<std::string> percent_decode(const std::string& text, std::string_view escaped);

}  // namespace estgraph::framework
