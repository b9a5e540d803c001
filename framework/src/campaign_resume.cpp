#include "estgraph/framework/campaign_resume.hpp"

#include <signal.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <fstream>
#include <sstream>

#include "estgraph/error.hpp"
#include "estgraph/framework/results_marker.hpp"
#include "estgraph/framework/run_journal.hpp"
#include "estgraph/framework/staged_results_folder.hpp"
#include "estgraph/framework/yaml_difference.hpp"

namespace estgraph::framework {

namespace fs = std::filesystem;

namespace {

constexpr const char* kInterruptedState = "interrupted";
constexpr const char* kStagingInfix = ".estgraph-tmp-";

fs::path normalized(const fs::path& dir) {
  fs::path p = fs::absolute(dir).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  return p;
}

bool ends_with(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() && text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string read_file(const fs::path& file, const fs::path& folder) {
  std::ifstream in(file, std::ios::binary);
  if (!in)
    throw ConfigError(folder.string() + " is not an estgraph results folder that can be resumed: it has no readable " +
                      file.filename().string());
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// Reads what the campaign in `folder` was started with.
ResumableCampaign read_campaign(const fs::path& folder, const fs::path& target) {
  ResumableCampaign c;
  c.folder = folder;
  c.target = target;
  c.resolved_text = read_file(folder / "resolved.yaml", folder);
  c.graph_text = read_file(folder / "graph.yaml", folder);
  const std::string where = (folder / "resolved.yaml").string();
  try {
    const YAML::Node resolved = YAML::Load(c.resolved_text);
    c.graph_file = resolved["graph_file"].as<std::string>();
    c.runs = resolved["experiment"]["runs"].as<int>();
    c.seed = resolved["experiment"]["seed"].as<std::uint64_t>();
    if (const YAML::Node overrides = resolved["overrides"])
      for (const YAML::Node& o : overrides) c.overrides.push_back(o.as<std::string>());
    for (const auto& node : resolved["nodes"]) {
      const fs::path library_folder = fs::path(node.second["library"].as<std::string>()).parent_path();
      if (std::find(c.plugin_folders.begin(), c.plugin_folders.end(), library_folder) == c.plugin_folders.end())
        c.plugin_folders.push_back(library_folder);
    }
  } catch (const YAML::Exception& e) {
    throw ConfigError(folder.string() + " is not an estgraph results folder that can be resumed: " + where +
                      " lacks what estgraph writes there (" + e.what() + ")");
  }
  try {
    c.runs_complete = static_cast<int>(read_journal(folder / kRunJournalName).records.size());
  } catch (const std::exception&) {  // killed before its journal was made: no run completed
  }
  return c;
}

bool alive(long pid) { return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH; }

}  // namespace

ResumeLookup find_resumable_campaign(const fs::path& dir) {
  const fs::path d = normalized(dir);
  const std::string name = d.filename().string();
  const std::size_t infix = name.find(kStagingInfix);
  if (!name.empty() && name[0] == '.' && infix != std::string::npos && infix > 1) {
    // A staging folder named directly.
    const fs::path target = d.parent_path() / name.substr(1, infix - 1);
    const long pid = staging_folder_pid(name, target);
    if (pid > 0 && fs::is_directory(fs::symlink_status(d))) {
      if (alive(pid))
        throw ConfigError("--resume " + d.string() + ": this is the folder of a campaign running now (pid " +
                          std::to_string(pid) + "); wait for it or stop it first");
      if (results_marker_state(d) != kStagingMarkerState)
        throw ConfigError("--resume " + d.string() + " is not an estgraph staging folder (no marker of state '" +
                          kStagingMarkerState + "')");
      return {false, read_campaign(d, target)};
    }
  }
  if (ends_with(name, std::string(".") + kInterruptedState) && results_marker_state(d) == kInterruptedState)
    return {false, read_campaign(d, d.parent_path() / name.substr(0, name.size() - std::string(kInterruptedState).size() - 1))};

  std::vector<fs::path> candidates;
  for (const StaleStagingFolder& s : stale_staging_folders(d)) candidates.push_back(s.folder);
  const fs::path interrupted = d.parent_path() / (name + "." + kInterruptedState);
  if (results_marker_state(interrupted) == kInterruptedState) candidates.push_back(interrupted);
  if (candidates.size() > 1) {
    std::string listed;
    for (const fs::path& c : candidates) listed += (listed.empty() ? "" : ", ") + c.string();
    throw ConfigError("--resume " + d.string() + ": there are " + std::to_string(candidates.size()) +
                      " unfinished campaigns of it (" + listed + "); resume one by naming its folder");
  }
  if (candidates.size() == 1) return {false, read_campaign(candidates.front(), d)};

  std::error_code ec;
  if (!fs::exists(fs::symlink_status(d, ec)))
    throw ConfigError("--resume " + d.string() + ": no such folder, and no killed or interrupted campaign of it beside it (." +
                      name + kStagingInfix + "<pid> or " + name + "." + kInterruptedState + ")");
  const std::string state = results_marker_state(d);
  if (state == "complete") return {true, {}};
  if (state.empty())
    throw ConfigError("--resume " + d.string() + " is not an estgraph results folder (no readable " + kResultsMarkerName +
                      " marker), and no killed or interrupted campaign of it was found beside it");
  throw ConfigError("--resume " + d.string() + " holds a campaign in state '" + state +
                    "', which cannot be resumed (only a killed or interrupted one can); run the graph again");
}

std::vector<std::string> graph_file_changes(const ResumableCampaign& campaign) {
  std::ifstream in(campaign.graph_file, std::ios::binary);
  if (!in) return {};
  std::ostringstream now;
  now << in.rdbuf();
  if (now.str() == campaign.graph_text) return {};
  return yaml_differences(campaign.graph_text, (campaign.folder / "graph.yaml").string(), now.str(),
                          campaign.graph_file.string());
}

}  // namespace estgraph::framework
