#include "estimates_csv_sink.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>

#include "estgraph/error.hpp"
#include "estgraph/shortest_decimal.hpp"

namespace estgraph::plugins {

PluginManifest EstimatesCsvSink::manifest() {
  PluginManifest m;
  m.name = "sink.estimates_csv";
  m.kind = PluginKind::Sink;
  m.version = "1.1.0";  // 1.1: numbers in the shortest round-trip form (was %.17g)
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

/// One row of the file, formatted in memory and written with one fwrite: numbers in the
/// shortest decimal form that reads back to the same double (write_shortest_decimal, the text
/// of std::to_chars: exact like "%.17g", fewer digits, under half its instructions), NaN as
/// "nan".
class Row {
 public:
  void number(double value) {
    if (std::isnan(value)) return text("nan");  // to_chars would write "-nan" for a negative NaN
    used_ = static_cast<std::size_t>(write_shortest_decimal(buffer_ + used_, value) - buffer_);
  }
  void integer(int value) {
    const std::to_chars_result r = std::to_chars(buffer_ + used_, buffer_ + sizeof buffer_, value);
    used_ = static_cast<std::size_t>(r.ptr - buffer_);
  }
  void character(char c) { buffer_[used_++] = c; }
  void text(const char* s) {
    const std::size_t n = std::strlen(s);
    std::memcpy(buffer_ + used_, s, n);
    used_ += n;
  }
  /// Less room left than a separator, one more number and a short text need.
  bool full() const { return sizeof buffer_ - used_ < kShortestDecimalBytes + 32; }
  void write(std::FILE* file) {
    std::fwrite(buffer_, 1, used_, file);
    used_ = 0;
  }

 private:
  char buffer_[4096];
  std::size_t used_ = 0;
};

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
    const Eigen::MatrixXd* truth = stats.has_truth ? chain.model->true_states() : nullptr;

    const std::filesystem::path path = context.output_directory / (chain.node + "_estimates.csv");
    std::unique_ptr<std::FILE, FileCloser> file(std::fopen(path.c_str(), "w"));
    if (!file)
      throw DataError(node_label("sink.estimates_csv", context.node) + ": cannot write " +
                      path.string() + ": " + std::strerror(errno));
    std::FILE* out = file.get();
    std::setvbuf(out, nullptr, _IOFBF, 1 << 20);  // few write calls for a long file
    std::fputs("time[s]", out);
    for (const auto& name : names) std::fprintf(out, ",%s", name.c_str());
    for (const auto& name : names) std::fprintf(out, ",sigma_%s", name.c_str());
    if (stats.has_truth) {
      for (const auto& name : names) std::fprintf(out, ",true_%s", name.c_str());
      std::fputs(",nees", out);
    }
    if (stats.has_innovations) std::fputs(",measurements,nis", out);
    std::fputc('\n', out);
    Row row;
    const auto number = [&](double value) {
      if (row.full()) row.write(out);  // a row of a very wide state: written in pieces
      row.character(',');
      row.number(value);
    };
    for (size_t t = 0; t < mean.size(); ++t) {
      row.number(stats.time[t]);
      const auto x = mean[t];
      const auto P = covariance[t];
      for (Eigen::Index i = 0; i < n; ++i) number(x[i]);
      for (Eigen::Index i = 0; i < n; ++i) number(std::sqrt(P(i, i)));
      if (stats.has_truth) {
        for (Eigen::Index i = 0; i < n; ++i) number((*truth)(i, static_cast<Eigen::Index>(t)));
        number(stats.nees[t]);
      }
      if (stats.has_innovations) {
        row.character(',');
        row.integer(stats.measurement_count[t]);
        number(stats.nis[t]);
      }
      row.character('\n');
      row.write(out);
    }
    if (std::ferror(out) || std::fflush(out) != 0)
      throw DataError(node_label("sink.estimates_csv", context.node) + ": error while writing " +
                      path.string() + ": " + std::strerror(errno));
  }
}

}  // namespace estgraph::plugins
