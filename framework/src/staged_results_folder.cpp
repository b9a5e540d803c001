#include "estgraph/framework/staged_results_folder.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <system_error>

#include "estgraph/error.hpp"
#include "estgraph/framework/results_folder.hpp"
#include "estgraph/framework/results_marker.hpp"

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

StagedResultsFolder::StagedResultsFolder(const fs::path& target) : target_(normalized_target(target)) {
  check_replaceable_results_folder(target_);
  std::error_code ec;
  fs::create_directories(target_.parent_path(), ec);
  if (ec) throw ConfigError("cannot create output folder " + target_.string() + ": " + ec.message());
  staging_ = create_sibling(target_, "tmp");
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
