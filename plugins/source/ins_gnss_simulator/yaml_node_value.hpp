#pragma once
/// \file yaml_node_value.hpp
/// Converts a yaml-cpp node into an estgraph::Value tree with file:line:column locations, so
/// that a YAML section read by yaml-cpp (the `gnss:` section the scenario reader keeps as a
/// YAML::Node) can be handed to the navigation library's Value-based parsers
/// (navigation/gnss_scenario.hpp). Plain scalars are typed like the framework's reader (YAML 1.2
/// core schema): integers, floats (incl. .nan/.inf), true/false, null; quoted scalars stay
/// strings. Header-only; the including target links yaml-cpp.
///
/// yaml-cpp keeps an alias as a second reference to its anchor's node, so a document can contain
/// itself (an alias inside its own anchor) or expand exponentially (aliases of aliases): check
/// a document with check_yaml_document() before walking it.

#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include "estgraph/error.hpp"
#include "estgraph/value.hpp"

namespace estgraph::ins_gnss_simulator {

/// The limits the host's own YAML reader states (docs/limits.md).
inline constexpr std::size_t kMaxScenarioValues = 1'000'000;
inline constexpr std::size_t kMaxScenarioDepth = 64;

namespace detail {
inline void check_yaml_node(const YAML::Node& node, const std::string& file, std::vector<YAML::Node>& ancestors,
                            std::size_t& values) {
  const auto fail = [&](const std::string& message) {
    throw ConfigError(file + ":" + std::to_string(node.Mark().line + 1) + ":" + std::to_string(node.Mark().column + 1) +
                      ": YAML error: " + message);
  };
  if (++values > kMaxScenarioValues)
    fail("the document has more than " + std::to_string(kMaxScenarioValues) +
         " values once its aliases are expanded (an anchor used by aliases nested in each other grows "
         "exponentially)");
  if (!node.IsSequence() && !node.IsMap()) return;
  for (const YAML::Node& ancestor : ancestors)
    if (ancestor.is(node)) fail("an alias refers to its own anchor: YAML cannot describe a value that contains itself");
  if (ancestors.size() >= kMaxScenarioDepth)
    fail("nesting deeper than " + std::to_string(kMaxScenarioDepth) + " levels of lists and maps");
  ancestors.push_back(node);
  if (node.IsSequence()) {
    for (const YAML::Node& item : node) check_yaml_node(item, file, ancestors, values);
  } else {
    for (const auto& entry : node) {
      check_yaml_node(entry.first, file, ancestors, values);
      check_yaml_node(entry.second, file, ancestors, values);
    }
  }
  ancestors.pop_back();
}
}  // namespace detail

/// Throws ConfigError("<file>:<line>:<column>: YAML error: ...") when the document contains
/// itself, nests deeper than kMaxScenarioDepth or expands to more than kMaxScenarioValues values.
inline void check_yaml_document(const YAML::Node& root, const std::string& file) {
  std::vector<YAML::Node> ancestors;
  std::size_t values = 0;
  detail::check_yaml_node(root, file, ancestors, values);
}

inline Value yaml_scalar_value(const YAML::Node& node, const SourceLocation& where) {
  const std::string& text = node.Scalar();
  if (node.Tag() == "!") return Value::string(text, where);  // quoted: always a string
  if (text == "~" || text == "null" || text == "Null" || text == "NULL" || text.empty()) return Value::null(where);
  if (text == "true" || text == "True" || text == "TRUE") return Value::boolean(true, where);
  if (text == "false" || text == "False" || text == "FALSE") return Value::boolean(false, where);
  if (text == ".nan" || text == ".NaN" || text == ".NAN") return Value::real(std::numeric_limits<double>::quiet_NaN(), where);
  if (text == ".inf" || text == "+.inf" || text == ".Inf") return Value::real(std::numeric_limits<double>::infinity(), where);
  if (text == "-.inf" || text == "-.Inf") return Value::real(-std::numeric_limits<double>::infinity(), where);
  char* end = nullptr;
  errno = 0;
  const long long integer = std::strtoll(text.c_str(), &end, 10);
  if (errno == 0 && end != text.c_str() && *end == '\0') return Value::integer(integer, where);
  errno = 0;
  const double real = std::strtod(text.c_str(), &end);
  if (errno == 0 && end != text.c_str() && *end == '\0' && std::isfinite(real)) return Value::real(real, where);
  return Value::string(text, where);
}

inline Value yaml_node_value(const YAML::Node& node, const std::string& file) {
  const SourceLocation where{file, node.Mark().line + 1, node.Mark().column + 1};
  switch (node.Type()) {
    case YAML::NodeType::Scalar:
      return yaml_scalar_value(node, where);
    case YAML::NodeType::Sequence: {
      Value::List items;
      for (const YAML::Node& item : node) items.push_back(yaml_node_value(item, file));
      return Value::list(std::move(items), where);
    }
    case YAML::NodeType::Map: {
      Value::Map entries;
      for (const auto& entry : node) entries.emplace_back(entry.first.Scalar(), yaml_node_value(entry.second, file));
      return Value::map(std::move(entries), where);
    }
    default:
      return Value::null(where);
  }
}

}  // namespace estgraph::ins_gnss_simulator
