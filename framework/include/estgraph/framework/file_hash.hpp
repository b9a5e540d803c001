#pragma once
/// \file file_hash.hpp
/// The content hashes of the run journal (run_journal.hpp): each run file's hash, and FNV-1a 64
/// of a byte string (the journal's line checksum).
///
/// New journal lines hash files with XXH3-64 (xxHash 0.8, seed 0: the value `xxhsum -H3`
/// prints), at memory speed; lines written by estgraph before XXH3 hash them with FNV-1a 64 and
/// are still verified with it (docs/campaigns.md). Neither is a cryptographic hash: the journal
/// detects torn, truncated, zero-filled and accidentally changed files, not tampering.

#include <cstddef>
#include <cstdint>
#include <filesystem>

namespace estgraph::framework {

enum class FileHash {
  fnv1a_64,  ///< FNV-1a 64 (Fowler, Noll, Vo), one byte at a time: journals before XXH3
  xxh3_64,   ///< XXH3-64 (xxHash 0.8.x, seed 0)
};

/// What files are read in: a read(2) of this many bytes per call into a buffer on the stack
/// (stated so that the tests can straddle it).
inline constexpr std::size_t kFileHashReadBytes = 128 * 1024;

inline constexpr std::uint64_t kFnv1aOffsetBasis = 14695981039346656037ull;

/// FNV-1a 64 of `size` bytes, continuing from `hash` (the offset basis for a fresh hash).
std::uint64_t fnv1a_64(const char* data, std::size_t size, std::uint64_t hash = kFnv1aOffsetBasis);

/// The hash of a file's contents. Throws Error ("cannot read FILE: reason") if it cannot be
/// opened or read.
std::uint64_t file_hash(const std::filesystem::path& file, FileHash kind);

}  // namespace estgraph::framework
