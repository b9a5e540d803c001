#include "consistency_campaign.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "estgraph/error.hpp"
#include "estgraph/estimation/monte_carlo_consistency.hpp"
#include "estgraph/navigation/earth_model.hpp"
#include "estgraph/random.hpp"
#include "estgraph/run_context.hpp"
#include "tight_ins_gps_model.hpp"

namespace estgraph::testing {
namespace {

// Accumulates the NEES and squared errors of one estimate kind over runs.
struct Accumulator {
  std::vector<double> horizontal, vertical, full;
  double horizontal_squares = 0.0, vertical_squares = 0.0, final_horizontal_squares = 0.0;
  long count = 0;
  Eigen::VectorXd normalized = Eigen::VectorXd::Zero(plugins::TightInsGpsModel::kStateDimension);

  std::vector<double> horizontal_epoch_squares, vertical_epoch_squares;
  std::vector<double> horizontal_runs, vertical_runs, full_runs;  // per-run time averages
  double horizontal_run = 0.0, vertical_run = 0.0, full_run = 0.0;

  void end_run(int T) {
    horizontal_runs.push_back(horizontal_run / T);
    vertical_runs.push_back(vertical_run / T);
    full_runs.push_back(full_run / T);
    horizontal_run = vertical_run = full_run = 0.0;
  }

  void resize(int epochs) {
    horizontal_epoch_squares.assign(static_cast<std::size_t>(epochs), 0.0);
    vertical_epoch_squares.assign(static_cast<std::size_t>(epochs), 0.0);
    horizontal.assign(static_cast<std::size_t>(epochs), 0.0);
    vertical.assign(static_cast<std::size_t>(epochs), 0.0);
    full.assign(static_cast<std::size_t>(epochs), 0.0);
  }

  void add(int t, int T, const Eigen::VectorXd& estimate, const Eigen::MatrixXd& covariance,
           const Eigen::VectorXd& truth, const navigation::GeodeticPosition& ins) {
    const navigation::EarthModel& earth = navigation::EarthModel::wgs84();
    const Eigen::VectorXd error = estimate - truth;
    // Position error and covariance in metres, north/east/down.
    Eigen::Matrix3d to_metres = Eigen::Matrix3d::Zero();
    to_metres(0, 0) = earth.meridian_radius(ins.latitude) + ins.height;
    to_metres(1, 1) = (earth.prime_vertical_radius(ins.latitude) + ins.height) * std::cos(ins.latitude);
    to_metres(2, 2) = -1.0;
    const Eigen::Vector3d e = to_metres * error.segment<3>(6);
    const Eigen::Matrix3d P = to_metres * covariance.block<3, 3>(6, 6) * to_metres.transpose();
    const Eigen::Vector2d e_h = e.head<2>();
    const Eigen::Matrix2d P_h = P.topLeftCorner<2, 2>();
    const double nees_h = e_h.dot(P_h.ldlt().solve(e_h));
    const double nees_v = e(2) * e(2) / P(2, 2);
    // Full state, after scaling by the standard deviations (the raw P mixes 1e-13 and 1e4).
    const Eigen::VectorXd scale = covariance.diagonal().cwiseSqrt().cwiseInverse();
    const Eigen::VectorXd e_scaled = scale.asDiagonal() * error;
    const Eigen::MatrixXd P_scaled = scale.asDiagonal() * covariance * scale.asDiagonal();
    const double nees_full = e_scaled.dot(P_scaled.ldlt().solve(e_scaled));
    horizontal[static_cast<std::size_t>(t)] += nees_h;
    vertical[static_cast<std::size_t>(t)] += nees_v;
    full[static_cast<std::size_t>(t)] += nees_full;
    if (t >= 1) {
      horizontal_run += nees_h;
      vertical_run += nees_v;
      full_run += nees_full;
    }
    horizontal_epoch_squares[static_cast<std::size_t>(t)] += e_h.squaredNorm();
    vertical_epoch_squares[static_cast<std::size_t>(t)] += e(2) * e(2);
    if (t >= 1) {
      normalized += e_scaled.cwiseAbs2();
      horizontal_squares += e_h.squaredNorm();
      vertical_squares += e(2) * e(2);
      ++count;
    }
    if (t == T) final_horizontal_squares += e_h.squaredNorm();
  }

  EstimateStatistics finish(int runs) const {
    EstimateStatistics s;
    auto series = [&](const std::vector<double>& sum, int d, const std::vector<double>& per_run) {
      NeesSeries out;
      out.dimension = d;
      out.per_run = per_run;
      out.mean = sum;
      for (double& x : out.mean) x /= runs;
      const estimation::ConsistencyBand band = estimation::chi_square_average_band(runs * d, runs, 0.95);
      out.lower = band.low;
      out.upper = band.high;
      return out;
    };
    s.horizontal = series(horizontal, 2, horizontal_runs);
    s.vertical = series(vertical, 1, vertical_runs);
    s.full = series(full, plugins::TightInsGpsModel::kStateDimension, full_runs);
    s.horizontal_rms = std::sqrt(horizontal_squares / static_cast<double>(count));
    s.vertical_rms = std::sqrt(vertical_squares / static_cast<double>(count));
    s.final_horizontal_rms = std::sqrt(final_horizontal_squares / runs);
    for (std::size_t t = 0; t < horizontal_epoch_squares.size(); ++t) {
      s.horizontal_rms_per_epoch.push_back(std::sqrt(horizontal_epoch_squares[t] / runs));
      s.vertical_rms_per_epoch.push_back(std::sqrt(vertical_epoch_squares[t] / runs));
    }
    for (Eigen::Index i = 0; i < normalized.size(); ++i)
      s.normalized_squared_error.push_back(normalized(i) / static_cast<double>(count));
    return s;
  }
};

}  // namespace

double NeesSeries::fraction_inside() const {
  int inside = 0;
  for (std::size_t t = 1; t < mean.size(); ++t) inside += (mean[t] >= lower && mean[t] <= upper) ? 1 : 0;
  return static_cast<double>(inside) / static_cast<double>(mean.size() - 1);
}

double NeesSeries::time_average() const {
  double sum = 0.0;
  for (std::size_t t = 1; t < mean.size(); ++t) sum += mean[t];
  return sum / static_cast<double>(mean.size() - 1);
}

double NeesSeries::standard_error() const {
  const double n = static_cast<double>(per_run.size());
  if (n < 2) return 0.0;
  double mean_value = 0.0;
  for (double x : per_run) mean_value += x / n;
  double squares = 0.0;
  for (double x : per_run) squares += (x - mean_value) * (x - mean_value);
  return std::sqrt(squares / (n - 1.0) / n);
}

struct CampaignAccumulator::State {
  Accumulator filtered, smoothed;
  std::vector<double> times;
  int runs = 0;
};

CampaignAccumulator::CampaignAccumulator() : state_(std::make_unique<State>()) {}
CampaignAccumulator::~CampaignAccumulator() = default;

void CampaignAccumulator::add_run(const Model& model, const FilterResult& filtered, const SmootherResult& smoothed) {
  const Eigen::MatrixXd* truth = model.true_states();
  if (!truth) throw DataError("CampaignAccumulator: the model has no true states");
  const int T = model.epoch_count();
  const Table& trajectory = model.data().require_series("truth.trajectory");
  const Eigen::Index time_column = trajectory.column_index("t[s]");
  const Eigen::Index latitude_column = trajectory.column_index("lat[rad]");
  const Eigen::Index height_column = trajectory.column_index("h[m]");
  State& s = *state_;
  if (s.runs == 0) {
    s.filtered.resize(T + 1);
    s.smoothed.resize(T + 1);
    for (int t = 0; t <= T; ++t) s.times.push_back(model.epoch_time(t));
  } else if (static_cast<int>(s.times.size()) != T + 1) {
    throw DataError("CampaignAccumulator: runs with different epoch counts");
  }
  Eigen::Index row = 0;
  for (int t = 0; t <= T; ++t) {
    const double time = model.epoch_time(t);
    while (row + 1 < trajectory.rows() && trajectory.data(row + 1, time_column) <= time + 1e-6) ++row;
    const navigation::GeodeticPosition at{trajectory.data(row, latitude_column), 0.0, trajectory.data(row, height_column)};
    const std::size_t k = static_cast<std::size_t>(t);
    s.filtered.add(t, T, filtered.filtered_mean[k], filtered.filtered_covariance[k], truth->col(t), at);
    s.smoothed.add(t, T, smoothed.smoothed_mean[k], smoothed.smoothed_covariance[k], truth->col(t), at);
  }
  s.filtered.end_run(T);
  s.smoothed.end_run(T);
  ++s.runs;
}

CampaignResult CampaignAccumulator::finish(double seconds_per_run) const {
  CampaignResult result;
  result.runs = state_->runs;
  result.filtered = state_->filtered.finish(state_->runs);
  result.smoothed = state_->smoothed.finish(state_->runs);
  result.times = state_->times;
  result.seconds_per_run = seconds_per_run;
  return result;
}

CampaignResult run_ukf_campaign(const ScenarioData& scenario, int runs, std::uint64_t master_seed,
                                const std::map<std::string, Value>& model_parameters, bool theta_known,
                                bool compensate_nominal, const std::string& filter) {
  NullReporter reporter;
  RunContext context;
  context.node = "ukf";
  context.reporter = &reporter;
  const std::shared_ptr<Filter> ukf = create_filter(filter);
  const std::shared_ptr<Smoother> urts = create_smoother("smoother.urts");
  FilterResult filter_result;
  SmootherResult smoother_result;
  CampaignAccumulator accumulator;
  const auto start = std::chrono::steady_clock::now();
  for (int r = 0; r < runs; ++r) {
    const DataSetPtr data = scenario.generate(Random::derive(master_seed, static_cast<std::uint64_t>(r)));
    std::map<std::string, Value> given = model_parameters;
    if (theta_known) given["initial_parameters"] = Value::from_vector(*data->true_parameters);
    if (compensate_nominal) given["nominal_bias"] = Value::from_vector(*data->true_parameters);
    plugins::TightInsGpsModel model(make_parameters(plugins::TightInsGpsModel::manifest(), "model", given));
    model.bind(data);
    context.run_index = r;
    ukf->run(model, context, filter_result);
    urts->run(model, filter_result, context, smoother_result);
    accumulator.add_run(model, filter_result, smoother_result);
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return accumulator.finish(seconds / runs);
}

void print_campaign(const char* title, const CampaignResult& r) {
  std::printf("%s: %d runs, %.2f s per run (generate + bind + UKF + URTS)\n", title, r.runs, r.seconds_per_run);
  for (const auto& [label, s] : {std::pair<const char*, const EstimateStatistics&>{"filtered", r.filtered},
                                 std::pair<const char*, const EstimateStatistics&>{"smoothed", r.smoothed}}) {
    std::printf("  %-8s NEES mean over epochs (expected d) / fraction of epochs in the 95%% band:\n", label);
    for (const auto& [name, n] : {std::pair<const char*, const NeesSeries&>{"horizontal", s.horizontal},
                                  std::pair<const char*, const NeesSeries&>{"vertical", s.vertical},
                                  std::pair<const char*, const NeesSeries&>{"full", s.full}}) {
      std::printf("    %-10s d=%2d  mean %7.3f ± %.3f (s.e. over runs)  per-epoch band [%.3f, %.3f]  epochs inside %5.1f %%"
                  "  (t=510: %.3f)\n",
                  name, n.dimension, n.time_average(), n.standard_error(), n.lower, n.upper,
                  100.0 * n.fraction_inside(), n.mean.back());
    }
    std::printf("    e_i^2/P_ii per state (expected 1):");
    for (double x : s.normalized_squared_error) std::printf(" %.2f", x);
    std::printf("\n");
    std::printf("    position RMS over epochs 1..T: horizontal %.2f m, vertical %.2f m; horizontal at t=510 %.2f m\n",
                s.horizontal_rms, s.vertical_rms, s.final_horizontal_rms);
  }
}

bool write_campaign_figure(const std::string& stem, const std::string& title, const CampaignResult& r) {
  const std::vector<double>& times = r.times;
  {
    std::ofstream csv(stem + ".csv");
    csv << "t[s],nees_h_filtered,nees_v_filtered,nees_full_filtered,nees_h_smoothed,nees_v_smoothed,"
           "nees_full_smoothed,band_h_low,band_h_high,band_v_low,band_v_high,band_full_low,band_full_high,"
           "rms_h_filtered[m],rms_v_filtered[m],rms_h_smoothed[m],rms_v_smoothed[m]\n";
    const EstimateStatistics& f = r.filtered;
    const EstimateStatistics& s = r.smoothed;
    for (std::size_t t = 1; t < times.size(); ++t) {
      csv << times[t] << ',' << f.horizontal.mean[t] << ',' << f.vertical.mean[t] << ',' << f.full.mean[t] << ','
          << s.horizontal.mean[t] << ',' << s.vertical.mean[t] << ',' << s.full.mean[t] << ','
          << f.horizontal.lower << ',' << f.horizontal.upper << ',' << f.vertical.lower << ','
          << f.vertical.upper << ',' << f.full.lower << ',' << f.full.upper << ','
          << f.horizontal_rms_per_epoch[t] << ',' << f.vertical_rms_per_epoch[t] << ','
          << s.horizontal_rms_per_epoch[t] << ',' << s.vertical_rms_per_epoch[t] << '\n';
    }
  }
  if (std::system("command -v gnuplot > /dev/null 2>&1") != 0) return false;
  {
    std::ofstream plot(stem + ".gp");
    plot << "set terminal pngcairo size 1200,1000 font ',10'\n"
         << "set output '" << stem << ".png'\n"
         << "set datafile separator ','\nset key top right\nset grid\nset xlabel 't [s]'\n"
         << "set xrange [" << times.front() << ":" << times.back() << "]\n"
         << "set multiplot layout 4,1 title '" << title << "'\n";
    const char* panels[3][3] = {{"horizontal position NEES (d = 2)", "2", "5"},
                                {"vertical position NEES (d = 1)", "3", "6"},
                                {"full-state NEES (d = 11)", "4", "7"}};
    const int band[3] = {8, 10, 12};
    for (int i = 0; i < 3; ++i) {
      plot << "set ylabel '" << panels[i][0] << "'\n"
           << "plot '" << stem << ".csv' every ::1 using 1:" << panels[i][1] << " with lines lw 1 title 'filtered', "
           << "'' every ::1 using 1:" << panels[i][2] << " with lines lw 1 title 'smoothed', "
           << "'' every ::1 using 1:" << band[i] << " with lines dt 2 lc 'black' title '95% band', "
           << "'' every ::1 using 1:" << band[i] + 1 << " with lines dt 2 lc 'black' notitle\n";
    }
    plot << "set ylabel 'position RMS [m]'\nset logscale y\n"
         << "plot '" << stem << ".csv' every ::1 using 1:14 with lines title 'horizontal, filtered', "
         << "'' every ::1 using 1:15 with lines title 'vertical, filtered', "
         << "'' every ::1 using 1:16 with lines title 'horizontal, smoothed', "
         << "'' every ::1 using 1:17 with lines title 'vertical, smoothed'\n"
         << "unset multiplot\n";
  }
  return std::system(("gnuplot '" + stem + ".gp' > /dev/null 2>&1").c_str()) == 0;
}

}  // namespace estgraph::testing
