#include "estgraph/framework/staged_results_folder.hpp"

#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <system_error>
#include <vector>

#include "estgraph/error.hpp"
#include "estgraph/framework/results_folder.hpp"
#include "estgraph/framework/results_marker.hpp"
#include "estgraph/framework/run_journal.hpp"

namespace estgraph::framework {

namespace fs = std::filesystem;

namespace {

/// The absolute folder without a trailing separator ("out/" and "out" are the same folder).
fs::path normalized_target(const fs::path& target) {
  fs::path p = fs::absolute(target).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  if (p.filename().empty() || p == p.root_path())
    throw ConfigError("output folder " + target.string() + ": estgraph needs a folder with a parent to write beside it");
  return p;
}

constexpr const char* kStagingKind = "tmp";

/// A hidden sibling of `target` that did not exist before (created here).
fs::path create_sibling(const fs::path& target, const std::string& kind) {
  const std::string base = "." + target.filename().string() + ".estgraph-" + kind + "-" + std::to_string(::getpid());
  for (int attempt = 0; attempt < 1000; ++attempt) {
    const fs::path candidate = target.parent_path() / (attempt == 0 ? base : base + "-" + std::to_string(attempt));
    std::error_code ec;
    if (fs::create_directory(candidate, ec)) return candidate;
    if (ec) throw ConfigError("cannot create " + candidate.string() + " next to the output folder: " + ec.message());
  }
  throw ConfigError("cannot create a temporary folder next to " + target.string() + ": every name is taken");
}

}  // namespace

long staging_folder_pid(const std::string& entry, const fs::path& target) {
  const std::string prefix = "." + target.filename().string() + ".estgraph-" + kStagingKind + "-";
  if (entry.compare(0, prefix.size(), prefix) != 0) return 0;
  const std::string rest = entry.substr(prefix.size());
  const std::size_t digits = rest.find_first_not_of("0123456789");
  const std::string pid = rest.substr(0, digits);
  if (pid.empty() || pid.size() > 9 || pid[0] == '0') return 0;
  if (digits != std::string::npos &&
      (rest[digits] != '-' || digits + 1 == rest.size() ||
       rest.find_first_not_of("0123456789", digits + 1) != std::string::npos))
    return 0;
  return std::stol(pid);
}

std::vector<StaleStagingFolder> stale_staging_folders(const fs::path& target) {
  std::vector<StaleStagingFolder> stale;
  std::error_code ec;
  for (const fs::directory_entry& entry : fs::directory_iterator(target.parent_path(), ec)) {
    const long pid = staging_folder_pid(entry.path().filename().string(), target);
    if (pid <= 0) continue;
    struct stat st {};
    if (::lstat(entry.path().c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) continue;  // not a link
    // Alive, or someone else's (EPERM): maybe a campaign running now.
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;
    if (results_marker_state(entry.path()) != kStagingMarkerState) continue;
    StaleStagingFolder folder{entry.path(), pid, 0};
    try {
      folder.runs_complete = static_cast<int>(read_journal(entry.path() / kRunJournalName).records.size());
    } catch (const std::exception&) {  // no journal (killed before it was made): nothing to resume
    }
    stale.push_back(std::move(folder));
  }
  std::sort(stale.begin(), stale.end(),
            [](const StaleStagingFolder& a, const StaleStagingFolder& b) { return a.folder < b.folder; });
  return stale;
}

std::vector<std::string> remove_stale_staging_folders(const fs::path& target, ResumableStaging resumable) {
  const std::vector<StaleStagingFolder> stale = stale_staging_folders(target);
  if (resumable == ResumableStaging::Refuse)
    for (const StaleStagingFolder& s : stale)
      if (s.runs_complete > 0)
        throw ConfigError(s.folder.string() + " holds a campaign of " + target.string() + " that did not finish (pid " +
                          std::to_string(s.pid) + " is gone) after " + std::to_string(s.runs_complete) + " run" +
                          (s.runs_complete == 1 ? "" : "s") + " completed; continue it with 'estgraph run --resume " +
                          target.string() + "', or start over with --fresh (which deletes those runs)");
  std::vector<std::string> lines;
  for (const StaleStagingFolder& s : stale) {
    std::error_code removal;
    fs::remove_all(s.folder, removal);
    const std::string what = " stale staging folder " + s.folder.string() + " of a run (pid " + std::to_string(s.pid) +
                             ") that did not finish";
    lines.push_back(removal ? "cannot remove" + what + ": " + removal.message() : "removed" + what);
  }
  return lines;
}

void replace_folder(const fs::path& source, const fs::path& destination) {
  if (::rename(source.c_str(), destination.c_str()) == 0) return;  // absent or an empty folder
  if (errno != ENOTEMPTY && errno != EEXIST)
    throw Error("cannot move " + source.string() + " to " + destination.string() + ": " + std::strerror(errno));
  std::error_code ec;
#ifdef RENAME_EXCHANGE
  if (::renameat2(AT_FDCWD, source.c_str(), AT_FDCWD, destination.c_str(), RENAME_EXCHANGE) == 0) {
    fs::remove_all(source, ec);  // now the previous results
    return;
  }
#endif
  // No atomic exchange on this file system: move the old folder aside first.
  const fs::path aside = destination.parent_path() /
                         ("." + destination.filename().string() + ".estgraph-old-" + std::to_string(::getpid()));
  fs::remove_all(aside, ec);
  if (::rename(destination.c_str(), aside.c_str()) != 0)
    throw Error("cannot move the previous results " + destination.string() + " aside: " + std::strerror(errno));
  if (::rename(source.c_str(), destination.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    ::rename(aside.c_str(), destination.c_str());
    throw Error("cannot move " + source.string() + " to " + destination.string() + ": " + why);
  }
  fs::remove_all(aside, ec);
}

StagedResultsFolder::StagedResultsFolder(const fs::path& target, ResumableStaging resumable)
    : target_(normalized_target(target)) {
  check_replaceable_results_folder(target_);
  std::error_code ec;
  fs::create_directories(target_.parent_path(), ec);
  if (ec) throw ConfigError("cannot create output folder " + target_.string() + ": " + ec.message());
  removed_stale_ = remove_stale_staging_folders(target_, resumable);
  staging_ = create_sibling(target_, kStagingKind);
  // Marked at once, so that if this process is killed (kill -9, power loss) a later campaign
  // can tell the folder is estgraph's and clear it away.
  try {
    write_results_marker(staging_, kStagingMarkerState);
  } catch (...) {
    std::error_code ignored;
    fs::remove_all(staging_, ignored);
    throw;
  }
}

StagedResultsFolder::StagedResultsFolder(const fs::path& target, const fs::path& previous)
    : target_(normalized_target(target)) {
  check_replaceable_results_folder(target_);
  // A name of our own first (it also tells a later campaign that this one is alive), then the
  // previous folder moved onto it: rename() of a folder onto an empty one is atomic, so of two
  // resumes of the same folder only one gets it.
  staging_ = create_sibling(target_, kStagingKind);
  if (::rename(previous.c_str(), staging_.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::error_code ignored;
    fs::remove(staging_, ignored);
    throw ConfigError("cannot take over " + previous.string() + " to resume it: " + why);
  }
  write_results_marker(staging_, kStagingMarkerState);
}

StagedResultsFolder::~StagedResultsFolder() {
  if (done_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);  // created by this object: nothing in it is anyone else's
}

void StagedResultsFolder::commit() {
  write_results_marker(staging_, "complete");
  try {
    check_replaceable_results_folder(target_);  // again: files may have been added meanwhile
    replace_folder(staging_, target_);
  } catch (const std::exception& e) {
    done_ = true;
    throw ConfigError(std::string(e.what()) + "; the new results are kept in " + staging_.string());
  }
  done_ = true;
}

fs::path StagedResultsFolder::keep_incomplete(const std::string& state, const std::string& error_text) {
  done_ = true;
  try {
    write_text_file(staging_ / "error.txt", error_text);
    write_results_marker(staging_, state);
    const fs::path destination = target_.parent_path() / (target_.filename().string() + "." + state);
    check_replaceable_results_folder(destination);
    replace_folder(staging_, destination);
    return destination;
  } catch (const std::exception&) {
    return staging_;  // it holds the results and (as far as it could be written) error.txt
  }
}

}  // namespace estgraph::framework
