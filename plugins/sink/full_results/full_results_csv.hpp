#pragma once
/// \file full_results_csv.hpp
/// One CSV file per run and chain, one row per epoch t = 0..T:
///     epoch, time[s], then per quantity (chain_quantities.hpp) in order:
///     vector         <column>.<state name>        (x_filtered.p_x[m], ...) or <column>.<k>
///     symmetric      <column>.<i>.<j>, i <= j     (upper triangle, row by row; 0-based)
///     matrix         <column>.<i>.<j>, all        (row by row)
///     scalar         <column>
/// Innovations are padded to the largest m_t of the run: cells beyond m_t are empty, as are
/// the cross-covariances at t = 0. Numbers are the shortest decimals that read back to the
/// same double (the text of std::to_chars); "nan"/"inf" for non-finite values.

#include <filesystem>

#include "chain_quantities.hpp"

namespace estgraph::plugins::full_results {

/// Writes `q` to `path` (created or truncated); throws DataError naming the path.
void write_csv(const ChainQuantities& q, const std::filesystem::path& path);

}  // namespace estgraph::plugins::full_results
