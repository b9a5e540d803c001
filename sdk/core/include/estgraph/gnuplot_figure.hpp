#pragma once
/// \file gnuplot_figure.hpp
/// Figures for sinks: a PNG drawn by gnuplot (a Debian package, `gnuplot-nox`), optional by
/// nature — a machine without gnuplot still gets every number, and the sink a reason to warn.

#include <filesystem>
#include <string>

namespace estgraph {

/// Draws `png` with gnuplot: writes the script `<stem>.gp` next to it (a pngcairo terminal of
/// width x height pixels and `set output` first, then `commands`, which refer to data files
/// by names relative to png's folder), runs gnuplot in that folder with its output in
/// `<stem>.gnuplot.log`. Returns "" on success, otherwise why there is no figure (gnuplot not
/// on PATH, or its exit status and log file) for the caller's warning. Does not throw for
/// either; throws Error if the script cannot be written.
std::string draw_gnuplot_figure(const std::filesystem::path& png, const std::string& commands,
                                int width = 1000, int height = 700);

}  // namespace estgraph
