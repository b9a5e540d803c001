#pragma once
/// \file plugin_base.hpp
/// Base class of every object a plugin creates, and the plugin kinds.

#include <string>

namespace estgraph {

enum class PluginKind { Source, Model, Filter, Smoother, Learner, Sink };

/// "source", "model", "filter", "smoother", "learner", "sink".
const char* plugin_kind_name(PluginKind kind);

/// Every plugin object derives (through its kind's interface) from Plugin. The destructor is
/// defined in the SDK library so RTTI is shared across the plugin boundary.
class Plugin {
 public:
  virtual ~Plugin();
  virtual PluginKind kind() const = 0;
  /// Checks what can be checked of the plugin's input files without reading their data —
  /// typically that each header parses and names what the parameters ask for (columns, signal
  /// types). Called by the host on a freshly created object, by `estgraph validate` and before
  /// a run; the files already passed the host's checks (ParameterType::InputFile: they exist,
  /// are regular and readable). Throws DataError/ConfigError naming file:line and what was
  /// expected. Must be cheap (no data records read). Default: nothing to check.
  virtual void check_inputs() const;
};

}  // namespace estgraph
