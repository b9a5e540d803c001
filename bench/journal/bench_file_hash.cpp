// framework::file_hash on a file in the page cache, as the host hashes a run's files for
// runs.journal after the run wrote them (docs/campaigns.md). Argument: the file's size in bytes
// (5 400 000: sink.estimates_csv's file of a 20 000-epoch run; 32 500 000: sink.full_results'
// CSV of the same run). bytes_per_second is the figure; the file is read once before timing.
//   bench_file_hash --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "estgraph/framework/file_hash.hpp"

namespace fs = std::filesystem;
namespace fw = estgraph::framework;

namespace {

/// A file of `size` bytes of CSV-like text in the temporary folder, hashed once so that it is in
/// the page cache.
fs::path cached_file(std::int64_t size) {
  const fs::path file = fs::temp_directory_path() / ("estgraph_bench_file_hash_" + std::to_string(size) + ".csv");
  if (!fs::exists(file) || fs::file_size(file) != static_cast<std::uintmax_t>(size)) {
    std::string text;
    text.reserve(static_cast<std::size_t>(size));
    for (std::uint64_t i = 0; text.size() < static_cast<std::size_t>(size); ++i)
      text += std::to_string(i) + ",999.507594373356,-0.0012345678901234567,1.5e-07\n";
    text.resize(static_cast<std::size_t>(size));
    std::ofstream(file, std::ios::binary) << text;
  }
  fw::file_hash(file, fw::FileHash::xxh3_64);
  return file;
}

void hash_file(benchmark::State& state, fw::FileHash kind) {
  const fs::path file = cached_file(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(fw::file_hash(file, kind));
  state.SetBytesProcessed(state.iterations() * state.range(0));
}

void BM_FileHashXxh3(benchmark::State& state) { hash_file(state, fw::FileHash::xxh3_64); }
void BM_FileHashFnv1a(benchmark::State& state) { hash_file(state, fw::FileHash::fnv1a_64); }

}  // namespace

BENCHMARK(BM_FileHashXxh3)->Arg(5'400'000)->Arg(32'500'000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FileHashFnv1a)->Arg(5'400'000)->Arg(32'500'000)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
