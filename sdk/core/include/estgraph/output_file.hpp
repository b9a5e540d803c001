#pragma once
/// \file output_file.hpp
/// Paths of the files a sink writes. A graph is input a user may have received from someone
/// else, so a file name built from it (a parameter, a node name) must never make the host
/// write outside the folder it gave the sink: no absolute names, no `..`, no writing through
/// a symbolic link planted in the results folder. Sinks that put anything from the graph into
/// a file name check it here, in their constructor (for a file:line message at validation)
/// and when they open the file.

#include <filesystem>
#include <string>

#include "estgraph/run_context.hpp"

namespace estgraph {

/// Why `name` is not a file name relative to an output folder, or "" if it is one. A name may
/// have sub-folders ("figures/nees.png") but no empty, "." or ".." component, no leading '/'
/// and no NUL or control characters. Purely lexical (looks at no file).
std::string output_name_problem(const std::string& name);

/// `context.output_directory / name`, checked: throws ConfigError naming the file and the
/// reason if output_name_problem(name) is not empty, or if the file or a folder on the way
/// from the output folder to it is a symbolic link or not what its name says (a folder where
/// the file should be). Creates no folder and no file.
std::filesystem::path output_file(const RunContext& context, const std::string& name);

}  // namespace estgraph
