#include "navigation_solution_sink.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "estgraph/error.hpp"
#include "estgraph/gnuplot_figure.hpp"
#include "estgraph/navigation/earth_model.hpp"
#include "estgraph/navigation/ins_solution_model.hpp"
#include "estgraph/navigation/rtklib_solution_file.hpp"
#include "estgraph/output_file.hpp"

namespace estgraph::plugins {

namespace nav = estgraph::navigation;

namespace {

constexpr const char* kPlugin = "sink.navigation_solution";

std::string number(double x, int digits = 10) {
  if (!std::isfinite(x)) return "nan";
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, x);
  return buffer;
}

void write_text(const std::filesystem::path& path, const std::string& text, const std::string& me) {
  std::ofstream out(path, std::ios::trunc);
  out << text;
  if (!out) throw Error(me + ": cannot write " + path.string());
}

struct Sample {
  double time = 0.0;
  nav::GeodeticPosition position;
  Eigen::Vector3d sigma_neu = Eigen::Vector3d::Zero();
  int quality = 1, rows = 0;
};

std::string kml_coordinates(const std::vector<nav::GeodeticPosition>& track) {
  std::ostringstream s;
  char buffer[96];
  for (const nav::GeodeticPosition& p : track) {
    std::snprintf(buffer, sizeof buffer, "%.9f,%.9f,%.3f\n", p.longitude * 180.0 / M_PI, p.latitude * 180.0 / M_PI,
                  p.height);
    s << buffer;
  }
  return s.str();
}

std::string kml_placemark(const std::string& name, const std::string& style,
                          const std::vector<nav::GeodeticPosition>& track) {
  return "  <Placemark>\n    <name>" + name + "</name>\n    <styleUrl>#" + style +
         "</styleUrl>\n    <LineString>\n      <tessellate>1</tessellate>\n      <altitudeMode>clampToGround</altitudeMode>\n"
         "      <coordinates>\n" + kml_coordinates(track) + "      </coordinates>\n    </LineString>\n  </Placemark>\n";
}

// Node names go into XML text: escape the five special characters.
std::string xml_escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace

PluginManifest NavigationSolutionSink::manifest() {
  PluginManifest m;
  m.name = kPlugin;
  m.kind = PluginKind::Sink;
  m.version = "1.0.0";
  m.description =
      "The INS/GNSS solution of INS error-state chains (nominal INS + estimated error) as an RTKLIB .pos file, a KML "
      "track and a PNG of the track against the reference; learner chains also Theta-hat with CRLB sigmas";
  m.parameters
      .choice("estimate", "automatic", {"automatic", "filtered", "smoothed"},
              "Which error-state estimate corrects the INS (automatic: smoothed when the chain has a smoother)")
      .choice("point", "antenna", {"antenna", "imu"},
              "Position of the antenna (comparable with the GNSS reference) or of the IMU")
      .boolean("figure", true, "Draw <chain>_track.png (needs gnuplot)");
  return m;
}

NavigationSolutionSink::NavigationSolutionSink(const Parameters& params) {
  estimate_ = params.string("estimate");
  antenna_ = params.string("point") == "antenna";
  figure_ = params.boolean("figure");
}

void NavigationSolutionSink::consume(const std::vector<ChainResult>& inputs, const RunContext& context,
                                     Metrics& metrics) {
  const std::string me = std::string(kPlugin) + " (node '" + context.node + "')";
  const nav::EarthModel& earth = nav::EarthModel::wgs84();
  for (const ChainResult& chain : inputs) {
    const std::string what = me + ", input '" + chain.node + "'";
    if (chain.model == nullptr || chain.filter == nullptr)
      throw DataError(what + ": no filter result on this chain (connect a filter, smoother or learner)");
    const auto* ins = dynamic_cast<const nav::InsSolutionModel*>(chain.model);
    if (ins == nullptr)
      throw CapabilityError(what + ": its model is not an INS error-state model (navigation::InsSolutionModel, "
                            "e.g. model.loose_ins_gps)");
    const DataSet& data = chain.data != nullptr ? *chain.data : chain.model->data();
    auto week_attribute = data.attributes.find("gnss.week");
    if (week_attribute == data.attributes.end())
      throw DataError(what + ": the data set has no attribute gnss.week (the GPST week of its times; "
                      "source.ins_gnss_files writes it)");
    const int week = static_cast<int>(week_attribute->second.as_integer());
    const bool smoothed = estimate_ == "smoothed" || (estimate_ == "automatic" && chain.smoother != nullptr);
    if (smoothed && chain.smoother == nullptr)
      throw ConfigError(what + ": estimate: smoothed, but the chain has no smoother (use filtered or automatic)");
    const EpochVectors& means = smoothed ? chain.smoother->smoothed_mean : chain.filter->filtered_mean;
    const EpochMatrices& covariances =
        smoothed ? chain.smoother->smoothed_covariance : chain.filter->filtered_covariance;
    const std::vector<nav::NavigationState>& nominal = ins->ins_solution();
    const int T = chain.model->epoch_count();
    if (static_cast<int>(means.size()) != T + 1 || static_cast<int>(nominal.size()) != T + 1)
      throw DataError(what + ": the estimates have " + std::to_string(means.size()) + " epochs, the model " +
                      std::to_string(T + 1));
    const Eigen::Vector3d lever = antenna_ ? ins->antenna_lever_arm() : Eigen::Vector3d::Zero();

    std::vector<nav::PositionFix> fixes;
    std::vector<nav::GeodeticPosition> track;
    for (int t = 0; t <= T; ++t) {
      const std::size_t k = static_cast<std::size_t>(t);
      const nav::NavigationState state = nav::corrected_ins_state(nominal[k], means[k]);
      nav::PositionFix fix;
      fix.time = nav::GpsTime(week, chain.model->epoch_time(t));
      fix.r_e = nav::antenna_position_ecef(state, lever, earth);
      const Eigen::Matrix3d P = nav::position_covariance_ned(state, covariances[k], earth);
      fix.sigma = P.diagonal().cwiseMax(0.0).cwiseSqrt();
      const int rows = t == 0 ? 0 : chain.model->measurement_dimension(t);
      fix.quality = rows > 0 ? 1 : 2;
      fix.satellites = rows;
      fixes.push_back(fix);
      track.push_back(earth.ecef_to_geodetic(fix.r_e));
    }
    {
      std::ostringstream pos;
      nav::write_rtklib_solution(
          pos, fixes,
          {"estgraph " + std::string(kPlugin) + ": chain '" + chain.node + "', " + (smoothed ? "smoothed" : "filtered") +
               " INS error state, position of the " + (antenna_ ? "antenna" : "IMU"),
           "Q: 1 = epoch with a measurement, 2 = INS coasting; ns = rows of the measurement used; sd from the "
           "error-state covariance"});
      write_text(output_file(context, chain.node + "_solution.pos"), pos.str(), me);
    }
    // Reference track of the data set (all fixes, every quality) when it has one.
    std::vector<nav::GeodeticPosition> reference;
    auto series = data.series.find("gnss.solution");
    if (series != data.series.end() && series->second.has_column("latitude[deg]") &&
        series->second.has_column("longitude[deg]") && series->second.has_column("height[m]")) {
      const Table& table = series->second;
      for (Eigen::Index i = 0; i < table.rows(); ++i)
        reference.push_back({table.data(i, table.column_index("latitude[deg]")) * M_PI / 180.0,
                             table.data(i, table.column_index("longitude[deg]")) * M_PI / 180.0,
                             table.data(i, table.column_index("height[m]"))});
    }
    {
      std::string kml =
          "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<kml xmlns=\"http://www.opengis.net/kml/2.2\">\n<Document>\n"
          "  <name>" + xml_escape(chain.node) + "</name>\n"
          "  <Style id=\"solution\"><LineStyle><color>ff0000ff</color><width>2</width></LineStyle></Style>\n"
          "  <Style id=\"reference\"><LineStyle><color>ffffff00</color><width>1</width></LineStyle></Style>\n";
      kml += kml_placemark(xml_escape(chain.node) + " (estgraph)", "solution", track);
      if (!reference.empty()) kml += kml_placemark("reference (gnss.solution)", "reference", reference);
      kml += "</Document>\n</kml>\n";
      write_text(output_file(context, chain.node + "_solution.kml"), kml, me);
    }
    if (figure_) {
      // East/north metres from the first epoch, for the solution and the reference.
      const nav::GeodeticPosition& origin = track.front();
      const double r_north = earth.meridian_radius(origin.latitude) + origin.height;
      const double r_east = (earth.prime_vertical_radius(origin.latitude) + origin.height) * std::cos(origin.latitude);
      std::ostringstream dat;
      const auto block = [&](const std::vector<nav::GeodeticPosition>& points) {
        for (const nav::GeodeticPosition& p : points)
          dat << number((p.longitude - origin.longitude) * r_east) << " "
              << number((p.latitude - origin.latitude) * r_north) << "\n";
        dat << "\n\n";
      };
      block(track);
      block(reference);
      const std::string data_name = chain.node + "_track.dat";
      write_text(output_file(context, data_name), dat.str(), me);
      std::string commands =
          "set title 'drive track: " + chain.node + " (estgraph) against the reference' noenhanced\n"
          "set xlabel 'east [m]'\nset ylabel 'north [m]'\nset size ratio -1\nset grid\nset key top left\n"
          "plot ";
      if (!reference.empty())
        commands += "'" + data_name + "' index 1 with points pt 7 ps 0.6 lc rgb '#9ecae1' title 'reference (gnss.solution)', ";
      commands += "'" + data_name + "' index 0 with lines lw 1 lc rgb '#d62728' title 'estgraph solution'";
      commands += "\n";
      const std::string problem = draw_gnuplot_figure(output_file(context, chain.node + "_track.png"), commands);
      if (!problem.empty()) context.warning(me + ": no " + chain.node + "_track.png: " + problem);
    }
    if (chain.learner != nullptr) {
      const LearnerResult& r = *chain.learner;
      const Eigen::Index p = r.parameters.size();
      std::ostringstream md, csv;
      md << "| parameter | Θ̂ | CRLB σ |\n|---|---|---|\n";
      csv << "parameter,theta,crlb_sigma\n";
      for (Eigen::Index i = 0; i < p; ++i) {
        const std::string name = static_cast<Eigen::Index>(r.parameter_names.size()) == p
                                     ? r.parameter_names[static_cast<std::size_t>(i)]
                                     : "theta" + std::to_string(i);
        const double sigma = r.bound.standard_error.size() == p ? r.bound.standard_error(i) : NAN;
        md << "| " << name << " | " << number(r.parameters(i), 5) << " | " << number(sigma, 2) << " |\n";
        csv << name << "," << number(r.parameters(i)) << "," << number(sigma) << "\n";
      }
      write_text(output_file(context, chain.node + "_theta.md"), md.str(), me);
      write_text(output_file(context, chain.node + "_theta.csv"), csv.str(), me);
    }
    metrics[chain.node + ".solution_epochs"] = static_cast<double>(fixes.size());
  }
}

}  // namespace estgraph::plugins
