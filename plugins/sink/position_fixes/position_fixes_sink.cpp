#include "position_fixes_sink.hpp"

#include <algorithm>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>

#include "estgraph/error.hpp"
#include "estgraph/navigation/earth_model.hpp"
#include "estgraph/navigation/gnss_data_sets.hpp"
#include "estgraph/navigation/ins_error_state_solution.hpp"
#include "estgraph/navigation/local_level_frame.hpp"

namespace estgraph::plugins {
namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

int week_of(const DataSet& data) {
  const auto found = data.attributes.find("gnss.week");
  if (found == data.attributes.end()) {
    throw DataError("sink.position_fixes: data set '" + data.name +
                    "' has no attribute 'gnss.week' (the GPS week its times count from)");
  }
  return static_cast<int>(found->second.as_integer());
}

// The navigation solution of an INS error-state chain (filter/smoother over model.tight_ins_gps
// or model.loose_ins_gps) in the columns of series "gnss.spp": antenna position = nominal INS
// (at the model's linearisation point) + δp̂, lever arm from attribute gnss.lever_arm; the
// satellites column is m_t of the epoch (the pseudoranges of a tight model), the clock bias the
// state's when it has one.
Table ins_solution_table(const ChainResult& input) {
  namespace nav = navigation;
  const Model& model = *input.model;
  const std::vector<std::string> names = model.state_names();
  if (names.size() < 9 || names[6] != "dlat[rad]" || names[7] != "dlon[rad]" || names[8] != "dh[m]") {
    throw ConfigError("sink.position_fixes: upstream node '" + input.node +
                      "' has neither series 'gnss.spp' nor an INS error state (states 6..8 = dlat, dlon, dh): "
                      "connect a source.gnss_spp node or a filter/smoother over model.tight_ins_gps / loose_ins_gps");
  }
  const bool smoothed = input.smoother != nullptr && !input.smoother->smoothed_mean.empty();
  const EpochVectors& means = smoothed ? input.smoother->smoothed_mean : input.filter->filtered_mean;
  const EpochMatrices& covariances =
      smoothed ? input.smoother->smoothed_covariance : input.filter->filtered_covariance;
  const int T = model.epoch_count();
  std::vector<double> times(static_cast<std::size_t>(T) + 1);
  for (int t = 0; t <= T; ++t) times[static_cast<std::size_t>(t)] = model.epoch_time(t);
  // Relinearization::linearization_point() is const; the accessor is not (the interface lets
  // learners move the point), hence the cast: nothing is changed here.
  const Relinearization* relinearization = const_cast<Model&>(model).relinearization();
  const Eigen::VectorXd theta_reference =
      relinearization != nullptr ? relinearization->linearization_point() : Eigen::VectorXd();
  const std::vector<nav::NavigationState> ins = nav::nominal_ins_at(*input.data, theta_reference, times);
  Eigen::Vector3d lever_arm = Eigen::Vector3d::Zero();
  const auto lever = input.data->attributes.find("gnss.lever_arm");
  if (lever != input.data->attributes.end()) lever_arm = lever->second.as_vector();
  const std::vector<std::string>& columns = nav::spp_series_columns();
  Eigen::MatrixXd rows = Eigen::MatrixXd::Constant(T, static_cast<Eigen::Index>(columns.size()), nan);
  const nav::EarthModel& earth = nav::EarthModel::wgs84();
  const int clock = names.size() > 9 && names[9] == "clock_bias[m]" ? 9 : -1;
  for (int t = 1; t <= T; ++t) {
    const std::size_t k = static_cast<std::size_t>(t);
    const nav::CorrectedPosition p = nav::corrected_antenna_position(ins[k], means[k], covariances[k], lever_arm);
    const nav::GeodeticPosition g = earth.ecef_to_geodetic(p.r_e);
    // By name: the series gained its status column after this code was written, and the
    // positional fill then shifted every column by one (errors of 6e6 m).
    auto row = rows.row(t - 1);
    const auto set = [&](const char* name, double value) {
      row(static_cast<Eigen::Index>(std::find(columns.begin(), columns.end(), name) - columns.begin())) = value;
    };
    set("t[s]", times[k]);
    set("valid", 1.0);
    set("status", static_cast<double>(static_cast<int>(nav::SppStatus::Ok)));
    set("x[m]", p.r_e.x());
    set("y[m]", p.r_e.y());
    set("z[m]", p.r_e.z());
    set("latitude[deg]", g.latitude * 180.0 / M_PI);
    set("longitude[deg]", g.longitude * 180.0 / M_PI);
    set("height[m]", g.height);
    set("clock_bias[m]", clock >= 0 ? means[k](clock) : nan);
    set("satellites", model.measurement_dimension(t));
    set("sigma_north[m]", p.sigma_neu.x());
    set("sigma_east[m]", p.sigma_neu.y());
    set("sigma_up[m]", p.sigma_neu.z());
  }
  return Table(columns, std::move(rows));
}

}  // namespace

PluginManifest PositionFixesSink::manifest() {
  PluginManifest m;
  m.name = "sink.position_fixes";
  m.kind = PluginKind::Sink;
  m.version = "1.0.0";
  m.description =
      "Position fixes (series gnss.spp) as CSV and RTKLIB .pos files; RMS north/east/up against a reference .pos file";
  m.parameters.input_file("reference", "", "RTKLIB .pos reference solution (e.g. RTK); empty: no comparison")
      .vector("reference_quality", Eigen::VectorXd::Constant(1, 1.0), "",
              "Reference epochs used for the metrics: RTKLIB quality flags Q (1 = fix, 2 = float, 5 = single)")
      .real("time_tolerance", 0.05, "s", "Largest time difference between a fix and its reference epoch", 0.0, 10.0)
      .boolean("csv", true, "Write <node>_fixes.csv")
      .boolean("pos", true, "Write <node>.pos (RTKLIB layout)");
  return m;
}

PositionFixesSink::PositionFixesSink(const Parameters& params)
    : reference_path_(params.string("reference")),
      time_tolerance_(params.real("time_tolerance")),
      write_csv_(params.boolean("csv")),
      write_pos_(params.boolean("pos")) {
  const Eigen::VectorXd q = params.vector("reference_quality");
  for (Eigen::Index k = 0; k < q.size(); ++k) {
    if (q(k) != std::floor(q(k)) || q(k) < 0 || q(k) > 6) {
      params.fail("reference_quality", "expected RTKLIB quality flags 0-6 (got " + std::to_string(q(k)) + ")");
    }
    reference_quality_.push_back(static_cast<int>(q(k)));
  }
}

const navigation::RtklibSolution* PositionFixesSink::reference() {
  if (reference_path_.empty()) return nullptr;
  std::lock_guard<std::mutex> lock(mutex_);
  if (!reference_) reference_ = navigation::read_rtklib_solution(reference_path_);
  return &*reference_;
}

void PositionFixesSink::consume(const std::vector<ChainResult>& inputs, const RunContext& context, Metrics& metrics) {
  using namespace navigation;
  const RtklibSolution* ref = reference();
  for (const ChainResult& input : inputs) {
    // A filter/smoother chain: its INS solution; a source: its series gnss.spp.
    const bool ins_chain = input.filter != nullptr && input.model != nullptr && input.data != nullptr;
    if (input.data == nullptr || (!ins_chain && input.data->series.find("gnss.spp") == input.data->series.end())) {
      throw ConfigError("sink.position_fixes: upstream node '" + input.node +
                        "' has no data set with series 'gnss.spp' (connect a source.gnss_spp node, or a filter/smoother "
                        "over an INS error-state model)");
    }
    const DataSet& data = *input.data;
    const Table ins_table = ins_chain ? ins_solution_table(input) : Table();
    const Table& table = ins_chain ? ins_table : data.series.at("gnss.spp");
    const int week = week_of(data);
    const std::string prefix = inputs.size() > 1 ? input.node + "." : std::string();
    const auto column = [&](const char* name) { return table.column_index(name); };
    const Eigen::Index t_col = column("t[s]"), valid_col = column("valid"), x_col = column("x[m]"),
                       satellites_col = column("satellites"), sn_col = column("sigma_north[m]"),
                       se_col = column("sigma_east[m]"), su_col = column("sigma_up[m]");

    std::vector<PositionFix> fixes;
    Eigen::MatrixXd errors = Eigen::MatrixXd::Constant(table.rows(), 3, nan);
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    double max_horizontal = 0.0;
    int common = 0;
    // Epochs with fewer than 4 satellites (no single-point solution of their own).
    int few_satellites = 0, few_satellites_solutions = 0, few_satellites_common = 0;
    double few_satellites_sum = 0.0;
    for (Eigen::Index row = 0; row < table.rows(); ++row) {
      if (!(table.data(row, satellites_col) < 4.0)) continue;
      ++few_satellites;
      if (table.data(row, valid_col) == 1.0) ++few_satellites_solutions;
    }
    for (Eigen::Index row = 0; row < table.rows(); ++row) {
      if (table.data(row, valid_col) != 1.0) continue;
      PositionFix fix;
      fix.time = GpsTime(week, table.data(row, t_col));
      fix.r_e = table.data.block<1, 3>(row, x_col).transpose();
      fix.quality = 5;
      fix.satellites = static_cast<int>(table.data(row, satellites_col));
      fix.sigma = Eigen::Vector3d(table.data(row, sn_col), table.data(row, se_col), table.data(row, su_col));
      fixes.push_back(fix);
      if (ref == nullptr) continue;
      const int index = nearest_fix(ref->fixes, fix.time, time_tolerance_);
      if (index < 0) continue;
      const PositionFix& r = ref->fixes[static_cast<std::size_t>(index)];
      bool accepted = reference_quality_.empty();
      for (int q : reference_quality_) accepted = accepted || r.quality == q;
      if (!accepted) continue;
      const Eigen::Vector3d enu = LocalLevelFrame(r.r_e).enu(fix.r_e);
      const Eigen::Vector3d neu(enu.y(), enu.x(), enu.z());
      errors.row(row) = neu.transpose();
      sum += neu.cwiseProduct(neu);
      max_horizontal = std::max(max_horizontal, neu.head<2>().norm());
      ++common;
      if (fix.satellites < 4) {
        ++few_satellites_common;
        few_satellites_sum += neu.head<2>().squaredNorm();
      }
    }
    metrics[prefix + "epochs"] = static_cast<double>(table.rows());
    metrics[prefix + "fixes"] = static_cast<double>(fixes.size());
    if (ins_chain) {  // a source's epochs without a fix carry no satellite count
      metrics[prefix + "epochs_below_4_satellites"] = few_satellites;
      metrics[prefix + "fixes_below_4_satellites"] = few_satellites_solutions;
    }
    if (ref != nullptr) {
      metrics[prefix + "common_epochs"] = common;
      if (common == 0) {
        context.warning("no fix of '" + input.node + "' matches a reference epoch of " + reference_path_ +
                        " (quality and time tolerance " + std::to_string(time_tolerance_) + " s)");
      } else {
        const Eigen::Vector3d rms = (sum / common).cwiseSqrt();
        metrics[prefix + "rms_north"] = rms.x();
        metrics[prefix + "rms_east"] = rms.y();
        metrics[prefix + "rms_up"] = rms.z();
        metrics[prefix + "rms_horizontal"] = std::sqrt((sum.x() + sum.y()) / common);
        metrics[prefix + "rms_3d"] = std::sqrt(sum.sum() / common);
        metrics[prefix + "max_horizontal"] = max_horizontal;
        if (ins_chain) metrics[prefix + "common_epochs_below_4_satellites"] = few_satellites_common;
        if (few_satellites_common > 0)
          metrics[prefix + "rms_horizontal_below_4_satellites"] = std::sqrt(few_satellites_sum / few_satellites_common);
      }
    }

    if (write_csv_) {
      const auto path = context.output_directory / (input.node + "_fixes.csv");
      std::ofstream out(path);
      if (!out) throw DataError(path.string() + ": cannot open for writing");
      out << "gps_week";
      for (const auto& name : table.columns) out << ',' << name;
      if (ref != nullptr) out << ",error_north[m],error_east[m],error_up[m]";
      out << '\n';
      char buffer[64];
      for (Eigen::Index row = 0; row < table.rows(); ++row) {
        out << week;
        for (Eigen::Index c = 0; c < table.data.cols(); ++c) {
          std::snprintf(buffer, sizeof buffer, ",%.17g", table.data(row, c));
          out << buffer;
        }
        if (ref != nullptr) {
          for (int c = 0; c < 3; ++c) {
            std::snprintf(buffer, sizeof buffer, ",%.17g", errors(row, c));
            out << buffer;
          }
        }
        out << '\n';
      }
    }
    if (write_pos_) {
      const auto path = context.output_directory / (input.node + ".pos");
      std::ofstream out(path);
      if (!out) throw DataError(path.string() + ": cannot open for writing");
      std::vector<std::string> comments = {"program   : estgraph sink.position_fixes",
                                           "source    : node " + input.node + ", data set " + data.name};
      const auto model = data.attributes.find("gnss.ionosphere_model");
      if (model != data.attributes.end()) comments.push_back("ionos opt : " + model->second.as_string());
      const auto tropo = data.attributes.find("gnss.troposphere_model");
      if (tropo != data.attributes.end()) comments.push_back("tropo opt : " + tropo->second.as_string());
      comments.push_back("(lat/lon/height=WGS84/ellipsoidal, Q=5:single, time tags = receiver time tags)");
      write_rtklib_solution(out, fixes, comments);
    }
  }
}

}  // namespace estgraph::plugins
