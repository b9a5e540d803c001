// Ingest of IMU text logs: the 549 s drive-0708 log from disk (54 860 rows, 2.5 MB) and a
// synthetic 100 Hz x 10 min log in the same layout (60 000 rows) from memory and from disk.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "estgraph/navigation/imu_text_file.hpp"

namespace nav = estgraph::navigation;

namespace {

nav::ImuTextFormat upstream_format() {
  nav::ImuTextFormat f;
  for (const char* name : {"acc_x", "acc_y", "acc_z", "gyro_x", "gyro_y", "gyro_z", "t"})
    f.fields.push_back(nav::parse_imu_field(name));
  f.accelerometer_factor = nav::accelerometer_unit_factor("g", f.kind);
  f.gyro_factor = nav::gyro_unit_factor("deg/s", f.kind);
  f.time_scale = 1e-3;
  return f;
}

// 100 Hz for 10 minutes, values with the drive log's 3 decimals.
const std::string& ten_minutes() {
  static const std::string text = [] {
    std::string s;
    char line[128];
    for (int k = 0; k < 60000; ++k) {
      std::snprintf(line, sizeof line, "%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%d\n", 0.1 + 1e-3 * (k % 7), -0.02,
                    1.0 - 1e-3 * (k % 5), -0.5 + 1e-3 * (k % 11), 3.0, 0.2, 261906 + 10 * k);
      s += line;
    }
    return s;
  }();
  return text;
}

void BM_ImuTextTenMinutesFromMemory(benchmark::State& state) {
  const nav::ImuTextFormat f = upstream_format();
  for (auto _ : state) benchmark::DoNotOptimize(nav::parse_imu_text(ten_minutes(), "memory", f));
  state.SetItemsProcessed(state.iterations() * 60000);
}
BENCHMARK(BM_ImuTextTenMinutesFromMemory)->Unit(benchmark::kMillisecond);

void BM_ImuTextTenMinutesFromDisk(benchmark::State& state) {
  const std::string path = (std::filesystem::temp_directory_path() / "estgraph_bench_imu_10min.csv").string();
  std::ofstream(path, std::ios::binary) << ten_minutes();
  const nav::ImuTextFormat f = upstream_format();
  for (auto _ : state) benchmark::DoNotOptimize(nav::read_imu_text_file(path, f));
  std::filesystem::remove(path);
  state.SetItemsProcessed(state.iterations() * 60000);
}
BENCHMARK(BM_ImuTextTenMinutesFromDisk)->Unit(benchmark::kMillisecond);

void BM_ImuTextDrive0708(benchmark::State& state) {
  const nav::ImuTextFormat f = upstream_format();
  const std::string path = std::string(ESTGRAPH_TEST_DATA_DIR) + "/drive-0708/imu_1934.csv";
  for (auto _ : state) benchmark::DoNotOptimize(nav::read_imu_text_file(path, f));
}
BENCHMARK(BM_ImuTextDrive0708)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
