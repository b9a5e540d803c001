// Simulated pseudoranges for the epochs of an INS data set (see the header).
#include "estgraph/navigation/gnss_epoch_simulation.hpp"

#include <cmath>
#include <sstream>

#include "estgraph/error.hpp"
#include "estgraph/navigation/earth_model.hpp"
#include "estgraph/navigation/gnss_measurement_columns.hpp"
#include "estgraph/navigation/ins_data_set.hpp"

namespace estgraph::navigation {
namespace {

constexpr double kTimeTolerance = 1e-6;  // s

// The true position at time t from trajectory rows sorted by time (linear interpolation).
GeodeticPosition position_at(const std::vector<NavigationState>& rows, double t, std::size_t& cursor,
                             const std::string& data_name) {
  if (rows.empty() || t < rows.front().time - kTimeTolerance || t > rows.back().time + kTimeTolerance) {
    std::ostringstream message;
    message.precision(12);
    message << "simulate_gnss_epochs: data set '" << data_name << "': epoch time " << t
            << " s lies outside its truth trajectory";
    if (!rows.empty()) message << " [" << rows.front().time << ", " << rows.back().time << "] s";
    throw DataError(message.str());
  }
  while (cursor + 1 < rows.size() && rows[cursor + 1].time <= t + kTimeTolerance) ++cursor;
  const NavigationState& a = rows[cursor];
  if (std::abs(a.time - t) <= kTimeTolerance || cursor + 1 == rows.size()) {
    return GeodeticPosition{a.latitude, a.longitude, a.height};
  }
  const NavigationState& b = rows[cursor + 1];
  const double alpha = (t - a.time) / (b.time - a.time);
  return GeodeticPosition{a.latitude + alpha * (b.latitude - a.latitude),
                          a.longitude + alpha * (b.longitude - a.longitude),
                          a.height + alpha * (b.height - a.height)};
}

}  // namespace

GnssEpochGeometry gnss_epoch_geometry(const DataSet& data, const SatelliteSource& satellites,
                                      const GnssEpochSimulationOptions& options) {
  if (data.epochs.empty()) {
    throw DataError("simulate_gnss_epochs: data set '" + data.name + "' has no epochs to fill");
  }
  const std::vector<NavigationState> truth = ins_data::read_trajectory_table(
      data.require_series(ins_data::kTrajectorySeries), "data set '" + data.name + "'");

  GnssEpochGeometry geometry;
  geometry.initial_time = data.initial_time;
  const int T = data.epoch_count();
  std::vector<double>& times = geometry.times;
  times.resize(static_cast<std::size_t>(T) + 1);
  times[0] = data.initial_time;
  for (int k = 1; k <= T; ++k) times[static_cast<std::size_t>(k)] = data.epoch(k).time;

  const EarthModel& earth = EarthModel::wgs84();
  std::vector<GpsTime> gps_times(times.size());
  Eigen::Matrix3Xd r_e_receiver(3, static_cast<Eigen::Index>(times.size()));
  std::size_t cursor = 0;
  for (std::size_t k = 0; k < times.size(); ++k) {
    gps_times[k] = options.start_time + (times[k] - data.initial_time);
    r_e_receiver.col(static_cast<Eigen::Index>(k)) =
        earth.geodetic_to_ecef(position_at(truth, times[k], cursor, data.name));
  }
  // The mask, the geometry and the delays do not depend on the clock or the noise.
  geometry.epochs = PseudorangeSimulator(satellites, options.pseudorange).geometry(gps_times, r_e_receiver);
  return geometry;
}

void simulate_gnss_epochs(DataSet& data, const SatelliteSource& satellites,
                          const GnssEpochSimulationOptions& options, Random& random) {
  if (data.epochs.empty()) {
    throw DataError("simulate_gnss_epochs: data set '" + data.name + "' has no epochs to fill");
  }
  if (!(options.initial_clock_bias_sigma >= 0.0) || !(options.initial_clock_drift_sigma >= 0.0)) {
    throw ConfigError("simulate_gnss_epochs: initial clock sigmas must be >= 0");
  }
  simulate_gnss_epochs(data, gnss_epoch_geometry(data, satellites, options), satellites, options, random);
}

void simulate_gnss_epochs(DataSet& data, const GnssEpochGeometry& geometry, const SatelliteSource& satellites,
                          const GnssEpochSimulationOptions& options, Random& random) {
  if (!(options.initial_clock_bias_sigma >= 0.0) || !(options.initial_clock_drift_sigma >= 0.0)) {
    throw ConfigError("simulate_gnss_epochs: initial clock sigmas must be >= 0");
  }
  const int T = data.epoch_count();
  bool same = static_cast<int>(geometry.times.size()) == T + 1 && geometry.epochs.size() == geometry.times.size() &&
              data.initial_time == geometry.initial_time && T >= 1;
  for (int k = 1; same && k <= T; ++k) same = data.epoch(k).time == geometry.times[static_cast<std::size_t>(k)];
  if (!same) {
    throw DataError("simulate_gnss_epochs: data set '" + data.name + "' (" + std::to_string(T) +
                    " epochs) does not have the epoch times the precomputed GNSS geometry was made for (" +
                    std::to_string(geometry.times.empty() ? 0 : geometry.times.size() - 1) + " epochs)");
  }
  const std::vector<double>& times = geometry.times;

  PseudorangeSimulatorOptions pseudorange = options.pseudorange;
  if (options.initial_clock_bias_sigma > 0.0)
    pseudorange.clock.initial_bias += options.initial_clock_bias_sigma * random.normal();
  if (options.initial_clock_drift_sigma > 0.0)
    pseudorange.clock.initial_drift += options.initial_clock_drift_sigma * random.normal();
  const PseudorangeSimulator simulator(satellites, pseudorange);
  const std::vector<SimulatedGnssEpoch> simulated = simulator.simulate(geometry.epochs, random);

  Eigen::MatrixXd clock(static_cast<Eigen::Index>(times.size()), 3);
  for (std::size_t k = 0; k < times.size(); ++k) {
    clock.row(static_cast<Eigen::Index>(k)) << times[k], simulated[k].receiver_clock_bias,
        simulated[k].receiver_clock_drift;
  }
  for (int k = 1; k <= T; ++k) {
    const SimulatedGnssEpoch& source = simulated[static_cast<std::size_t>(k)];
    MeasurementEpoch& epoch = data.epochs[static_cast<std::size_t>(k - 1)];
    const Eigen::Index m = static_cast<Eigen::Index>(source.satellites.size());
    epoch.y.resize(m);
    epoch.auxiliary.resize(m, gnss_columns::count);
    epoch.ids.resize(static_cast<std::size_t>(m));
    Eigen::RowVectorXd row(static_cast<Eigen::Index>(gnss_columns::count));
    for (Eigen::Index i = 0; i < m; ++i) {
      const SimulatedPseudorange& s = source.satellites[static_cast<std::size_t>(i)];
      epoch.y(i) = s.pseudorange;
      epoch.ids[static_cast<std::size_t>(i)] = s.prn;
      // fill_row takes a contiguous row; a row of the column-major auxiliary matrix is strided.
      gnss_columns::fill_row(row, s.satellite, s.elevation, s.azimuth, std::nan(""), std::nan(""),
                             s.ionosphere_delay, s.troposphere_delay);
      epoch.auxiliary.row(i) = row;
    }
  }

  data.series[kTrueClockSeries] = Table({"t[s]", "clock_bias[m]", "clock_drift[m/s]"}, clock);
  auto& a = data.attributes;
  a["gnss.pseudorange_sigma"] = Value::real(pseudorange.noise_sigma);
  a["gnss.elevation_mask"] = Value::real(pseudorange.elevation_mask);
  a["gnss.clock.bias_psd"] = Value::real(pseudorange.clock.bias_psd);
  a["gnss.clock.drift_psd"] = Value::real(pseudorange.clock.drift_psd);
  a["gnss.clock.initial_bias"] = Value::real(options.pseudorange.clock.initial_bias);
  a["gnss.clock.initial_bias_sigma"] = Value::real(options.initial_clock_bias_sigma);
  a["gnss.clock.initial_drift"] = Value::real(options.pseudorange.clock.initial_drift);
  a["gnss.clock.initial_drift_sigma"] = Value::real(options.initial_clock_drift_sigma);
  a["gnss.start_week"] = Value::integer(options.start_time.week());
  a["gnss.start_seconds_of_week"] = Value::real(options.start_time.seconds_of_week());
  a["gnss.constellation"] = Value::string(satellites.description());
  Value::List names;
  for (const std::string& name : gnss_columns::names()) names.push_back(Value::string(name));
  a["gnss.auxiliary_columns"] = Value::list(std::move(names));
}

}  // namespace estgraph::navigation
