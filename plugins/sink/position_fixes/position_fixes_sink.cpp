#include "position_fixes_sink.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>

#include "estgraph/error.hpp"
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
    if (input.data == nullptr || input.data->series.find("gnss.spp") == input.data->series.end()) {
      throw ConfigError("sink.position_fixes: upstream node '" + input.node +
                        "' has no data set with series 'gnss.spp' (connect a source.gnss_spp node)");
    }
    const DataSet& data = *input.data;
    const Table& table = data.series.at("gnss.spp");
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
    }
    metrics[prefix + "epochs"] = static_cast<double>(table.rows());
    metrics[prefix + "fixes"] = static_cast<double>(fixes.size());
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
