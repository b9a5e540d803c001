// The content hashes of the run journal (framework/include/estgraph/framework/file_hash.hpp):
// XXH3-64 against xxHash's own command-line tool, FNV-1a 64 (journals before XXH3) against the
// definition, each on sizes around XXH3's internal thresholds and the read size of file_hash.
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "estgraph/error.hpp"
#include "estgraph/framework/file_hash.hpp"
#include "../support/exception_message.hpp"
#include "../support/test_folder.hpp"

namespace fw = estgraph::framework;
namespace fs = std::filesystem;

namespace {

constexpr std::size_t kRead = fw::kFileHashReadBytes;
static_assert(kRead == 131072, "the xxhsum values below were made for files straddling 131072 bytes");

/// The first `size` bytes of the sequence the reference files were made of: the top byte of a
/// 64-bit LCG (Knuth's MMIX multiplier and increment) started at 0x9E3779B97F4A7C15.
std::string test_bytes(std::size_t size) {
  std::string bytes(size, '\0');
  std::uint64_t x = 0x9E3779B97F4A7C15ull;
  for (char& b : bytes) {
    x = x * 6364136223846793005ull + 1442695040888963407ull;
    b = static_cast<char>(x >> 56);
  }
  return bytes;
}

fs::path write_test_file(const fs::path& folder, std::size_t size) {
  const fs::path file = folder / ("size_" + std::to_string(size));
  std::ofstream(file, std::ios::binary) << test_bytes(size);
  EXPECT_EQ(fs::file_size(file), size);
  return file;
}

TEST(JournalFileHash, Xxh3EqualsXxhsumOfTheSameBytes) {
  // Made once with xxhsum 0.8.1 (Debian package xxhash, not needed by the suite): the bytes of
  // test_bytes(N) written to size_N by a Python script of the same LCG, then `xxhsum -H3 size_N`.
  const std::vector<std::pair<std::size_t, std::uint64_t>> reference = {
      {0, 0x2d06800538d394c2ull},                   // the empty input (also `xxhsum -H3 < /dev/null`)
      {1, 0x32cd626f54ba457eull},
      {3, 0x35c59c63f67c71a2ull},                   // XXH3's 1-3 byte path
      {17, 0xfeeddbf262130327ull},                  // 17-128
      {129, 0x9fd3f0d53e509b70ull},                 // 129-240
      {241, 0x6f7bef3ad1555088ull},                 // long inputs: stripes and blocks
      {kRead - 1, 0xf696dfd18d668767ull},           // one read short of the buffer
      {kRead, 0x7bb7cbb9830f60c0ull},               // exactly one buffer
      {kRead + 1, 0xdac444e78f3fa2cbull},           // one byte in a second read
      {2 * kRead + 7, 0x38e4b64ce5d6bfd5ull},       // three reads
      {5 * 1024 * 1024 + 13, 0x33e640c973333570ull},  // 41 reads, the last partial
  };
  const fs::path folder = estgraph::testing::test_folder("estgraph-file-hash");
  for (const auto& [size, expected] : reference)
    EXPECT_EQ(fw::file_hash(write_test_file(folder, size), fw::FileHash::xxh3_64), expected) << size << " bytes";
}

TEST(JournalFileHash, Fnv1aEqualsTheDefinitionAcrossReads) {
  // FNV-1a 64: offset basis 14695981039346656037, then per byte xor and multiply by 1099511628211
  // (Fowler, Noll, Vo; draft-eastlake-fnv), over the whole file at once.
  const fs::path folder = estgraph::testing::test_folder("estgraph-file-hash");
  for (std::size_t size : {std::size_t{0}, std::size_t{1}, kRead - 1, kRead, kRead + 1, 3 * kRead + 5}) {
    std::uint64_t expected = 14695981039346656037ull;
    for (unsigned char c : test_bytes(size)) expected = (expected ^ c) * 1099511628211ull;
    EXPECT_EQ(fw::file_hash(write_test_file(folder, size), fw::FileHash::fnv1a_64), expected) << size << " bytes";
  }
  const std::string line = "R\t0\t0\t0\t0\t0";
  std::uint64_t expected = 14695981039346656037ull;
  for (unsigned char c : line) expected = (expected ^ c) * 1099511628211ull;
  EXPECT_EQ(fw::fnv1a_64(line.data(), line.size()), expected);
}

TEST(JournalFileHash, AFileThatCannotBeReadIsAnErrorNamingIt) {
  const fs::path folder = estgraph::testing::test_folder("estgraph-file-hash");
  const fs::path missing = folder / "missing.csv";
  fs::remove(missing);
  for (fw::FileHash kind : {fw::FileHash::xxh3_64, fw::FileHash::fnv1a_64})
    EXPECT_EQ(test_support::message_of<estgraph::Error>([&] { fw::file_hash(missing, kind); }),
              "cannot read " + missing.string() + ": No such file or directory");
  // A folder opens but cannot be read.
  EXPECT_EQ(test_support::message_of<estgraph::Error>([&] { fw::file_hash(folder, fw::FileHash::xxh3_64); }),
            "cannot read " + folder.string() + ": Is a directory");
}

}  // namespace
