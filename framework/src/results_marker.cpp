#include "estgraph/framework/results_marker.hpp"

#include <algorithm>
#include <fstream>
#include <optional>
#include <unordered_map>
#include <utility>
#include <vector>

#include "estgraph/error.hpp"
#include "estgraph/framework/percent_escape.hpp"
#include "estgraph/version.hpp"

namespace estgraph::framework {

namespace fs = std::filesystem;

namespace {

constexpr const char* kMarkerHeader = "estgraph-results";

constexpr std::string_view kEscaped = "\n\r";  // a name is one line
std::string encode(const std::string& path) { return percent_encode(path, kEscaped); }
std::optional<std::string> decode(const std::string& text) { return percent_decode(text, kEscaped); }

std::string relative_name(const fs::path& entry, const fs::path& folder) {
  return entry.lexically_relative(folder).generic_string();
}

struct Listed {
  bool directory = false;
  std::uintmax_t size = 0;
};

struct Marker {
  std::string state;
  std::unordered_map<std::string, Listed> entries;
};

/// Parses a marker; `problem` says why it could not be read.
std::optional<Marker> read_marker(const fs::path& file, std::string& problem) {
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    problem = "cannot be opened";
    return std::nullopt;
  }
  Marker marker;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const std::string where = "line " + std::to_string(number);
    if (number == 1) {
      const std::string prefix = std::string(kMarkerHeader) + " ";
      if (line.compare(0, prefix.size(), prefix) != 0) {
        problem = "line 1 is not '" + std::string(kMarkerHeader) + " <version>'";
        return std::nullopt;
      }
      if (line.substr(prefix.size()) != std::to_string(kResultsMarkerVersion)) {
        problem = "format version '" + line.substr(prefix.size()) + "', this estgraph reads version " +
                  std::to_string(kResultsMarkerVersion);
        return std::nullopt;
      }
      continue;
    }
    if (line.empty() || line[0] == '#') continue;
    if (line.compare(0, 6, "state ") == 0) {
      marker.state = line.substr(6);
    } else if (line.compare(0, 2, "d ") == 0) {
      const std::optional<std::string> path = decode(line.substr(2));
      if (!path || path->empty()) {
        problem = where + " names no folder";
        return std::nullopt;
      }
      marker.entries[*path] = Listed{true, 0};
    } else if (line.compare(0, 2, "f ") == 0) {
      const std::size_t space = line.find(' ', 2);
      const std::string size_text = space == std::string::npos ? std::string() : line.substr(2, space - 2);
      if (size_text.empty() || !std::all_of(size_text.begin(), size_text.end(), [](char c) { return c >= '0' && c <= '9'; }) ||
          size_text.size() > 19) {
        problem = where + " has no file size";
        return std::nullopt;
      }
      const std::optional<std::string> path = decode(line.substr(space + 1));
      if (!path || path->empty()) {
        problem = where + " names no file";
        return std::nullopt;
      }
      marker.entries[*path] = Listed{false, std::stoull(size_text)};
    } else {
      problem = where + " is not 'state', 'd' or 'f'";
      return std::nullopt;
    }
  }
  if (number == 0) {
    problem = "it is empty";
    return std::nullopt;
  }
  return marker;
}

std::string describe_entries(const std::vector<std::string>& entries) {
  std::string out;
  for (std::size_t i = 0; i < entries.size() && i < kForeignEntriesListed; ++i) out += (i ? ", " : "") + entries[i];
  if (entries.size() > kForeignEntriesListed)
    out += ", and " + std::to_string(entries.size() - kForeignEntriesListed) + " more";
  return out;
}

}  // namespace

void write_results_marker(const fs::path& folder, const std::string& state) {
  std::vector<std::pair<std::string, std::string>> lines;  // (path, line) sorted by path
  std::error_code ec;
  fs::recursive_directory_iterator it(folder, ec), end;
  for (; !ec && it != end; it.increment(ec)) {
    const fs::file_status status = it->symlink_status(ec);
    if (ec) break;
    const std::string name = relative_name(it->path(), folder);
    if (name == kResultsMarkerName) continue;
    if (fs::is_directory(status)) {
      lines.emplace_back(name, "d " + encode(name));
    } else if (fs::is_regular_file(status)) {
      const std::uintmax_t size = it->file_size(ec);
      if (ec) break;
      lines.emplace_back(name, "f " + std::to_string(size) + " " + encode(name));
    }
  }
  if (ec) throw Error("cannot list " + folder.string() + " to mark it as estgraph's: " + ec.message());
  std::sort(lines.begin(), lines.end());
  std::string text = std::string(kMarkerHeader) + " " + std::to_string(kResultsMarkerVersion) + "\nstate " + state +
                     "\n# Written by estgraph " ESTGRAPH_VERSION_STRING
                     ". estgraph replaces this folder on a later run only while it holds exactly the\n"
                     "# entries below (d: folder, f: file and its size in bytes); anything else in it makes estgraph refuse.\n";
  for (const auto& line : lines) text += line.second + "\n";
  const fs::path file = folder / kResultsMarkerName;
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) throw Error("cannot write " + file.string());
}

std::string results_marker_state(const fs::path& folder) {
  std::string problem;
  const std::optional<Marker> marker = read_marker(folder / kResultsMarkerName, problem);
  return marker ? marker->state : std::string();
}

void check_replaceable_results_folder(const fs::path& folder, const std::string& what) {
  const std::string name = what + " " + folder.string();
  std::error_code ec;
  const fs::file_status status = fs::symlink_status(folder, ec);
  if (status.type() == fs::file_type::not_found) return;
  if (ec) throw ConfigError(name + " cannot be examined: " + ec.message());
  if (fs::is_symlink(status)) {
    const fs::path target = fs::read_symlink(folder, ec);
    throw ConfigError(name + " is a symbolic link (to " + target.string() +
                      "); estgraph replaces a results folder as a whole and does not follow links: give the real "
                      "folder instead");
  }
  if (!fs::is_directory(status)) throw ConfigError(name + " exists and is not a folder");
  const bool empty = fs::is_empty(folder, ec);
  if (ec) throw ConfigError(name + " cannot be read: " + ec.message());
  if (empty) return;

  const fs::path marker_file = folder / kResultsMarkerName;
  const fs::file_status marker_status = fs::symlink_status(marker_file, ec);
  if (marker_status.type() == fs::file_type::not_found) {
    const bool legacy = fs::exists(fs::symlink_status(folder / "resolved.yaml", ec));
    throw ConfigError(name + " is not empty and holds no previous estgraph results (no " + kResultsMarkerName +
                      " marker" +
                      (legacy ? "; its resolved.yaml may come from an estgraph older than the marker, or not from estgraph"
                              : "") +
                      "): estgraph never deletes files it did not write; choose another folder with --out, or move "
                      "its contents away");
  }
  std::string problem = "it is not a regular file";
  std::optional<Marker> marker;
  if (fs::is_regular_file(marker_status)) marker = read_marker(marker_file, problem);
  if (!marker)
    throw ConfigError(name + " has a " + kResultsMarkerName + " marker this estgraph cannot read (" + problem +
                      "), so estgraph leaves the folder alone: choose another folder with --out");

  std::vector<std::string> foreign;
  fs::recursive_directory_iterator it(folder, ec), end;
  for (; !ec && it != end; it.increment(ec)) {
    const fs::file_status s = it->symlink_status(ec);
    if (ec) break;
    const std::string entry = relative_name(it->path(), folder);
    if (entry == kResultsMarkerName) continue;
    const auto listed = marker->entries.find(entry);
    const bool known = listed != marker->entries.end();
    if (fs::is_symlink(s)) {
      foreign.push_back(entry + " (symbolic link)");
    } else if (fs::is_directory(s)) {
      if (!known || !listed->second.directory) {
        foreign.push_back(entry + "/");
        it.disable_recursion_pending();  // its contents are foreign too; the folder names them all
      }
    } else if (fs::is_regular_file(s)) {
      if (!known) {
        foreign.push_back(entry);
      } else if (listed->second.directory) {
        foreign.push_back(entry + " (a file where estgraph made a folder)");
      } else {
        const std::uintmax_t size = it->file_size(ec);
        if (ec) break;
        if (size != listed->second.size)
          foreign.push_back(entry + " (changed since estgraph wrote it: " + std::to_string(size) + " bytes, was " +
                            std::to_string(listed->second.size) + ")");
      }
    } else {
      foreign.push_back(entry + " (not a regular file)");
    }
  }
  if (ec) throw ConfigError(name + " cannot be read completely (" + ec.message() + "), so estgraph leaves it alone");
  if (foreign.empty()) return;
  std::sort(foreign.begin(), foreign.end());
  throw ConfigError(name + " holds " + std::to_string(foreign.size()) + (foreign.size() == 1 ? " entry" : " entries") +
                    " estgraph did not write, so estgraph will not replace it (it never deletes files it did not "
                    "write): " +
                    describe_entries(foreign) + "; move them out of the folder or choose another folder with --out");
}

}  // namespace estgraph::framework
