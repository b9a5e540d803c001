#include "estimates_csv_sink.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>

#include "estgraph/error.hpp"

namespace estgraph::plugins {

PluginManifest EstimatesCsvSink::manifest() {
  PluginManifest m;
  m.name = "sink.estimates_csv";
  m.kind = PluginKind::Sink;
  m.version = "1.0.0";
  m.description =
      "Writes <node>_estimates.csv per upstream chain: means, sigmas, truth, NEES, NIS per epoch";
  m.parameters.choice("estimates", "auto", {"auto", "filtered", "smoothed"},
                      "Which estimates to write: auto = smoothed when the chain has a smoother, "
                      "else filtered");
  return m;
}

EstimatesCsvSink::EstimatesCsvSink(const Parameters& params) {
  choice_ = estimation::estimate_choice(params);
}

namespace {

struct FileCloser {
  void operator()(std::FILE* file) const { std::fclose(file); }
};

void write_number(std::FILE* file, double value) {
  if (std::isnan(value)) std::fputs("nan", file);
  else std::fprintf(file, "%.17g", value);
}

}  // namespace

void EstimatesCsvSink::consume(const std::vector<ChainResult>& inputs, const RunContext& context,
                               Metrics&) {
  for (const ChainResult& chain : inputs) {
    const std::optional<estimation::EstimateSeries> estimates =
        estimation::select_estimates(chain, choice_);
    if (!estimates) {
      context.warning("sink.estimates_csv: upstream node '" + chain.node + "' (a " +
                      plugin_kind_name(chain.kind) + ") has no " +
                      (choice_ == estimation::EstimateChoice::Smoothed ? "smoothed " : "") +
                      "estimates; nothing written for it");
      continue;
    }
    const estimation::ChainStatistics stats = estimation::compute_chain_statistics(chain, *estimates);
    const auto& mean = *estimates->mean;
    const auto& covariance = *estimates->covariance;
    const Eigen::Index n = mean.empty() ? 0 : mean[0].size();
    std::vector<std::string> names;
    if (chain.model != nullptr && chain.model->state_dimension() == n)
      names = chain.model->state_names();
    for (Eigen::Index i = static_cast<Eigen::Index>(names.size()); i < n; ++i)
      names.push_back("x" + std::to_string(i));
    std::optional<Eigen::MatrixXd> truth;
    if (stats.has_truth) truth = chain.model->true_states();

    const std::filesystem::path path = context.output_directory / (chain.node + "_estimates.csv");
    std::unique_ptr<std::FILE, FileCloser> file(std::fopen(path.c_str(), "w"));
    if (!file)
      throw DataError(node_label("sink.estimates_csv", context.node) + ": cannot write " +
                      path.string() + ": " + std::strerror(errno));
    std::FILE* out = file.get();
    std::fputs("time[s]", out);
    for (const auto& name : names) std::fprintf(out, ",%s", name.c_str());
    for (const auto& name : names) std::fprintf(out, ",sigma_%s", name.c_str());
    if (stats.has_truth) {
      for (const auto& name : names) std::fprintf(out, ",true_%s", name.c_str());
      std::fputs(",nees", out);
    }
    if (stats.has_innovations) std::fputs(",measurements,nis", out);
    std::fputc('\n', out);
    for (size_t t = 0; t < mean.size(); ++t) {
      write_number(out, stats.time[t]);
      for (Eigen::Index i = 0; i < n; ++i) {
        std::fputc(',', out);
        write_number(out, mean[t][i]);
      }
      for (Eigen::Index i = 0; i < n; ++i) {
        std::fputc(',', out);
        write_number(out, std::sqrt(covariance[t](i, i)));
      }
      if (stats.has_truth) {
        for (Eigen::Index i = 0; i < n; ++i) {
          std::fputc(',', out);
          write_number(out, (*truth)(i, static_cast<Eigen::Index>(t)));
        }
        std::fputc(',', out);
        write_number(out, stats.nees[t]);
      }
      if (stats.has_innovations) {
        std::fprintf(out, ",%d,", stats.measurement_count[t]);
        write_number(out, stats.nis[t]);
      }
      std::fputc('\n', out);
    }
    if (std::ferror(out) || std::fflush(out) != 0)
      throw DataError(node_label("sink.estimates_csv", context.node) + ": error while writing " +
                      path.string() + ": " + std::strerror(errno));
  }
}

}  // namespace estgraph::plugins
