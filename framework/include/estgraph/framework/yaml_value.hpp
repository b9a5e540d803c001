#pragma once
/// \file yaml_value.hpp
/// Reads YAML into estgraph::Value trees that remember the 1-based file:line:column of every
/// value. Plain scalars are typed by the YAML 1.2 core schema: integers -> Integer, floats
/// (incl. .nan, .inf, -.inf) -> Real, true/false -> Boolean, ~/null/empty -> Null; everything
/// else, and every quoted scalar, is a String ("yes" stays a string: no YAML 1.1 booleans).
///
/// Stated limits (docs/limits.md), each refused with a YamlSyntaxError naming file:line:column
/// and the key: the text (kMaxConfigFileBytes), the number of values once aliases are expanded,
/// the nesting depth, the length of a scalar and of a number; an alias inside its own anchor.

#include <cstddef>
#include <filesystem>
#include <string>

#include "estgraph/error.hpp"
#include "estgraph/value.hpp"

namespace estgraph::framework {

/// Values (scalars, lists, maps) in one document, counting every copy an alias makes.
inline constexpr std::size_t kMaxYamlValues = 1'000'000;
/// Lists and maps nested in each other.
inline constexpr std::size_t kMaxYamlDepth = 64;
/// Bytes of one scalar or key.
inline constexpr std::size_t kMaxYamlScalarBytes = 64 * 1024;
/// Characters of a plain scalar that has the syntax of a number.
inline constexpr std::size_t kMaxYamlNumberLength = 128;

/// Malformed YAML: what() is "file:line:column: YAML syntax error: ...".
class YamlSyntaxError : public ConfigError {
 public:
  YamlSyntaxError(SourceLocation where, const std::string& message);
  ~YamlSyntaxError() override;
  const SourceLocation& location() const { return location_; }
  const std::string& message() const { return message_; }  ///< without the location

 private:
  SourceLocation location_;
  std::string message_;
};

/// Parses `text`; `file` names the source in locations. Throws YamlSyntaxError with
/// "file:line:column: YAML syntax error: ..." on malformed input, duplicate keys,
/// non-scalar map keys or a limit above exceeded.
Value parse_yaml(const std::string& text, const std::string& file);

/// Reads and parses a file. Throws ConfigError if it cannot be read or is not a regular file
/// of at most kMaxConfigFileBytes.
Value read_yaml_file(const std::filesystem::path& path, std::string* text = nullptr);

/// Types a plain scalar by the core schema (exposed for tests and --set values). A number too
/// long or out of range throws YamlSyntaxError("...: YAML error: number too long ...").
Value typed_scalar(const std::string& scalar, SourceLocation where);

}  // namespace estgraph::framework
