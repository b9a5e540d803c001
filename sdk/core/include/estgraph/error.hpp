#pragma once
/// \file error.hpp
/// Exception types shared by the host and all plugins.
///
/// They live in the shared SDK library (out-of-line destructors), so that a `catch` in the host
/// matches an exception thrown inside a plugin. Every message must be actionable on its own:
/// name the file:line:column, the node, the epoch or the value that is wrong and what was
/// expected. The host prints the message once; plugins never print.

#include <stdexcept>
#include <string>

namespace estgraph {

/// Base of every estgraph error.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message);
  ~Error() override;
};

/// A graph, parameter or command-line error: the user's configuration is wrong.
class ConfigError : public Error {
 public:
  explicit ConfigError(const std::string& message);
  ~ConfigError() override;
};

/// Input data is malformed, truncated, inconsistent or non-finite (names file:line or epoch).
class DataError : public Error {
 public:
  explicit DataError(const std::string& message);
  ~DataError() override;
};

/// A numerical failure: a covariance that is not positive definite, a singular system, a
/// divergence. The message names the epoch/iteration and the offending quantity.
class NumericalError : public Error {
 public:
  explicit NumericalError(const std::string& message);
  ~NumericalError() override;
};

/// A plugin asked a model for a capability it does not provide (e.g. a learner needing the
/// linear structure A_t, C_t of eq. (1) from a model without it).
class CapabilityError : public Error {
 public:
  explicit CapabilityError(const std::string& message);
  ~CapabilityError() override;
};

/// A plugin could not be found, loaded or accepted (wrong ABI, Eigen settings, kind).
class PluginError : public Error {
 public:
  explicit PluginError(const std::string& message);
  ~PluginError() override;
};

/// How a plugin names itself at the start of its messages: "<plugin> (node '<node>')", or
/// just "<plugin>" when it runs outside a graph (empty node name), e.g.
/// node_label("filter.ukf", "filter") == "filter.ukf (node 'filter')".
std::string node_label(const std::string& plugin, const std::string& node);

}  // namespace estgraph
