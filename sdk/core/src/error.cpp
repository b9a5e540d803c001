#include "estgraph/error.hpp"

namespace estgraph {

Error::Error(const std::string& message) : std::runtime_error(message) {}
Error::~Error() = default;
ConfigError::ConfigError(const std::string& message) : Error(message) {}
ConfigError::~ConfigError() = default;
DataError::DataError(const std::string& message) : Error(message) {}
DataError::~DataError() = default;
NumericalError::NumericalError(const std::string& message) : Error(message) {}
NumericalError::~NumericalError() = default;
CapabilityError::CapabilityError(const std::string& message) : Error(message) {}
CapabilityError::~CapabilityError() = default;
PluginError::PluginError(const std::string& message) : Error(message) {}
PluginError::~PluginError() = default;


std::string node_label(const std::string& plugin, const std::string& node) {
  return node.empty() ? plugin : plugin + " (node '" + node + "')";
}

}  // namespace estgraph
