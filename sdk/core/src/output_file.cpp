#include "estgraph/output_file.hpp"

#include <algorithm>
#include <iterator>
#include <system_error>

#include "estgraph/error.hpp"

namespace estgraph {

namespace fs = std::filesystem;

std::string output_name_problem(const std::string& name) {
  if (name.empty()) return "the file name is empty";
  if (name.front() == '/') return "it is an absolute path (a sink writes only inside its results folder)";
  for (const char c : name)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) return "it contains a control character";
  std::size_t start = 0;
  while (start <= name.size()) {
    const std::size_t end = std::min(name.find('/', start), name.size());
    const std::string component = name.substr(start, end - start);
    if (component.empty()) return "it has an empty path component ('//' or a trailing '/')";
    if (component == "..") return "it has a '..' component (a sink writes only inside its results folder)";
    if (component == ".") return "it has a '.' component";
    start = end + 1;
  }
  return {};
}

fs::path output_file(const RunContext& context, const std::string& name) {
  const std::string problem = output_name_problem(name);
  const fs::path file = context.output_directory / name;
  if (!problem.empty()) throw ConfigError("output file name '" + name + "' refused: " + problem);
  // Every existing step below the output folder must be a real folder, and the file itself a
  // regular file or absent: writing through a link would land wherever the link points.
  fs::path step = context.output_directory;
  const fs::path relative(name);
  for (auto it = relative.begin(); it != relative.end(); ++it) {
    step /= *it;
    std::error_code ec;
    const fs::file_status status = fs::symlink_status(step, ec);
    if (ec || status.type() == fs::file_type::not_found) break;  // the rest does not exist yet
    const bool last = std::next(it) == relative.end();
    if (fs::is_symlink(status))
      throw ConfigError("output file " + file.string() + " refused: " + step.string() +
                        " is a symbolic link; estgraph does not write through links in a results folder");
    if (!last && !fs::is_directory(status))
      throw ConfigError("output file " + file.string() + " refused: " + step.string() + " is not a folder");
    if (last && !fs::is_regular_file(status))
      throw ConfigError("output file " + file.string() + " refused: it exists and is not a regular file");
  }
  return file;
}

}  // namespace estgraph
