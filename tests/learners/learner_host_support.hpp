#pragma once
// Shared by the learner tests that run configs through the host.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "estgraph/framework/experiment_runner.hpp"

namespace learner_test {

/// Quiet, two threads, `runs` runs, plugins from the build tree, results in a fresh scratch
/// folder named after the test.
inline estgraph::framework::RunOptions host_options(const std::string& name, int runs) {
  estgraph::framework::RunOptions options;
  options.output_directory = std::filesystem::temp_directory_path() / ("estgraph_test_learners_" + name);
  std::filesystem::remove_all(options.output_directory);
  options.runs = runs;
  options.threads = 2;
  options.quiet = true;
  options.plugin_paths = {ESTGRAPH_BUILD_PLUGIN_DIR};
  return options;
}

/// A CSV file as rows of cells (no quoting: the sinks write none).
inline std::vector<std::vector<std::string>> read_csv(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream split(line);
    for (std::string cell; std::getline(split, cell, ',');) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

}  // namespace learner_test
