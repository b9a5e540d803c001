#include "ins_gnss_files_source.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "estgraph/error.hpp"
#include "estgraph/navigation/initial_alignment_parameters.hpp"
#include "estgraph/navigation/earth_model.hpp"
#include "estgraph/navigation/ins_data_set.hpp"
#include "estgraph/navigation/rtklib_solution_file.hpp"

namespace estgraph::plugins {

namespace nav = estgraph::navigation;

PluginManifest InsGnssFilesSource::manifest() {
  PluginManifest m;
  m.name = "source.ins_gnss_files";
  m.kind = PluginKind::Source;
  m.version = "1.0.0";
  m.description =
      "Real IMU log (text/CSV, declared layout/units/kind, time tag, mounting) + RTKLIB .pos positions in one "
      "INS data set, GPST-aligned, with the initial alignment from the data";
  ParameterSchema& s = m.parameters;
  nav::add_imu_recording_parameters(s);
  s.required("gnss_solution", ParameterType::InputFile, "", "RTKLIB .pos solution file (lat/lon/height or ECEF)")
      .vector("gnss_quality", Eigen::VectorXd::Constant(1, 1.0), "",
              "RTKLIB quality flags Q accepted as fixes (1 fix, 2 float, 5 single, ...)");
  nav::add_alignment_parameters(s);
  return m;
}

InsGnssFilesSource::InsGnssFilesSource(const Parameters& params) : gnss_path_(params.string("gnss_solution")) {
  imu_ = nav::imu_recording_options(params);
  const Eigen::VectorXd quality = params.vector("gnss_quality");
  if (quality.size() == 0) params.fail("gnss_quality", "must list at least one quality flag");
  for (Eigen::Index i = 0; i < quality.size(); ++i) {
    if (quality(i) != std::floor(quality(i)) || quality(i) < 1 || quality(i) > 7)
      params.fail("gnss_quality", "flags are integers 1..7 (RTKLIB Q)");
    quality_.push_back(static_cast<int>(quality(i)));
  }
  const nav::AlignmentParameters alignment = nav::alignment_parameters(params);
  alignment_ = alignment.options;
  static_interval_relative_ = alignment.static_interval_after_start;
}

DataSetPtr InsGnssFilesSource::generate(const RunContext& context) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!cached_) {
    warnings_.clear();
    const nav::RtklibSolution solution = nav::read_rtklib_solution(gnss_path_);
    if (solution.fixes.empty()) throw DataError(gnss_path_ + ": the solution file has no positions");
    const int week = solution.fixes.front().time.week();
    const nav::GpsTime week_start(week, 0.0);
    const nav::ImuRecording imu = nav::read_imu_recording(imu_, week);
    warnings_ = imu.warnings;
    const nav::ImuSeries& series = imu.file.series;
    const double t_first = series.time.front(), t_last = series.time.back();

    auto data = std::make_shared<DataSet>();
    data->name = imu_.path;
    data->time_scale = "GPST seconds of week";
    data->attributes["gnss.week"] = Value::integer(week);
    data->attributes["gnss.solution_file"] = Value::string(gnss_path_);
    data->attributes["gnss.lever_arm"] = Value::from_vector(alignment_.lever_arm);
    imu.write_to(*data);
    data->attributes["imu.mounting_rpy_deg"] = Value::from_vector(imu_.mounting_rpy_deg + imu_.misalignment_rpy_deg);
    data->attributes["imu.time_offset"] = Value::real(imu_.time_offset);

    const nav::EarthModel& earth = nav::EarthModel::wgs84();
    std::vector<nav::AlignmentFix> alignment_fixes;
    std::vector<Eigen::VectorXd> rows;
    int dropped_by_quality = 0;
    data->initial_time = t_first;
    for (const nav::PositionFix& fix : solution.fixes) {
      const double t = fix.time - week_start;
      if (t < t_first - 1.0 || t > t_last) continue;
      const nav::GeodeticPosition p = earth.ecef_to_geodetic(fix.r_e);
      Eigen::VectorXd row(15);
      row << t, fix.r_e, p.latitude * 180.0 / M_PI, p.longitude * 180.0 / M_PI, p.height, fix.quality,
          fix.satellites, fix.sigma, fix.v_neu;
      rows.push_back(row);
      const bool accepted = std::find(quality_.begin(), quality_.end(), fix.quality) != quality_.end();
      if (!accepted) {
        ++dropped_by_quality;
        continue;
      }
      if (!fix.sigma.allFinite() || !(fix.sigma.array() > 0.0).all()) {
        throw DataError(gnss_path_ + ": the fix at " + fix.time.str() +
                        " has no positive sdn/sde/sdu (the loose model needs the position sigma)");
      }
      nav::AlignmentFix a;
      a.time = t;
      a.r_e = fix.r_e;
      a.sigma_neu = fix.sigma;
      alignment_fixes.push_back(a);
      if (t <= t_first) continue;
      MeasurementEpoch epoch;
      epoch.time = t;
      epoch.y = fix.r_e;
      epoch.ids = {0, 1, 2};
      const Eigen::Matrix3d C_n_e = earth.C_n_e(p.latitude, p.longitude);
      const Eigen::Vector3d variance_ned = fix.sigma.cwiseProduct(fix.sigma);
      epoch.auxiliary = C_n_e * variance_ned.asDiagonal() * C_n_e.transpose();
      data->epochs.push_back(std::move(epoch));
    }
    if (data->epochs.empty()) {
      std::ostringstream message;
      message.precision(12);
      message << gnss_path_ << ": no fix with an accepted quality flag inside the IMU span [" << t_first << ", "
              << t_last << "] s of week " << week << " (is the IMU time mapping right?)";
      throw DataError(message.str());
    }
    Eigen::MatrixXd table(static_cast<Eigen::Index>(rows.size()), 15);
    for (std::size_t i = 0; i < rows.size(); ++i) table.row(static_cast<Eigen::Index>(i)) = rows[i].transpose();
    data->series["gnss.solution"] =
        Table({"t[s]", "x[m]", "y[m]", "z[m]", "latitude[deg]", "longitude[deg]", "height[m]", "Q", "ns", "sdn[m]",
               "sde[m]", "sdu[m]", "vn[m/s]", "ve[m/s]", "vu[m/s]"},
              std::move(table));
    if (dropped_by_quality > 0) {
      warnings_.push_back(gnss_path_ + ": " + std::to_string(dropped_by_quality) +
                          " solutions inside the IMU span dropped by the quality filter (gnss_quality)");
    }

    nav::AlignmentOptions options = alignment_;
    if (static_interval_relative_)
      options.static_interval =
          std::make_pair(t_first + static_interval_relative_->first, t_first + static_interval_relative_->second);
    const nav::InitialAlignment aligned = nav::align_from_data(series, alignment_fixes, options, earth);
    nav::ins_data::write_initial_state(*data, aligned.state);
    data->attributes["initial.error_sigma.position"] = Value::from_vector(aligned.position_sigma);
    data->attributes["initial.error_sigma.velocity"] = Value::from_vector(aligned.velocity_sigma);
    data->attributes["initial.error_sigma.attitude"] = Value::from_vector(aligned.attitude_sigma);
    data->attributes["alignment.summary"] = Value::string(aligned.summary);
    data->attributes["alignment.gyro_bias"] = Value::from_vector(aligned.gyro_bias);
    data->attributes["alignment.static_interval"] =
        Value::from_vector(Eigen::Vector2d(aligned.static_start, aligned.static_end));
    fixes_used_ = data->epoch_count();
    cached_ = data;
  }
  for (const std::string& w : warnings_) context.warning(w);
  context.count("gnss_fixes", fixes_used_);
  return cached_;
}

}  // namespace estgraph::plugins
