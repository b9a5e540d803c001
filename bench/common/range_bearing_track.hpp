#pragma once
/// \file range_bearing_track.hpp
/// The CSV data set of the end-to-end benchmarks (bench_campaign, bench_end_to_end): a nearly
/// constant-velocity target seen by a range-bearing sensor at the origin, with the noise
/// levels of configs/examples/range_bearing_csv.yaml; epoch 0 carries only the truth. Columns
/// time, range, bearing, px, py, vx, vy (s, m, rad, m, m, m/s, m/s), one row per epoch.

#include <cmath>
#include <filesystem>
#include <fstream>

#include "estgraph/random.hpp"

namespace bench {

inline void write_range_bearing_track(const std::filesystem::path& file, int epochs) {
  estgraph::Random random(424242);
  std::ofstream out(file);
  out.precision(17);
  out << "time,range,bearing,px,py,vx,vy\n";
  double px = 1000, py = 1000, vx = 10, vy = -5;
  for (int t = 0; t <= epochs; ++t) {
    if (t > 0) {
      vx += 0.3 * random.normal();
      vy += 0.3 * random.normal();
      px += vx;
      py += vy;
      out << t << "," << std::hypot(px, py) + 5.0 * random.normal() << ","
          << std::atan2(py, px) + 0.005 * random.normal();
    } else {
      out << t << ",,";
    }
    out << "," << px << "," << py << "," << vx << "," << vy << "\n";
  }
}

/// The nodes of the range-bearing graph on `track` (a file written by
/// write_range_bearing_track): source, model, filter.ukf, smoother.urts, as YAML lines.
inline const char* range_bearing_graph_nodes() {
  return R"(  data:
    plugin: source.csv_measurements
    params: { path: track.csv, measurement_columns: [range, bearing], truth_columns: [px, py, vx, vy] }
  model:
    plugin: model.range_bearing
    params:
      sensor_positions: [[0, 0]]
      range_sigma: 5.0
      bearing_sigma: 0.005
      acceleration_psd: 0.1
      initial_mean: [1000, 1000, 10, -5]
      initial_covariance: [100, 100, 10, 10]
  filter:   { plugin: filter.ukf }
  smoother: { plugin: smoother.urts }
)";
}

}  // namespace bench
