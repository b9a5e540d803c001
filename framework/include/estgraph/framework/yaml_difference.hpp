#pragma once
/// \file yaml_difference.hpp
/// The difference between two YAML documents as a short listing of the keys that changed, in
/// the style of a unified diff, for messages such as a refused --resume:
///
///     -nodes.kf.version: "1.0.0"
///     +nodes.kf.version: "1.1.0"
///     -experiment.runs: 200
///     +experiment.runs: 100
///
/// Both documents are flattened to "key.path: value" lines (a list of scalars is one value,
/// shortened if long; a list of maps is indexed, "key[2].name"), and the lines of the keys
/// whose values differ, or that exist in one only, are listed in key order.

#include <cstddef>
#include <string>
#include <vector>

namespace estgraph::framework {

/// The changed keys of `after` against `before` ("-" lines from before, "+" lines from after),
/// at most `max_keys` keys, then "... and N more changed keys". Empty if the documents mean
/// the same (comments and layout do not count). Throws ConfigError if either is not YAML;
/// `before_name` and `after_name` name them in that message.
std::vector<std::string> yaml_differences(const std::string& before, const std::string& before_name,
                                          const std::string& after, const std::string& after_name,
                                          std::size_t max_keys = 12);

}  // namespace estgraph::framework
