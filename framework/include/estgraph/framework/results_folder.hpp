#pragma once
/// \file results_folder.hpp
/// Layout and writers of an experiment's results folder:
///
///     <out>/.estgraph-results  estgraph's marker: what it wrote here (results_marker.hpp)
///     <out>/graph.yaml        the graph file verbatim
///     <out>/resolved.yaml     per node: plugin, version, library, every parameter (incl.
///                             defaults); experiment settings; the per-run seeds
///     <out>/metrics.csv       one row per run (with a sweep: per run and sweep point),
///                             columns = metric names sorted, numbers as %.17g
///     <out>/summary.json      mean/std/min/max per metric, run count, counters, warnings
///     <out>/timing.json       how it ran: threads, wall time (the only file that differs
///                             from one run of the same campaign to the next)
///     <out>/runs.journal      one line per run (run_journal.hpp), in job order
///     <out>/runs/run-0000/    each run's sink files + metrics.json
///     <out>/sweep-00/...      with a sweep: runs/, metrics.csv, summary.json per value
///
/// A campaign is written beside <out> and moved into place when it succeeds
/// (staged_results_folder.hpp); a failed one goes to <out>.failed with an error.txt.
///
/// Everything except timing.json is a function of the graph and the seeds alone, so the folder
/// is byte-identical whatever the number of threads, and whether the campaign was killed and
/// resumed (--resume) or not. timing.json's numbers are padded to a fixed width so that its
/// size, which the marker records, does not change either.

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "estgraph/sink.hpp"

namespace estgraph::framework {

/// "run-0042" (at least 4 digits).
std::string run_folder_name(int run, int runs);
/// "sweep-03" (at least 2 digits).
std::string sweep_folder_name(int point, int points);

/// What a file is called while write_text_file() writes it: ".<name>.estgraph-partial".
inline constexpr const char* kPartialFileSuffix = ".estgraph-partial";
std::filesystem::path partial_file_name(const std::filesystem::path& path);

/// Writes a file atomically: into partial_file_name(path), then renamed over `path`, so that a
/// reader (or a resumed campaign) sees the old file or the whole new one, never a part.
/// Not fsync'ed (run_journal.hpp says why). Throws Error naming the path on failure.
void write_text_file(const std::filesystem::path& path, const std::string& text);

/// "%.17g", with "nan", "inf", "-inf" for non-finite numbers (CSV).
std::string format_csv_number(double x);
/// "%.17g", null for non-finite numbers (JSON has no NaN).
std::string format_json_number(double x);
/// A JSON string literal.
std::string json_string(const std::string& text);
/// One CSV field (RFC 4180): quoted, with doubled quotes, if it holds a comma, quote or newline.
std::string csv_field(const std::string& text);

/// {"name": value, ...} sorted by name, one entry per line.
std::string metrics_json(const Metrics& metrics);

/// One row of the campaign table.
struct MetricsRow {
  int run = 0;
  int sweep_point = -1;      ///< -1 without a sweep
  std::string sweep_value;   ///< the swept value as YAML ("" without a sweep)
  const Metrics* metrics = nullptr;
};
/// Header `[sweep,<parameter>,]run,<metric names sorted>` and one line per row; a metric
/// missing in a run is an empty cell.
std::string metrics_csv(const std::vector<MetricsRow>& rows, const std::string& sweep_parameter = {});

struct MetricStatistics {
  int count = 0;  ///< runs with a finite value
  int non_finite = 0;
  double mean = 0, standard_deviation = 0, minimum = 0, maximum = 0;  ///< sample std (N − 1)
};
/// Statistics of every metric over the given runs (finite values only), in run order.
std::map<std::string, MetricStatistics> metric_statistics(const std::vector<const Metrics*>& runs);

}  // namespace estgraph::framework
