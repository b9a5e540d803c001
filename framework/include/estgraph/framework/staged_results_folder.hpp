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

#include <filesystem>
#include <string>

namespace estgraph::framework {

class StagedResultsFolder {
 public:
  /// Refuses (ConfigError) a `target` that is not estgraph's to replace, before anything is
  /// written; then creates the parent folders and the staging folder.
  explicit StagedResultsFolder(const std::filesystem::path& target);
  /// Removes the staging folder if the campaign was neither committed nor kept.
  ~StagedResultsFolder();
  StagedResultsFolder(const StagedResultsFolder&) = delete;
  StagedResultsFolder& operator=(const StagedResultsFolder&) = delete;

  const std::filesystem::path& target() const { return target_; }    ///< absolute
  const std::filesystem::path& staging() const { return staging_; }  ///< where to write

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
  bool done_ = false;
};

/// Moves `source` to `destination`, replacing it if it exists: atomically exchanged where the
/// file system can, the replaced folder removed afterwards. The caller has checked that the
/// destination is estgraph's (check_replaceable_results_folder). Throws Error on failure,
/// with `source` and `destination` as they were.
void replace_folder(const std::filesystem::path& source, const std::filesystem::path& destination);

}  // namespace estgraph::framework
