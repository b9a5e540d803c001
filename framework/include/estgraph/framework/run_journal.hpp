#pragma once
/// \file run_journal.hpp
/// The campaign's record of finished runs, `runs.journal` in the results folder: one line per
/// run that ended (completed, or failed and recorded), appended when the run's files are all
/// written. A run counts as complete only when its line is there and its folder still holds
/// exactly the files the line lists (names, sizes, content hashes), so `estgraph run --resume`
/// can rebuild metrics.csv and summary.json from the journal without re-running (docs/campaigns.md).
///
///     estgraph-journal 1
///     R <job> [<hash>] <files> (<name> <size> <hash>)* <metrics> (<name> <bits>)* <warnings> (<node> <message>)*
///       <counters> (<name> <bits>)* #<checksum>
///     F <job> [<hash>] <files> ... <counters> ... <node> <plugin> <message> #<checksum>
///
/// Fields are TAB-separated; '%', TAB, CR and LF in a field are written %25, %09, %0D, %0A.
/// Numbers are the hexadecimal bits of the double (exact), hashes and the checksum 16 hex
/// digits; the checksum is FNV-1a 64 of the line up to the TAB before '#'.
///
/// `[<hash>]` names the hash of the line's file hashes (file_hash.hpp): `xxh3` (XXH3-64), which
/// estgraph writes; absent, FNV-1a 64 — the lines written before the tag existed, which still
/// verify (the field after the job is then the number of files, never a word). A line with
/// another tag (a lower-case word) was written by an estgraph that hashes differently: its
/// files cannot be checked, so reading stops there as at a corrupted line.
///
/// A line is appended with one write(2) on an O_APPEND descriptor; a process killed during it
/// (SIGKILL can cut a write to a regular file short) leaves a torn last line, which fails its
/// checksum: reading stops at the first line that is torn, does not check or cannot be used, and
/// the runs after it count as not done. Lines are in completion order while the campaign runs;
/// a completed campaign's journal is rewritten in job order (sort_journal), so that it is the
/// same whatever the schedule. A rewritten line keeps its hash (an FNV-1a line stays one).
///
/// Durability: nothing is fsync'ed. A kill -9 loses nothing the process wrote (it is in the
/// page cache). After a power loss or an OS crash, files and journal lines may be lost or
/// zero-filled; the checksums and the per-file sizes and hashes detect that on resume and the
/// runs concerned are computed again, so correctness does not depend on write ordering on disk.
///
/// Small on purpose: the MPI campaign's rank 0 uses the same records.

#include <cstdint>
#include <filesystem>
#include <map>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "estgraph/framework/file_hash.hpp"
#include "estgraph/sink.hpp"

namespace estgraph::framework {

inline constexpr const char* kRunJournalName = "runs.journal";
/// The hash of the files of the lines this estgraph writes.
inline constexpr FileHash kJournalFileHash = FileHash::xxh3_64;

/// One file of a run's folder.
struct JournalFile {
  std::string name;  ///< relative to the run's folder, '/'-separated
  std::uintmax_t size = 0;
  std::uint64_t hash = 0;  ///< of the contents, by the record's files_hashed_with
  bool operator==(const JournalFile& other) const {
    return name == other.name && size == other.size && hash == other.hash;
  }
};

struct JournalRecord {
  int job = -1;         ///< index in the campaign (sweep point major, then run)
  bool failed = false;  ///< recorded as failed (keep-going); node/plugin/message say why
  std::vector<JournalFile> files;  ///< the run folder's regular files, sorted by name
  FileHash files_hashed_with = kJournalFileHash;
  Metrics metrics;
  std::vector<std::pair<std::string, std::string>> warnings;  ///< (node, message), in order reported
  std::map<std::string, double> counters;                     ///< "node.counter" -> sum
  std::string node, plugin, message;                          ///< failed only
};

/// The journal line of `record` (with its checksum and '\n').
std::string journal_line(const JournalRecord& record);

struct JournalContents {
  std::vector<JournalRecord> records;  ///< the valid lines, in file order
  /// "" if every line was valid; else why reading stopped ("line 12 is torn (no end of line)",
  /// "line 7 fails its checksum", "line 5 hashes its files with 'blake3', which this estgraph
  /// does not know"). Only the records before that line are returned.
  std::string stopped;
};

/// Reads a journal. Throws Error if the file cannot be read or its first line is not the
/// header (then it is not estgraph's journal).
JournalContents read_journal(const std::filesystem::path& file);

/// Appends records to a journal, from any thread.
class RunJournal {
 public:
  /// Writes a new journal holding `records` (temporary file + rename, so that a kill leaves
  /// either the old or the new one) and opens it for appending. Throws Error naming the file.
  RunJournal(const std::filesystem::path& file, const std::vector<JournalRecord>& records = {});
  ~RunJournal();
  RunJournal(const RunJournal&) = delete;
  RunJournal& operator=(const RunJournal&) = delete;

  /// One line, one write(2). Throws Error naming the file on failure.
  void append(const JournalRecord& record);
  /// The same from a process forked by this one (--isolate's workers, which inherit the
  /// descriptor): without the mutex, whose copy may be held by a thread that does not exist
  /// in the child. O_APPEND keeps each process's lines whole.
  void append_in_forked_process(const JournalRecord& record) const;
  const std::filesystem::path& file() const { return file_; }

 private:
  std::filesystem::path file_;
  int fd_ = -1;
  std::mutex mutex_;
};

/// Rewrites `file` with its valid records sorted by job (temporary file + rename).
void sort_journal(const std::filesystem::path& file);

/// Every regular file under `folder` (recursively, links not followed), sorted by name, with
/// size and hash. Empty if the folder does not exist. Throws Error if a file cannot be read.
std::vector<JournalFile> list_run_files(const std::filesystem::path& folder, FileHash hash = kJournalFileHash);

/// Why `folder` does not hold exactly `expected`, whose hashes are `hash` ("" if it does): the
/// first difference, e.g. "estimates.csv has 120 bytes, the journal recorded 4410".
std::string run_files_problem(const std::filesystem::path& folder, const std::vector<JournalFile>& expected,
                              FileHash hash);

}  // namespace estgraph::framework
