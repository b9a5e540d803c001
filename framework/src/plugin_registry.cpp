#include "estgraph/framework/plugin_registry.hpp"

#include <boost/dll/runtime_symbol_info.hpp>
#include <algorithm>
#include <cstdlib>
#include <set>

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

/// Whether a file name's guess looks like a plugin name ("filter.ukf", not "libfoo").
bool is_kind_prefixed(const std::string& guessed_name) {
  for (const PluginKind kind : {PluginKind::Source, PluginKind::Model, PluginKind::Filter, PluginKind::Smoother,
                                PluginKind::Learner, PluginKind::Sink}) {
    const std::string prefix = std::string(plugin_kind_name(kind)) + ".";
    if (guessed_name.size() > prefix.size() && guessed_name.compare(0, prefix.size(), prefix) == 0) return true;
  }
  return false;
}
}  // namespace

void PluginRegistry::scan(const fs::path& directory) {
  std::lock_guard<std::mutex> lock(mutex_);
  search_path_.push_back(directory);
  std::error_code ec;
  if (fs::is_regular_file(directory, ec)) {
    scan_file(directory);
    return;
  }
  if (!fs::is_directory(directory, ec)) return;
  // File names, sorted as strings: within one folder that is fs::path's order, without its
  // component-wise comparison (a quarter of the listing's instructions, 589 000 -> 443 000).
  std::vector<std::string> files;
  for (const fs::directory_entry& entry : fs::directory_iterator(directory, ec)) {
    const fs::path& p = entry.path();
    if (has_library_extension(p)) files.push_back(p.filename().native());
  }
  std::sort(files.begin(), files.end());
  // Who may write the folder decides whether any of its files is read at all.
  const fs::path canonical = canonical_or_self(directory);
  const std::string problem = plugin_path_problem(canonical, "plugin folder");
  if (!problem.empty()) {
    if (!insecure_plugins_allowed()) {
      PluginRefusal refusal{canonical, "", problem, "", {}};
      for (const std::string& file : files) refusal.folder_contents.push_back(PluginLibrary::guess_name(file));
      refusals_.push_back(std::move(refusal));
      return;
    }
    insecure_folders_.push_back(problem.substr(0, problem.find(" — ")));
  }
  for (const std::string& file : files) {
    const fs::path path = canonical / file;
    if (!candidate_paths_.insert(path.native()).second) continue;  // the same folder twice
    candidates_.push_back({path, PluginLibrary::guess_name(path), false, nullptr});
    resolved_.erase(candidates_.back().name);  // a name asked for before may have a new provider
    all_opened_ = false;
  }
}

void PluginRegistry::scan_file(const fs::path& file) {
  // One library named explicitly (e.g. a graph's plugin_paths entry): opened now, so that it
  // provides whatever its manifest says, whatever its file is called.
  const fs::path canonical = canonical_or_self(file);
  if (!candidate_paths_.insert(canonical.native()).second) return;
  const std::string guessed = PluginLibrary::guess_name(canonical);
  if (!PluginLibrary::is_plugin_file(file)) {
    refusals_.push_back({canonical, guessed,
                         "plugin path " + file.string() +
                             " is a file but not an estgraph plugin library (it exports no estgraph_plugin_handshake)",
                         "", {}});
    return;
  }
  opened_files_.push_back(canonical);
  try {
    std::shared_ptr<PluginLibrary> library = PluginLibrary::load(canonical);
    candidates_.push_back({canonical, library->name(), false, library});
    resolved_.erase(library->name());
    all_opened_ = false;
  } catch (const PluginError& e) {
    refusals_.push_back({canonical, guessed, e.what(), "", {}});
  }
}

void PluginRegistry::resolve(const std::string& name) const {
  if (!resolved_.insert(name).second) return;
  for (Candidate& candidate : candidates_)
    if (!candidate.tried && candidate.name == name) try_candidate(candidate);
}

void PluginRegistry::open_all() const {
  if (all_opened_) return;
  for (Candidate& candidate : candidates_)
    if (!candidate.tried) try_candidate(candidate);
  all_opened_ = true;
}

void PluginRegistry::try_candidate(Candidate& candidate) const {
  candidate.tried = true;
  if (candidate.preloaded) {
    accept(candidate.preloaded);
    return;
  }
  const fs::path& path = candidate.path;
  if (!PluginLibrary::is_plugin_file(path)) {
    // A shared library next to the plugins (a dependency) is skipped; one whose file name
    // claims a plugin is reported, since a graph may be asking for that name.
    if (is_kind_prefixed(candidate.name))
      refusals_.push_back({path, candidate.name,
                           "plugin " + path.string() + " (" + candidate.name +
                               "): not an estgraph plugin library (it exports no estgraph_plugin_handshake)",
                           "", {}});
    return;
  }
  opened_files_.push_back(path);
  std::shared_ptr<PluginLibrary> library;
  try {
    library = PluginLibrary::load(path);
  } catch (const PluginError& e) {
    refusals_.push_back({path, candidate.name, e.what(), "", {}});
    return;
  }
  if (library->name() != candidate.name) {
    refusals_.push_back({path, candidate.name,
                         "plugin " + path.string() + " (" + candidate.name + "): its manifest names plugin '" +
                             library->name() + "', not the '" + candidate.name +
                             "' its file name says — rename the file to " +
                             PluginLibrary::file_name_for(library->name(), path) +
                             " (estgraph finds a plugin's library by its file name and opens only those a graph uses)",
                         library->name(), {}});
    return;
  }
  accept(library);
}

void PluginRegistry::accept(const std::shared_ptr<PluginLibrary>& library) const {
  std::vector<PluginLibraryPtr>& all = providers_[library->name()];
  if (std::find(all.begin(), all.end(), library) != all.end()) return;  // the same file twice
  all.push_back(library);
  auto [it, inserted] = by_name_.emplace(library->name(), library);
  if (!inserted)
    shadowed_.push_back(library->name() + " in " + library->path().string() + " is shadowed by " +
                        it->second->path().string() + " (a graph using it must name one of them in its plugin_paths)");
}

std::vector<PluginLibraryPtr> PluginRegistry::providers(const std::string& name) const {
  std::lock_guard<std::mutex> lock(mutex_);
  resolve(name);
  auto it = providers_.find(name);
  return it == providers_.end() ? std::vector<PluginLibraryPtr>{} : it->second;
}

std::string PluginRegistry::insecure_warning() const {
  std::lock_guard<std::mutex> lock(mutex_);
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
  std::lock_guard<std::mutex> lock(mutex_);
  resolve(name);
  auto it = by_name_.find(name);
  return it == by_name_.end() ? nullptr : it->second;
}

PluginLibraryPtr PluginRegistry::require(const std::string& name) const {
  PluginLibraryPtr library = find(name);
  if (!library) throw PluginError(unknown_plugin_message(name));
  return library;
}

std::vector<std::string> PluginRegistry::names() const {
  std::lock_guard<std::mutex> lock(mutex_);
  open_all();
  std::vector<std::string> out;
  for (const auto& entry : by_name_) out.push_back(entry.first);
  return out;
}

const std::map<std::string, PluginLibraryPtr>& PluginRegistry::libraries() const {
  std::lock_guard<std::mutex> lock(mutex_);
  open_all();
  return by_name_;
}

const std::vector<PluginRefusal>& PluginRegistry::refusals() const {
  std::lock_guard<std::mutex> lock(mutex_);
  open_all();
  return refusals_;
}

const std::vector<std::string>& PluginRegistry::shadowed() const {
  std::lock_guard<std::mutex> lock(mutex_);
  open_all();
  return shadowed_;
}

std::vector<std::string> PluginRegistry::guessed_names() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::set<std::string> names;
  for (const Candidate& candidate : candidates_)
    if (is_kind_prefixed(candidate.name)) names.insert(candidate.name);
  return {names.begin(), names.end()};
}

std::vector<fs::path> PluginRegistry::opened_files() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return opened_files_;
}

std::vector<PluginRefusal> PluginRegistry::refusals_for(const std::string& name) const {
  std::lock_guard<std::mutex> lock(mutex_);
  resolve(name);
  return refusals_for_unlocked(name);
}

std::vector<PluginRefusal> PluginRegistry::refusals_for_unlocked(const std::string& name) const {
  std::vector<PluginRefusal> out;
  for (const PluginRefusal& refusal : refusals_) {
    const auto& in_folder = refusal.folder_contents;
    if (refusal.guessed_name == name || refusal.manifest_name == name ||
        std::find(in_folder.begin(), in_folder.end(), name) != in_folder.end())
      out.push_back(refusal);
  }
  return out;
}

std::string PluginRegistry::unknown_plugin_message(const std::string& name) const {
  std::lock_guard<std::mutex> lock(mutex_);
  resolve(name);
  const auto guessed = std::find_if(candidates_.begin(), candidates_.end(),
                                    [&](const Candidate& c) { return c.name == name; });
  // No file name suggests it: a library may still hold it under another file name (misnamed).
  if (guessed == candidates_.end()) open_all();
  const std::vector<PluginRefusal> refused = refusals_for_unlocked(name);
  if (!refused.empty()) return "plugin '" + name + "' was found but refused: " + refused.front().reason;
  std::set<std::string> known;
  for (const auto& entry : by_name_) known.insert(entry.first);
  for (const Candidate& candidate : candidates_)
    if (is_kind_prefixed(candidate.name)) known.insert(candidate.name);
  const std::vector<std::string> known_names(known.begin(), known.end());
  std::string message = "unknown plugin '" + name + "'";
  const std::vector<std::string> close = close_names(name, known_names);
  if (!close.empty()) {
    message += "; close names: " + join_names(close);
  } else {
    const std::size_t dot = name.find('.');
    std::vector<std::string> same_kind;
    if (dot != std::string::npos)
      for (const std::string& n : known_names)
        if (n.compare(0, dot + 1, name, 0, dot + 1) == 0) same_kind.push_back(n);
    if (!same_kind.empty())
      message += "; plugins of kind '" + name.substr(0, dot) + "': " + join_names(same_kind);
    else
      message += "; " + std::to_string(known_names.size()) + " plugins are known (run 'estgraph plugins')";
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
