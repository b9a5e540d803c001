#include "estgraph/framework/yaml_difference.hpp"

#include <yaml-cpp/yaml.h>

#include <map>

#include "estgraph/error.hpp"

namespace estgraph::framework {

namespace {

/// Longest value shown; the rest is "...".
constexpr std::size_t kShownValueLength = 100;

std::string shortened(std::string text) {
  if (text.size() > kShownValueLength) text = text.substr(0, kShownValueLength - 3) + "...";
  return text;
}

// yaml-cpp keeps scalars as written, so 64-bit seeds above INT64_MAX compare exactly.
bool all_scalars(const YAML::Node& list) {
  for (const YAML::Node& item : list)
    if (!item.IsScalar() && !item.IsNull()) return false;
  return true;
}

void flatten(const YAML::Node& node, const std::string& path, std::map<std::string, std::string>& out) {
  if (node.IsMap()) {
    if (node.size() == 0) out[path] = "{}";
    for (const auto& entry : node) {
      const std::string key = entry.first.Scalar();
      flatten(entry.second, path.empty() ? key : path + "." + key, out);
    }
  } else if (node.IsSequence() && !all_scalars(node)) {
    for (std::size_t i = 0; i < node.size(); ++i) flatten(node[i], path + "[" + std::to_string(i) + "]", out);
  } else if (node.IsSequence()) {
    std::string text = "[";
    for (std::size_t i = 0; i < node.size(); ++i) text += (i ? ", " : "") + node[i].Scalar();
    out[path] = shortened(text + "]");
  } else {
    out[path] = node.IsNull() ? std::string("null") : shortened(node.Scalar());
  }
}

std::map<std::string, std::string> flattened(const std::string& text, const std::string& name) {
  std::map<std::string, std::string> out;
  try {
    flatten(YAML::Load(text), "", out);
  } catch (const YAML::Exception& e) {
    throw ConfigError(name + ": not readable as YAML: " + e.what());
  }
  return out;
}

}  // namespace

std::vector<std::string> yaml_differences(const std::string& before, const std::string& before_name,
                                          const std::string& after, const std::string& after_name,
                                          std::size_t max_keys) {
  const std::map<std::string, std::string> a = flattened(before, before_name), b = flattened(after, after_name);
  std::vector<std::string> lines;
  std::size_t changed = 0;
  auto add = [&](const std::string& key, const std::string* old_value, const std::string* new_value) {
    if (++changed > max_keys) return;
    if (old_value != nullptr) lines.push_back("-" + key + ": " + *old_value);
    if (new_value != nullptr) lines.push_back("+" + key + ": " + *new_value);
  };
  auto i = a.begin();
  auto j = b.begin();
  while (i != a.end() || j != b.end()) {
    if (j == b.end() || (i != a.end() && i->first < j->first)) {
      add(i->first, &i->second, nullptr);
      ++i;
    } else if (i == a.end() || j->first < i->first) {
      add(j->first, nullptr, &j->second);
      ++j;
    } else {
      if (i->second != j->second) add(i->first, &i->second, &j->second);
      ++i;
      ++j;
    }
  }
  if (changed > max_keys) lines.push_back("... and " + std::to_string(changed - max_keys) + " more changed keys");
  return lines;
}

}  // namespace estgraph::framework
