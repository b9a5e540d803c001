// sink.toy_csv: writes one CSV per upstream chain and a few metrics (test plugin).
#include <cmath>
#include <cstdio>
#include <estgraph/error.hpp>
#include <estgraph/output_file.hpp>
#include <estgraph/plugin.hpp>
#include <estgraph/sink.hpp>
#include <fstream>

namespace {

std::string number(double x) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", x);
  return buffer;
}

class ToyCsvSink : public estgraph::Sink {
 public:
  static estgraph::PluginManifest manifest() {
    estgraph::PluginManifest m;
    m.name = "sink.toy_csv";
    m.kind = estgraph::PluginKind::Sink;
    m.version = "2.0.0";
    m.description = "Per-chain CSV of means and simple metrics (framework test plugin)";
    m.parameters.string("prefix", "", "Prefix of the file names")
        .path("reference", "", "Optional file that must exist (checks Path resolution)")
        .boolean("report_threads", false, "Adds metric 'threads': the RunContext::threads of each call");
    return m;
  }
  explicit ToyCsvSink(const estgraph::Parameters& p)
      : prefix_(p.string("prefix")), reference_(p.string("reference")), report_threads_(p.boolean("report_threads")) {
    if (!reference_.empty() && !std::ifstream(reference_))
      p.fail("reference", "file not found: " + reference_);
    // The prefix comes from the graph: it must not lead out of the run's folder.
    const std::string problem = estgraph::output_name_problem(prefix_ + "campaign.txt");
    if (!problem.empty()) p.fail("prefix", "'" + prefix_ + "' cannot start a file name: " + problem);
  }

  void consume(const std::vector<estgraph::ChainResult>& inputs, const estgraph::RunContext& context,
               estgraph::Metrics& metrics) override {
    if (report_threads_) metrics["threads"] = context.threads;
    for (const estgraph::ChainResult& c : inputs) {
      std::ofstream out(estgraph::output_file(context, prefix_ + c.node + ".csv"));
      if (!out) throw estgraph::Error("sink.toy_csv: cannot write in " + context.output_directory.string());
      if (c.filter != nullptr) {
        const estgraph::FilterResult& f = *c.filter;
        const auto& means = c.smoother != nullptr ? c.smoother->smoothed_mean : f.filtered_mean;
        out << "t,x0\n";
        double squared = 0;
        const auto truth = c.model->true_states();
        for (std::size_t t = 0; t < means.size(); ++t) {
          out << number(f.time[t]) << "," << number(means[t][0]) << "\n";
          if (truth) squared += std::pow(means[t][0] - (*truth)(0, static_cast<Eigen::Index>(t)), 2);
        }
        metrics[c.node + ".log_likelihood"] = f.log_likelihood;
        metrics[c.node + ".final_mean"] = means.back()[0];
        if (truth) metrics[c.node + ".rmse"] = std::sqrt(squared / static_cast<double>(means.size()));
      } else if (c.data != nullptr) {
        out << "t,y0\n";
        double sum = 0;
        int count = 0;
        for (const auto& e : c.data->epochs)
          if (e.y.size() > 0) {
            out << number(e.time) << "," << number(e.y[0]) << "\n";
            sum += e.y[0];
            ++count;
          }
        metrics[c.node + ".mean_y"] = count ? sum / count : std::nan("");
        metrics[c.node + ".epochs"] = c.data->epoch_count();
      }
      if (c.learner != nullptr) {
        metrics[c.node + ".theta0"] = c.learner->parameters[0];
        metrics[c.node + ".iterations"] = c.learner->iterations;
        // The host must hand over its model at Θ̂ and the filter re-run there.
        metrics[c.node + ".model_at_theta_hat"] = c.model->parameters().isApprox(c.learner->parameters) ? 1.0 : 0.0;
      }
    }
  }

  void summarize(const estgraph::CampaignSummary& summary, const estgraph::RunContext& context) override {
    std::ofstream out(estgraph::output_file(context, prefix_ + "campaign.txt"));
    out << "runs " << summary.runs.size() << "\n";
    for (std::size_t i = 0; i < summary.runs.size(); ++i)
      out << i << " " << summary.labels[i] << " " << summary.runs[i].size() << "\n";
  }

 private:
  std::string prefix_, reference_;
  bool report_threads_ = false;
};

}  // namespace

ESTGRAPH_PLUGIN(ToyCsvSink)
