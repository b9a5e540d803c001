#include "estgraph/gnuplot_figure.hpp"

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "estgraph/error.hpp"

namespace estgraph {

namespace {

/// Full path of an executable found on PATH, or empty.
std::filesystem::path find_on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return {};
  std::stringstream folders(path);
  std::string folder;
  while (std::getline(folders, folder, ':')) {
    if (folder.empty()) continue;
    const std::filesystem::path candidate = std::filesystem::path(folder) / name;
    std::error_code ec;
    const auto status = std::filesystem::status(candidate, ec);
    if (!ec && std::filesystem::is_regular_file(status) &&
        (status.permissions() & std::filesystem::perms::owner_exec) != std::filesystem::perms::none)
      return candidate;
  }
  return {};
}

std::string shell_quoted(const std::string& text) {
  std::string quoted = "'";
  for (char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

}  // namespace

std::string draw_gnuplot_figure(const std::filesystem::path& png, const std::string& commands,
                                int width, int height) {
  const std::filesystem::path gnuplot = find_on_path("gnuplot");
  if (gnuplot.empty()) return "gnuplot not found on PATH; no figure " + png.filename().string();
  const std::filesystem::path folder = png.has_parent_path() ? png.parent_path() : ".";
  const std::string stem = png.stem().string();
  const std::filesystem::path script = folder / (stem + ".gp");
  {
    std::ofstream out(script, std::ios::trunc);
    out << "set terminal pngcairo size " << width << "," << height << "\n"
        << "set output '" << png.filename().string() << "'\n"
        << commands;
    if (!out) throw Error("cannot write the gnuplot script " + script.string());
  }
  const std::string log = stem + ".gnuplot.log";
  const std::string command = "cd " + shell_quoted(folder.string()) + " && " +
                              shell_quoted(gnuplot.string()) + " " +
                              shell_quoted(script.filename().string()) + " > " +
                              shell_quoted(log) + " 2>&1";
  const int status = std::system(command.c_str());
  if (status != 0)
    return "gnuplot failed (exit status " + std::to_string(status) + ") drawing " +
           png.filename().string() + ", see " + (folder / log).string();
  return {};
}

}  // namespace estgraph
