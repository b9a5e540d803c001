#pragma once
/// \file plugin_registry.hpp
/// Discovery of plugins on search paths and lookup by name.
///
/// Search order (first match of a name wins; later libraries of the same name are recorded
/// as shadowed): the graph's `plugin_paths`, `--plugin-path` folders, the folders of the
/// environment variable ESTGRAPH_PLUGIN_PATH (colon-separated), then the built-in folders:
/// `<executable dir>/../lib/estgraph/plugins` (installed layout) and, for executables inside
/// the build tree, the build tree's plugin folder. An entry may also be one library file.
///
/// A name provided by two libraries is ambiguous: a graph that uses it is refused (naming both
/// files) unless its own `plugin_paths` names the library to use (graph_validation.cpp).
/// Folders and files with loose permissions are refused (plugin_file_security.hpp).

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "estgraph/framework/plugin_library.hpp"

namespace estgraph::framework {

/// A library that was found but not accepted (wrong ABI, Eigen settings, load failure, loose
/// permissions...), or a whole folder refused for its permissions (its files are not read).
struct PluginRefusal {
  std::filesystem::path path;
  std::string guessed_name;  ///< from the file name, see PluginLibrary::guess_name ("" for a folder)
  std::string reason;        ///< the full one-line message
  /// A refused folder: the guessed names of the libraries in it (from their file names).
  std::vector<std::string> folder_contents;
};

/// The folders of ESTGRAPH_PLUGIN_PATH, in order (empty entries skipped).
std::vector<std::filesystem::path> environment_plugin_directories();
/// The built-in folders described above (only those that exist).
std::vector<std::filesystem::path> builtin_plugin_directories();
/// `first` + `cli` + environment + built-in, without duplicates (by canonical path).
std::vector<std::filesystem::path> plugin_search_path(const std::vector<std::filesystem::path>& graph_paths,
                                                      const std::vector<std::filesystem::path>& cli_paths);

class PluginRegistry {
 public:
  PluginRegistry() = default;
  /// Scans every folder (not recursively; missing folders are skipped) and loads every
  /// estgraph plugin in it, in file-name order.
  explicit PluginRegistry(const std::vector<std::filesystem::path>& search_path);

  /// Scans one more folder, or adds one library file (lower priority than those already
  /// scanned). A folder with loose permissions is refused whole, without reading its files
  /// (unless ESTGRAPH_ALLOW_INSECURE_PLUGINS=1).
  void scan(const std::filesystem::path& directory);
  /// Adds one library file (throws PluginError if it is refused).
  PluginLibraryPtr add(const std::filesystem::path& file);

  /// nullptr when unknown. The first library found for the name (see providers()).
  PluginLibraryPtr find(const std::string& name) const;
  /// Every accepted library that provides `name`, in search order (the first is find()'s);
  /// more than one means the name is ambiguous.
  std::vector<PluginLibraryPtr> providers(const std::string& name) const;
  /// The library or PluginError with unknown_plugin_message().
  PluginLibraryPtr require(const std::string& name) const;
  /// "unknown plugin 'filter.kalmen'; close names: filter.kalman; ..." or the refusal reason
  /// of a library that would have provided this name.
  std::string unknown_plugin_message(const std::string& name) const;

  /// All accepted plugin names, sorted.
  std::vector<std::string> names() const;
  const std::map<std::string, PluginLibraryPtr>& libraries() const { return by_name_; }
  const std::vector<PluginRefusal>& refusals() const { return refusals_; }
  /// "filter.x in /b/filter_x.so is shadowed by /a/filter_x.so".
  const std::vector<std::string>& shadowed() const { return shadowed_; }
  /// One line for the host to print once when ESTGRAPH_ALLOW_INSECURE_PLUGINS=1 let
  /// libraries or folders with loose permissions load, naming each; "" when none did.
  std::string insecure_warning() const;
  const std::vector<std::filesystem::path>& search_path() const { return search_path_; }

 private:
  std::vector<std::filesystem::path> search_path_;
  std::map<std::string, PluginLibraryPtr> by_name_;
  std::vector<std::filesystem::path> loaded_files_;  // canonical
  std::vector<PluginRefusal> refusals_;
  std::vector<std::string> shadowed_;
  std::map<std::string, std::vector<PluginLibraryPtr>> providers_;
  std::vector<std::string> insecure_folders_;  // problems of the folders loaded from anyway
};

}  // namespace estgraph::framework
