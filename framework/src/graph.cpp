#include "estgraph/framework/graph.hpp"

#include <limits>

#include "estgraph/framework/close_names.hpp"
#include "estgraph/framework/yaml_value.hpp"
#include "estgraph/input_file.hpp"
#include "estgraph/printable_text.hpp"

namespace estgraph::framework {

namespace fs = std::filesystem;

const char* experiment_mode_name(ExperimentMode mode) {
  return mode == ExperimentMode::Single ? "single" : "monte_carlo";
}

const GraphNode* Graph::find_node(const std::string& node_name) const {
  for (const GraphNode& n : nodes)
    if (n.name == node_name) return &n;
  return nullptr;
}

int Graph::node_index(const std::string& node_name) const {
  for (std::size_t i = 0; i < nodes.size(); ++i)
    if (nodes[i].name == node_name) return static_cast<int>(i);
  return -1;
}

std::vector<std::pair<std::string, SourceLocation>> split_edge_chain(const std::string& text,
                                                                     const SourceLocation& where, bool quoted) {
  std::vector<std::pair<std::string, SourceLocation>> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t arrow = text.find("->", start);
    const std::size_t end = arrow == std::string::npos ? text.size() : arrow;
    std::size_t b = start, e = end;
    while (b < e && std::isspace(static_cast<unsigned char>(text[b]))) ++b;
    while (e > b && std::isspace(static_cast<unsigned char>(text[e - 1]))) --e;
    SourceLocation at = where;
    // Columns are exact for single-line strings (the usual case).
    if (at.column > 0 && text.find('\n') == std::string::npos)
      at.column += static_cast<int>(b) + (quoted ? 1 : 0);
    out.emplace_back(text.substr(b, e - b), at);
    if (arrow == std::string::npos) break;
    start = arrow + 2;
  }
  return out;
}

namespace {

bool is_letter(char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z'); }
bool is_digit(char c) { return c >= '0' && c <= '9'; }

// Hand-written, not std::regex: the latter recurses per character and overflows the stack on a
// name of a few tens of thousands of characters.
bool is_identifier(const std::string& name) {
  if (name.empty() || !(is_letter(name[0]) || name[0] == '_')) return false;
  for (char c : name)
    if (!(is_letter(c) || is_digit(c) || c == '_')) return false;
  return true;
}

// A graph name names the results folder: letters, digits and _ . + - only ("." and ".." alone
// are not names).
bool is_graph_name(const std::string& name) {
  if (name.empty() || name == "." || name == "..") return false;
  for (char c : name)
    if (!(is_letter(c) || is_digit(c) || c == '_' || c == '.' || c == '+' || c == '-')) return false;
  return true;
}

/// Reports keys of `map` that are not in `allowed`.
void check_keys(const Value& map, const std::vector<std::string>& allowed, const std::string& context,
                Diagnostics& diagnostics) {
  if (map.kind() != Value::Kind::Map) return;
  for (const auto& [key, value] : map.as_map()) {
    bool known = false;
    for (const std::string& a : allowed) known = known || a == key;
    if (!known)
      diagnostics.error(value.location(), "unknown key '" + key + "' in " + context + did_you_mean(key, allowed) +
                                              "; expected one of: " + join_names(allowed));
  }
}

bool expect_kind(const Value& v, Value::Kind kind, const std::string& what, Diagnostics& diagnostics) {
  if (v.kind() == kind) return true;
  diagnostics.error(v.location(), what + ": expected " + Value::kind_name(kind) + ", got " + Value::kind_name(v.kind()) +
                                      (v.kind() == Value::Kind::String ? " '" + printable_text(v.as_string()) + "'" : ""));
  return false;
}

std::optional<std::int64_t> read_integer(const Value& v, const std::string& what, std::int64_t minimum,
                                         Diagnostics& diagnostics) {
  if (v.kind() != Value::Kind::Integer) {
    diagnostics.error(v.location(), what + ": expected an integer >= " + std::to_string(minimum) + ", got " +
                                        Value::kind_name(v.kind()) + (v.is_null() ? "" : " " + printable_text(v.to_string())));
    return std::nullopt;
  }
  if (v.as_integer() < minimum) {
    diagnostics.error(v.location(), what + ": expected an integer >= " + std::to_string(minimum) + ", got " +
                                        std::to_string(v.as_integer()));
    return std::nullopt;
  }
  return v.as_integer();
}

/// Offsets of the first character of each line (line 1 at index 0).
std::vector<std::size_t> line_starts(const std::string& text) {
  std::vector<std::size_t> starts{0};
  for (std::size_t i = 0; i < text.size(); ++i)
    if (text[i] == '\n') starts.push_back(i + 1);
  return starts;
}

bool is_quoted_at(const std::string& text, const std::vector<std::size_t>& starts, const SourceLocation& where) {
  if (where.line <= 0 || where.column <= 0 || static_cast<std::size_t>(where.line) > starts.size()) return false;
  const std::size_t pos = starts[static_cast<std::size_t>(where.line - 1)] + static_cast<std::size_t>(where.column - 1);
  return pos < text.size() && (text[pos] == '"' || text[pos] == '\'');
}

void read_nodes(const Value& nodes, Graph& graph, Diagnostics& diagnostics) {
  if (!expect_kind(nodes, Value::Kind::Map, "'nodes'", diagnostics)) return;
  for (const auto& [name, node] : nodes.as_map()) {
    GraphNode n;
    n.name = name;
    n.location = node.location();
    if (!is_identifier(name))
      diagnostics.error(node.location(), "node name '" + printable_text(name) +
                                             "' is not valid: expected letters, digits and '_', not starting with a digit");
    if (node.kind() == Value::Kind::String) {  // shorthand `kf: filter.kalman`
      n.plugin = node.as_string();
      n.plugin_location = node.location();
      n.parameters = Value::null(node.location());
    } else if (node.kind() == Value::Kind::Map) {
      check_keys(node, {"plugin", "params"}, "node '" + name + "'", diagnostics);
      const Value* plugin = node.find("plugin");
      if (plugin == nullptr) {
        diagnostics.error(node.location(), "node '" + name + "': missing key 'plugin' (expected a plugin name, e.g. 'filter.ukf')");
      } else if (plugin->kind() != Value::Kind::String) {
        diagnostics.error(plugin->location(), "node '" + name + "', plugin: expected a plugin name (a string), got " +
                                                  Value::kind_name(plugin->kind()));
      } else {
        n.plugin = plugin->as_string();
        n.plugin_location = plugin->location();
      }
      const Value* params = node.find("params");
      if (params == nullptr) {
        n.parameters = Value::null(node.location());
      } else if (params->is_null()) {
        n.parameters = *params;
      } else if (expect_kind(*params, Value::Kind::Map, "node '" + name + "', params", diagnostics)) {
        n.parameters = *params;
      }
    } else {
      diagnostics.error(node.location(), "node '" + name + "': expected a map { plugin: <name>, params: {...} }, got " +
                                             Value::kind_name(node.kind()));
    }
    graph.nodes.push_back(std::move(n));
  }
}

void read_edges(const Value& edges, Graph& graph, Diagnostics& diagnostics) {
  std::vector<Value> chains;
  if (edges.kind() == Value::Kind::String) {
    chains.push_back(edges);
  } else if (expect_kind(edges, Value::Kind::List, "'edges' (a list of \"a -> b\" strings)", diagnostics)) {
    chains = edges.as_list();
  }
  const std::vector<std::size_t> starts = chains.empty() ? std::vector<std::size_t>{} : line_starts(graph.text);
  for (const Value& chain : chains) {
    if (chain.kind() != Value::Kind::String) {
      diagnostics.error(chain.location(), "edge: expected a string \"a -> b\" (chains \"a -> b -> c\" allowed), got " +
                                              std::string(Value::kind_name(chain.kind())));
      continue;
    }
    const auto names = split_edge_chain(chain.as_string(), chain.location(), is_quoted_at(graph.text, starts, chain.location()));
    if (names.size() < 2) {
      diagnostics.error(chain.location(), "edge '" + printable_text(chain.as_string()) + "': expected \"a -> b\" (at least two node names joined by '->')");
      continue;
    }
    bool ok = true;
    for (const auto& [name, where] : names)
      if (name.empty()) {
        diagnostics.error(where, "edge '" + printable_text(chain.as_string()) + "': empty node name (expected \"a -> b\")");
        ok = false;
      }
    if (!ok) continue;
    for (std::size_t i = 0; i + 1 < names.size(); ++i)
      graph.edges.push_back({names[i].first, names[i + 1].first, names[i].second, names[i + 1].second});
  }
}

void read_experiment(const Value& experiment, Graph& graph, Diagnostics& diagnostics) {
  ExperimentSpec& spec = graph.experiment;
  spec.location = experiment.location();
  if (!expect_kind(experiment, Value::Kind::Map, "'experiment'", diagnostics)) return;
  check_keys(experiment, {"mode", "runs", "seed", "threads", "sweep"}, "'experiment'", diagnostics);
  const Value* runs = experiment.find("runs");
  if (runs != nullptr) {
    spec.runs_location = runs->location();
    if (auto r = read_integer(*runs, "experiment.runs", 1, diagnostics)) {
      if (*r > std::numeric_limits<int>::max())
        diagnostics.error(runs->location(), "experiment.runs: " + std::to_string(*r) + " is too large");
      else
        spec.runs = static_cast<int>(*r);
    }
  }
  const Value* mode = experiment.find("mode");
  if (mode != nullptr) {
    spec.mode_location = mode->location();
    const std::vector<std::string> modes = {"single", "monte_carlo"};
    if (mode->kind() != Value::Kind::String || (mode->as_string() != "single" && mode->as_string() != "monte_carlo")) {
      const std::string given = printable_text(mode->kind() == Value::Kind::String ? mode->as_string() : mode->to_string());
      diagnostics.error(mode->location(), "experiment.mode: expected one of single, monte_carlo, got '" + given + "'" +
                                              did_you_mean(given, modes));
    } else {
      spec.mode = mode->as_string() == "single" ? ExperimentMode::Single : ExperimentMode::MonteCarlo;
      if (spec.mode == ExperimentMode::Single && spec.runs != 1)
        diagnostics.error(runs->location(), "experiment.runs: mode 'single' runs exactly once, got runs: " +
                                                std::to_string(spec.runs) + " (use mode: monte_carlo)");
    }
  } else {
    spec.mode = spec.runs > 1 ? ExperimentMode::MonteCarlo : ExperimentMode::Single;
  }
  if (const Value* seed = experiment.find("seed"))
    if (auto s = read_integer(*seed, "experiment.seed", 0, diagnostics)) spec.seed = static_cast<std::uint64_t>(*s);
  if (const Value* threads = experiment.find("threads"))
    if (auto t = read_integer(*threads, "experiment.threads (0 = all cores)", 0, diagnostics))
      spec.threads = static_cast<int>(std::min<std::int64_t>(*t, 4096));
  if (const Value* sweep = experiment.find("sweep")) {
    if (!expect_kind(*sweep, Value::Kind::Map, "experiment.sweep ({ parameter: node.param, values: [...] })", diagnostics))
      return;
    check_keys(*sweep, {"parameter", "values"}, "experiment.sweep", diagnostics);
    SweepSpec s;
    s.location = sweep->location();
    const Value* parameter = sweep->find("parameter");
    const Value* values = sweep->find("values");
    bool ok = true;
    if (parameter == nullptr) {
      diagnostics.error(sweep->location(), "experiment.sweep: missing key 'parameter' (expected \"node.param\")");
      ok = false;
    } else {
      s.location = parameter->location();
      const std::string text = parameter->kind() == Value::Kind::String ? parameter->as_string() : std::string();
      const std::size_t dot = text.find('.');
      if (dot == std::string::npos || dot == 0 || dot + 1 == text.size()) {
        diagnostics.error(parameter->location(), "experiment.sweep.parameter: expected \"node.param\", got " +
                                                     printable_text(parameter->to_string()));
        ok = false;
      } else {
        s.node = text.substr(0, dot);
        s.parameter = text.substr(dot + 1);
      }
    }
    if (values == nullptr) {
      diagnostics.error(sweep->location(), "experiment.sweep: missing key 'values' (expected a non-empty list)");
      ok = false;
    } else if (values->kind() != Value::Kind::List || values->as_list().empty()) {
      diagnostics.error(values->location(), "experiment.sweep.values: expected a non-empty list of values, got " +
                                                (values->kind() == Value::Kind::List ? std::string("an empty list")
                                                                                      : std::string(Value::kind_name(values->kind()))));
      ok = false;
    } else {
      s.values = values->as_list();
      s.values_location = values->location();
    }
    if (ok) spec.sweep = std::move(s);
  }
}

}  // namespace

Graph read_graph_text(const std::string& text, const std::string& file, const fs::path& directory,
                      Diagnostics& diagnostics) {
  Graph graph;
  graph.file = file;
  graph.directory = directory;
  graph.text = text;
  try {
    graph.root = parse_yaml(text, file);
  } catch (const YamlSyntaxError& e) {
    diagnostics.error(e.location(), e.message());
    return graph;
  }
  const Value& root = graph.root;
  SourceLocation top{file, 1, 1};
  if (root.kind() != Value::Kind::Map) {
    diagnostics.error(root.location().line > 0 ? root.location() : top,
                      "a graph file must be a map with keys estgraph, name, nodes, edges, experiment, outputs; got " +
                          std::string(Value::kind_name(root.kind())));
    return graph;
  }
  check_keys(root, {"estgraph", "name", "description", "plugin_paths", "nodes", "edges", "experiment", "outputs"},
             "the graph", diagnostics);

  const Value* version = root.find("estgraph");
  if (version == nullptr) {
    diagnostics.error(top, "missing key 'estgraph' (the graph format version; expected 'estgraph: 1')");
  } else if (version->kind() != Value::Kind::Integer || version->as_integer() != kGraphFormatVersion) {
    diagnostics.error(version->location(), "estgraph: graph format version " + printable_text(version->to_string()) +
                                               " is not supported; this host reads version " +
                                               std::to_string(kGraphFormatVersion));
  } else {
    graph.format_version = kGraphFormatVersion;
  }

  graph.name = fs::path(file).stem().string();
  if (const Value* name = root.find("name"))
    if (expect_kind(*name, Value::Kind::String, "name", diagnostics)) {
      graph.name = name->as_string();
      // It names the results folder: a folder name has at most 255 bytes, with room to spare
      // for the temporary sibling a campaign is written to.
      constexpr std::size_t kMaxGraphNameLength = 128;
      if (graph.name == "." || graph.name == "..")
        diagnostics.error(name->location(), "name '" + graph.name +
                                                "' cannot name a results folder (results/<name>): it is a folder's own "
                                                "or its parent's name; choose a name of letters, digits and _ . + -");
      else if (!is_graph_name(graph.name))
        diagnostics.error(name->location(), "name '" + printable_text(graph.name) +
                                                "': expected letters, digits and _ . + - (it names the results folder)");
      else if (graph.name.size() > kMaxGraphNameLength)
        diagnostics.error(name->location(), "name '" + printable_text(graph.name, 40) + "': " +
                                                std::to_string(graph.name.size()) + " characters, at most " +
                                                std::to_string(kMaxGraphNameLength) + " (it names the results folder)");
    }
  if (const Value* description = root.find("description"))
    if (expect_kind(*description, Value::Kind::String, "description", diagnostics)) graph.description = description->as_string();

  if (const Value* paths = root.find("plugin_paths")) {
    std::vector<Value> items;
    if (paths->kind() == Value::Kind::String) items.push_back(*paths);
    else if (expect_kind(*paths, Value::Kind::List, "plugin_paths (a list of folders or plugin library files)", diagnostics)) items = paths->as_list();
    for (const Value& item : items) {
      if (!expect_kind(item, Value::Kind::String, "plugin_paths entry (a folder or a plugin library file)", diagnostics)) continue;
      fs::path p = item.as_string();
      if (p.is_relative()) p = directory / p;
      graph.plugin_paths.push_back(p.lexically_normal());
      graph.plugin_path_locations.push_back(item.location());
    }
  }

  const Value* nodes = root.find("nodes");
  if (nodes == nullptr) diagnostics.error(top, "missing key 'nodes' (expected a map of node name -> { plugin, params })");
  else read_nodes(*nodes, graph, diagnostics);

  const Value* edges = root.find("edges");
  if (edges != nullptr && !edges->is_null()) read_edges(*edges, graph, diagnostics);

  if (const Value* experiment = root.find("experiment")) read_experiment(*experiment, graph, diagnostics);

  graph.output_directory = "results/" + graph.name;
  if (const Value* outputs = root.find("outputs")) {
    if (expect_kind(*outputs, Value::Kind::Map, "'outputs'", diagnostics)) {
      check_keys(*outputs, {"directory"}, "'outputs'", diagnostics);
      if (const Value* directory_value = outputs->find("directory"))
        if (expect_kind(*directory_value, Value::Kind::String, "outputs.directory", diagnostics)) {
          graph.output_directory = directory_value->as_string();
          graph.output_location = directory_value->location();
        }
    }
  }
  return graph;
}

Graph read_graph_file(const fs::path& file, Diagnostics& diagnostics) {
  std::string text;
  try {
    text = read_regular_input_file(file, "the graph file", kMaxConfigFileBytes);
  } catch (const DataError& e) {
    // "<path>: cannot open the graph file: <problem>"; the location carries the path.
    std::string problem = e.what();
    const std::string prefix = file.string() + ": cannot open the graph file: ";
    if (problem.compare(0, prefix.size(), prefix) == 0) problem.erase(0, prefix.size());
    diagnostics.error(SourceLocation{file.string(), 0, 0}, "cannot open the graph file for reading: " + problem);
    Graph graph;
    graph.file = file.string();
    return graph;
  }
  std::error_code ec;
  fs::path absolute = fs::absolute(file, ec);
  return read_graph_text(text, file.string(), (ec ? file : absolute).parent_path().lexically_normal(),
                         diagnostics);
}

}  // namespace estgraph::framework
