#pragma once
/// \file staged_results_folder.hpp
/// A campaign is written next to its results folder and moved into place only when it
/// succeeds, so that a failed or interrupted campaign never costs the previous results:
///
///     <parent>/.<name>.estgraph-tmp-<pid>/   while the campaign runs (every file goes here)
///     <parent>/<name>/                       after success: replaces estgraph's previous results
///     <parent>/<name>.failed/                a failed campaign: partial results and error.txt
///     <parent>/<name>.interrupted/           an interrupted one (Ctrl-C): the same
///
/// Every folder estgraph puts in place carries its marker (results_marker.hpp), and a folder
/// is replaced only while check_replaceable_results_folder() accepts it — checked before the
/// campaign starts and again just before the swap, since a campaign may run for hours.
///
/// The staging folder carries a marker of state "running" from its creation on. A campaign
/// that was killed (kill -9, power loss) leaves it behind. If it holds completed runs (its
/// runs.journal has records) it is resumable: `estgraph run --resume` continues it
/// (campaign_resume.hpp), and a new campaign of the same results folder refuses to start
/// rather than lose them, unless asked to (--fresh). One without completed runs is removed by
/// the next campaign (remove_stale_staging_folders).

#include <filesystem>
#include <string>
#include <vector>

namespace estgraph::framework {

/// The marker state of a staging folder whose campaign has neither finished nor failed.
inline constexpr const char* kStagingMarkerState = "running";

/// A staging folder of `target` whose campaign was killed: estgraph's and abandoned, i.e. a
/// real folder (not a symbolic link) named .<name>.estgraph-tmp-<pid>[-<n>] whose marker says
/// "running" and whose process no longer exists (kill(pid, 0) fails with ESRCH). A folder of a
/// live process (or another user's: EPERM), one without the marker, and one a finished
/// campaign kept (marker "complete", "failed", "interrupted": the host named it as holding
/// results) are not stale.
struct StaleStagingFolder {
  std::filesystem::path folder;
  long pid = 0;
  int runs_complete = 0;  ///< valid records in its runs.journal (0: nothing to resume)
};
/// The stale staging folders of `target`, sorted by name.
std::vector<StaleStagingFolder> stale_staging_folders(const std::filesystem::path& target);

/// The pid in a staging folder name ".<name>.estgraph-tmp-<pid>[-<n>]" of `target`, or 0.
long staging_folder_pid(const std::string& entry, const std::filesystem::path& target);

/// What to do with a killed campaign's staging folder that holds completed runs.
enum class ResumableStaging {
  Refuse,  ///< throw ConfigError naming it and saying how to resume it or start over (--fresh)
  Remove,  ///< remove it like one without completed runs (--fresh)
};

/// Removes the stale staging folders of `target` (see StaleStagingFolder); one holding
/// completed runs only with ResumableStaging::Remove, else it throws ConfigError before
/// removing anything. Returns one line per folder removed (or that could not be), for the host
/// to print:
///   "removed stale staging folder /r/.out.estgraph-tmp-4242 of a run (pid 4242) that did not finish"
std::vector<std::string> remove_stale_staging_folders(const std::filesystem::path& target,
                                                      ResumableStaging resumable = ResumableStaging::Refuse);

class StagedResultsFolder {
 public:
  /// Refuses (ConfigError) a `target` that is not estgraph's to replace, before anything is
  /// written; then creates the parent folders, removes the abandoned staging folders of
  /// `target` (removed_stale_folders()) and creates the staging folder.
  explicit StagedResultsFolder(const std::filesystem::path& target,
                               ResumableStaging resumable = ResumableStaging::Refuse);
  /// Continues the campaign kept in `previous` (a killed campaign's staging folder, or
  /// <target>.interrupted): claims it by renaming it to this process's staging folder (so
  /// that two resumes cannot both take it) and marks it "running" again. Its files stay.
  StagedResultsFolder(const std::filesystem::path& target, const std::filesystem::path& previous);
  /// Removes the staging folder if the campaign was neither committed nor kept.
  ~StagedResultsFolder();
  StagedResultsFolder(const StagedResultsFolder&) = delete;
  StagedResultsFolder& operator=(const StagedResultsFolder&) = delete;

  const std::filesystem::path& target() const { return target_; }    ///< absolute
  const std::filesystem::path& staging() const { return staging_; }  ///< where to write
  /// What remove_stale_staging_folders() removed, one line each (the host prints them).
  const std::vector<std::string>& removed_stale_folders() const { return removed_stale_; }

  /// Marks the staging folder complete and puts it in place of the target (replacing the
  /// previous results, whose folder is removed). Throws ConfigError if the target meanwhile
  /// holds something estgraph did not write; the new results then stay in staging().
  void commit();

  /// Keeps an unsuccessful campaign: writes `error_text` to error.txt, marks the folder with
  /// `state` ("failed", "interrupted") and moves it to <target>.<state>, replacing an earlier
  /// one of estgraph's. If that name is taken by something else the folder stays in
  /// staging(). Returns where it is now. The target is not touched. Does not throw.
  std::filesystem::path keep_incomplete(const std::string& state, const std::string& error_text);

 private:
  std::filesystem::path target_, staging_;
  std::vector<std::string> removed_stale_;
  bool done_ = false;
};

/// Moves `source` to `destination`, replacing it if it exists: atomically exchanged where the
/// file system can, the replaced folder removed afterwards. The caller has checked that the
/// destination is estgraph's (check_replaceable_results_folder). Throws Error on failure,
/// with `source` and `destination` as they were.
void replace_folder(const std::filesystem::path& source, const std::filesystem::path& destination);

}  // namespace estgraph::framework
