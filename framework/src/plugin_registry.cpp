#include "estgraph/framework/plugin_registry.hpp"

#include <boost/dll/runtime_symbol_info.hpp>
#include <algorithm>
#include <cstdlib>

#include "estgraph/error.hpp"
#include "estgraph/framework/close_names.hpp"
#include "estgraph/framework/plugin_file_security.hpp"

#ifndef ESTGRAPH_BUILD_PLUGIN_DIR
#define ESTGRAPH_BUILD_PLUGIN_DIR ""
#endif
#ifndef ESTGRAPH_BUILD_BINARY_DIR
#define ESTGRAPH_BUILD_BINARY_DIR ""
#endif

namespace estgraph::framework {

namespace fs = std::filesystem;

namespace {
fs::path canonical_or_self(const fs::path& p) {
  std::error_code ec;
  fs::path c = fs::weakly_canonical(p, ec);
  return ec ? p : c;
}

bool is_inside(const fs::path& child, const fs::path& parent) {
  const fs::path c = canonical_or_self(child), p = canonical_or_self(parent);
  auto ci = c.begin();
  for (auto pi = p.begin(); pi != p.end(); ++pi, ++ci) {
    if (pi->empty()) continue;  // trailing separator
    if (ci == c.end() || *ci != *pi) return false;
  }
  return true;
}
}  // namespace

std::vector<fs::path> environment_plugin_directories() {
  std::vector<fs::path> out;
  const char* value = std::getenv("ESTGRAPH_PLUGIN_PATH");
  if (value == nullptr) return out;
  std::string text(value);
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find(':', start), text.size());
    if (end > start) out.emplace_back(text.substr(start, end - start));
    start = end + 1;
  }
  return out;
}

std::vector<fs::path> builtin_plugin_directories() {
  std::vector<fs::path> out;
  std::error_code ec;
  fs::path executable;
  try {
    executable = boost::dll::program_location();
  } catch (const std::exception&) {
  }
  if (!executable.empty()) {
    const fs::path installed = executable.parent_path() / ".." / "lib" / "estgraph" / "plugins";
    if (fs::is_directory(installed, ec)) out.push_back(canonical_or_self(installed));
  }
  const fs::path build_plugins = ESTGRAPH_BUILD_PLUGIN_DIR;
  const fs::path build_tree = ESTGRAPH_BUILD_BINARY_DIR;
  // The build tree's plugin folder only serves executables of that build tree, so that an
  // installed estgraph never picks up a developer's half-built plugins.
  if (!build_plugins.empty() && fs::is_directory(build_plugins, ec) &&
      (executable.empty() || build_tree.empty() || is_inside(executable, build_tree)))
    out.push_back(canonical_or_self(build_plugins));
  return out;
}

std::vector<fs::path> plugin_search_path(const std::vector<fs::path>& graph_paths,
                                         const std::vector<fs::path>& cli_paths) {
  std::vector<fs::path> all;
  for (const auto* group : {&graph_paths, &cli_paths}) all.insert(all.end(), group->begin(), group->end());
  for (const fs::path& p : environment_plugin_directories()) all.push_back(p);
  for (const fs::path& p : builtin_plugin_directories()) all.push_back(p);
  std::vector<fs::path> out, seen;
  for (const fs::path& p : all) {
    const fs::path c = canonical_or_self(p);
    if (std::find(seen.begin(), seen.end(), c) != seen.end()) continue;
    seen.push_back(c);
    out.push_back(p);
  }
  return out;
}

PluginRegistry::PluginRegistry(const std::vector<fs::path>& search_path) {
  for (const fs::path& directory : search_path) scan(directory);
}

namespace {
bool has_library_extension(const fs::path& p) {
  return p.extension() == ".so" || p.extension() == ".dylib" || p.extension() == ".dll";
}
}  // namespace

void PluginRegistry::scan(const fs::path& directory) {
  search_path_.push_back(directory);
  std::error_code ec;
  if (fs::is_regular_file(directory, ec)) {
    // One library named explicitly (e.g. a graph's plugin_paths entry).
    const fs::path canonical = canonical_or_self(directory);
    if (!PluginLibrary::is_plugin_file(directory)) {
      refusals_.push_back({canonical, PluginLibrary::guess_name(canonical),
                           "plugin path " + directory.string() +
                               " is a file but not an estgraph plugin library (it exports no estgraph_plugin_handshake)",
                           {}});
      return;
    }
    try {
      add(directory);
    } catch (const PluginError&) {
      // recorded in refusals_ by add()
    }
    return;
  }
  if (!fs::is_directory(directory, ec)) return;
  std::vector<fs::path> files;
  for (const fs::directory_entry& entry : fs::directory_iterator(directory, ec)) {
    const fs::path& p = entry.path();
    if (has_library_extension(p)) files.push_back(p);
  }
  std::sort(files.begin(), files.end());
  // Who may write the folder decides whether any of its files is read at all.
  const fs::path canonical = canonical_or_self(directory);
  const std::string problem = plugin_path_problem(canonical, "plugin folder");
  if (!problem.empty()) {
    if (!insecure_plugins_allowed()) {
      PluginRefusal refusal{canonical, "", problem, {}};
      for (const fs::path& file : files) refusal.folder_contents.push_back(PluginLibrary::guess_name(file));
      refusals_.push_back(std::move(refusal));
      return;
    }
    insecure_folders_.push_back(problem.substr(0, problem.find(" — ")));
  }
  for (const fs::path& file : files) {
    if (!PluginLibrary::is_plugin_file(file)) continue;
    try {
      add(file);
    } catch (const PluginError&) {
      // recorded in refusals_ by add()
    }
  }
}

PluginLibraryPtr PluginRegistry::add(const fs::path& file) {
  const fs::path canonical = canonical_or_self(file);
  std::shared_ptr<PluginLibrary> library;
  try {
    library = PluginLibrary::load(canonical);
  } catch (const PluginError& e) {
    refusals_.push_back({canonical, PluginLibrary::guess_name(canonical), e.what(), {}});
    throw;
  }
  loaded_files_.push_back(canonical);
  auto [it, inserted] = by_name_.emplace(library->name(), library);
  if (!inserted) {
    if (it->second->path() != library->path()) {
      std::vector<PluginLibraryPtr>& all = providers_[library->name()];
      if (std::find(all.begin(), all.end(), library) == all.end()) {
        all.push_back(library);
        shadowed_.push_back(library->name() + " in " + library->path().string() + " is shadowed by " +
                            it->second->path().string() +
                            " (a graph using it must name one of them in its plugin_paths)");
      }
    }
    return it->second;
  }
  providers_[library->name()].push_back(library);
  return library;
}

std::vector<PluginLibraryPtr> PluginRegistry::providers(const std::string& name) const {
  auto it = providers_.find(name);
  return it == providers_.end() ? std::vector<PluginLibraryPtr>{} : it->second;
}

std::string PluginRegistry::insecure_warning() const {
  std::vector<std::string> items = insecure_folders_;
  for (const auto& [name, all] : providers_)
    for (const PluginLibraryPtr& library : all)
      items.insert(items.end(), library->insecure().begin(), library->insecure().end());
  std::sort(items.begin(), items.end());
  items.erase(std::unique(items.begin(), items.end()), items.end());
  if (items.empty()) return "";
  std::string out = std::string(kAllowInsecurePluginsVariable) +
                    "=1: loading plugins that anyone with write access could have replaced: ";
  for (std::size_t i = 0; i < items.size(); ++i) out += (i ? "; " : "") + items[i];
  return out;
}

PluginLibraryPtr PluginRegistry::find(const std::string& name) const {
  auto it = by_name_.find(name);
  return it == by_name_.end() ? nullptr : it->second;
}

PluginLibraryPtr PluginRegistry::require(const std::string& name) const {
  PluginLibraryPtr library = find(name);
  if (!library) throw PluginError(unknown_plugin_message(name));
  return library;
}

std::vector<std::string> PluginRegistry::names() const {
  std::vector<std::string> out;
  for (const auto& entry : by_name_) out.push_back(entry.first);
  return out;
}

std::string PluginRegistry::unknown_plugin_message(const std::string& name) const {
  for (const PluginRefusal& refusal : refusals_)
    if (refusal.guessed_name == name ||
        std::find(refusal.folder_contents.begin(), refusal.folder_contents.end(), name) != refusal.folder_contents.end())
      return "plugin '" + name + "' was found but refused: " + refusal.reason;
  std::string message = "unknown plugin '" + name + "'";
  const std::vector<std::string> close = close_names(name, names());
  if (!close.empty()) {
    message += "; close names: " + join_names(close);
  } else {
    const std::size_t dot = name.find('.');
    std::vector<std::string> same_kind;
    if (dot != std::string::npos)
      for (const std::string& n : names())
        if (n.compare(0, dot + 1, name, 0, dot + 1) == 0) same_kind.push_back(n);
    if (!same_kind.empty())
      message += "; plugins of kind '" + name.substr(0, dot) + "': " + join_names(same_kind);
    else
      message += "; " + std::to_string(by_name_.size()) + " plugins are known (run 'estgraph plugins')";
  }
  std::string folders;
  for (const fs::path& p : search_path_) folders += (folders.empty() ? "" : ", ") + p.string();
  message += "; searched: " + (folders.empty() ? std::string("(no folders)") : folders);
  if (!refusals_.empty())
    message += "; " + std::to_string(refusals_.size()) + " librar" + (refusals_.size() == 1 ? "y was" : "ies were") +
               " refused (see 'estgraph plugins')";
  return message;
}

}  // namespace estgraph::framework
