#pragma once
/// \file graph_validation.hpp
/// Checks a parsed graph against the plugins' manifests before anything runs, and resolves it
/// into what the runner executes. Every problem is collected (never only the first), each with
/// the file:line:column of the value at fault and what was expected:
///   - unknown plugin (close names listed) or a plugin that was refused (ABI, Eigen settings);
///   - parameters: missing required, unknown (with "did you mean"), wrong type (incl. matrix
///     shape and non-finite numbers), a choice not in the list, a number outside [min, max];
///     Path parameters are resolved against the graph file's folder; an input file
///     (ParameterType::InputFile) must exist, be a regular file and be readable
///     (input_file_check.hpp);
///   - a plugin name provided by two libraries, unless the graph's plugin_paths name the one
///     found first (the file or its folder); a refused library that may have provided a name
///     the graph uses is a warning, so is ESTGRAPH_ALLOW_INSECURE_PLUGINS=1 having let loose
///     libraries load (PluginRegistry::insecure_warning);
///   - edges between the wrong kinds, dangling edges (unknown node), duplicate edges, cycles,
///     a node lacking its required input;
///   - sweep parameter and values; `--set node.param=value` overrides (validated the same way,
///     their location is the `--set` argument).
/// Finally every node is instantiated once, so that a plugin's own parameter checks (e.g.
/// "A must be square") and a kind mismatch are reported at validation time too, and its
/// Plugin::check_inputs() reads the headers of its input files.

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "estgraph/framework/diagnostics.hpp"
#include "estgraph/framework/graph.hpp"
#include "estgraph/framework/plugin_registry.hpp"
#include "estgraph/parameters.hpp"

namespace estgraph::framework {

/// One `--set node.param=value` argument; `value` is parsed as YAML.
struct ParameterOverride {
  std::string node, parameter;
  Value value;
  std::string argument;  ///< as given, e.g. "kf.alpha=0.5"
};

/// Parses `--set` arguments; malformed ones go to `diagnostics` (location: the argument).
std::vector<ParameterOverride> parse_overrides(const std::vector<std::string>& arguments, Diagnostics& diagnostics);

/// Whether the graph allows an edge from a node of kind `from` to one of kind `to`:
/// model -> source (generative model for a simulation source), source -> model (bind),
/// model -> filter, filter -> smoother, filter -> learner, smoother -> learner, and
/// source/model/filter/smoother/learner -> sink.
bool edge_allowed(PluginKind from, PluginKind to);

struct ResolvedNode {
  std::string name;
  PluginKind kind = PluginKind::Source;
  PluginLibraryPtr library;
  Parameters parameters;  ///< every schema parameter, given or defaulted, validated
  SourceLocation location;
  std::vector<int> inputs;   ///< node indices, in edge order
  std::vector<int> outputs;  ///< node indices, in edge order
};

struct ResolvedSweep {
  int node = -1;
  std::string parameter;
  std::vector<Parameters> parameters;  ///< the node's full parameters at each sweep point
  std::vector<Value> values;           ///< validated value at each point
  std::vector<std::string> labels;     ///< "kf.q=0.5"
};

struct ValidatedGraph {
  Graph graph;
  std::vector<ResolvedNode> nodes;  ///< in file order (same indices as graph.nodes)
  std::vector<int> order;           ///< a topological order (file order among independent nodes)
  ExperimentMode mode = ExperimentMode::Single;
  int runs = 1;
  std::uint64_t seed = 0;
  int threads = 0;
  std::optional<ResolvedSweep> sweep;
  std::vector<ParameterOverride> overrides;

  int index_of(const std::string& name) const;  ///< -1 when absent
  int sweep_points() const { return sweep ? static_cast<int>(sweep->values.size()) : 1; }
  /// A node's parameters at a sweep point (point is ignored without a sweep).
  const Parameters& parameters_at(int node, int point) const;
};

struct ValidationOptions {
  /// Create every node once to run the plugins' own parameter checks.
  bool instantiate = true;
};

/// Validates `graph`; returns the resolved graph when no error was found.
std::optional<ValidatedGraph> validate_graph(Graph graph, const PluginRegistry& registry,
                                             const std::vector<ParameterOverride>& overrides,
                                             Diagnostics& diagnostics, const ValidationOptions& options = {});

/// Checks one value against one parameter spec; returns it normalized (paths made absolute
/// against `base_directory`, integers given as 3.0 made integers) or nullopt after recording
/// a diagnostic. `context` starts the message, e.g. "node 'kf' (filter.ukf)".
std::optional<Value> validate_parameter_value(const std::string& context, const ParameterSpec& spec,
                                              const Value& value, const std::filesystem::path& base_directory,
                                              Diagnostics& diagnostics);

/// Checks a node's `params` map against a schema: unknown, missing and mistyped parameters;
/// fills in defaults (located at `node_location`). nullopt when an error was recorded.
std::optional<std::map<std::string, Value>> validate_parameters(const std::string& context,
                                                                const SourceLocation& node_location,
                                                                const ParameterSchema& schema, const Value& given,
                                                                const std::filesystem::path& base_directory,
                                                                Diagnostics& diagnostics);

/// "matrix", "real in [0, 1]", "choice of merwe, julier" — for messages and `describe`.
std::string describe_parameter_type(const ParameterSpec& spec);

/// Splits a leading "file:line:column: " off an exception message (plugins' ConfigErrors
/// from Parameters::fail carry one); returns false when there is none.
bool split_leading_location(const std::string& message, SourceLocation& where, std::string& rest);

}  // namespace estgraph::framework
