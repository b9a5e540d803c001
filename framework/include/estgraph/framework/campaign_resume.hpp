#pragma once
/// \file campaign_resume.hpp
/// `estgraph run --resume DIR`: finds the campaign to continue and what it was started with.
///
/// DIR is the results folder the campaign was writing (what --out or outputs.directory named).
/// A killed campaign's files are in its staging folder beside DIR, .DIR.estgraph-tmp-<pid>,
/// whose process is gone (staged_results_folder.hpp); one stopped with Ctrl-C is in
/// DIR.interrupted. Either may also be named directly. The campaign's graph is the one stored
/// in that folder (graph.yaml, read as if it were still at the path resolved.yaml records, so
/// that its relative paths mean what they meant), with the --set overrides, runs and seed that
/// resolved.yaml records; the plugins are searched first in the folders of the libraries it
/// used. The runner then refuses unless the campaign it would run now has the same
/// resolved.yaml, listing the keys that differ (yaml_difference.hpp).

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace estgraph::framework {

struct ResumableCampaign {
  std::filesystem::path folder;  ///< where its files are: a staging folder or <target>.interrupted
  std::filesystem::path target;  ///< the results folder it becomes when it completes (absolute)
  std::string graph_text;        ///< its graph.yaml
  std::string resolved_text;     ///< its resolved.yaml
  std::filesystem::path graph_file;     ///< the graph file it was started from (resolved.yaml)
  std::vector<std::string> overrides;   ///< its --set arguments
  int runs = 1;
  std::uint64_t seed = 0;
  std::vector<std::filesystem::path> plugin_folders;  ///< folders of the libraries it used, in node order
  int runs_complete = 0;  ///< valid records in its runs.journal
};

struct ResumeLookup {
  bool complete = false;  ///< DIR holds a completed campaign and no unfinished one exists: nothing to do
  ResumableCampaign campaign;  ///< when !complete
};

/// Finds what --resume DIR continues. Throws ConfigError saying what DIR is instead: missing
/// (and no killed campaign of it beside it), not an estgraph results folder, a failed
/// campaign's folder, a campaign running now, several killed campaigns (named, to pick one).
ResumeLookup find_resumable_campaign(const std::filesystem::path& dir);

/// The changed keys of the graph file the campaign was started from against its stored copy
/// (yaml_differences), or empty if it is unchanged or gone.
std::vector<std::string> graph_file_changes(const ResumableCampaign& campaign);

}  // namespace estgraph::framework
