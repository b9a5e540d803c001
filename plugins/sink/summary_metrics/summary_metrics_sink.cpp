#include "summary_metrics_sink.hpp"

#include <algorithm>
#include <iterator>

#include "estgraph/error.hpp"

namespace estgraph::plugins {

PluginManifest SummaryMetricsSink::manifest() {
  PluginManifest m;
  m.name = "sink.summary_metrics";
  m.kind = PluginKind::Sink;
  m.version = "1.0.0";
  m.description =
      "Per-chain metrics: log-likelihood, RMSE per state, mean NEES/NIS, learned theta and error";
  m.parameters.choice("estimates", "auto", {"auto", "filtered", "smoothed"},
                      "Which estimates the RMSE and NEES use: auto = smoothed when the chain "
                      "has a smoother, else filtered");
  return m;
}

SummaryMetricsSink::SummaryMetricsSink(const Parameters& params) {
  choice_ = estimation::estimate_choice(params);
}

namespace {

/// The NIS summary of one filter result, computed for the first chain that has it.
struct InnovationSummary {
  const FilterResult* filter = nullptr;
  double mean_nis = 0.0;
  double nis_per_measurement = 0.0;
};

}  // namespace

void SummaryMetricsSink::consume(const std::vector<ChainResult>& inputs, const RunContext& context,
                                 Metrics& metrics) {
  // `filter -> metrics` and `smoother -> metrics` share one filter result: its NIS (one
  // Cholesky factorization of S_t per epoch) is computed once.
  std::vector<InnovationSummary> innovations;
  for (const ChainResult& chain : inputs) {
    const std::string prefix = chain.node + ".";
    bool wrote = false;
    if (chain.filter != nullptr) {
      metrics[prefix + "log_likelihood"] = chain.filter->log_likelihood;
      wrote = true;
    }
    if (const auto estimates = estimation::select_estimates(chain, choice_)) {
      auto known = std::find_if(innovations.begin(), innovations.end(),
                                [&](const InnovationSummary& i) { return i.filter == chain.filter; });
      const bool nis_known = chain.filter != nullptr && known != innovations.end();
      const estimation::ChainStatistics stats = estimation::compute_chain_statistics(
          chain, *estimates,
          nis_known ? estimation::StatisticsParts::EstimatesOnly : estimation::StatisticsParts::All,
          estimation::EpochSeries::Omitted);
      if (stats.has_truth) {
        std::vector<std::string> names = chain.model->state_names();
        for (Eigen::Index i = 0; i < stats.rmse.size(); ++i)
          metrics[prefix + "rmse." + (static_cast<size_t>(i) < names.size()
                                          ? names[static_cast<size_t>(i)]
                                          : "x" + std::to_string(i))] = stats.rmse[i];
        metrics[prefix + "mean_nees"] = stats.mean_nees;
      }
      if (stats.has_innovations) {
        innovations.push_back({chain.filter, stats.mean_nis, stats.nis_per_measurement});
        known = std::prev(innovations.end());
      }
      if (stats.has_innovations || nis_known) {
        metrics[prefix + "mean_nis"] = known->mean_nis;
        metrics[prefix + "nis_per_measurement"] = known->nis_per_measurement;
      }
      wrote = true;
    }
    if (chain.learner != nullptr) {
      const LearnerResult& learner = *chain.learner;
      std::vector<std::string> names = learner.parameter_names;
      if (names.size() != static_cast<size_t>(learner.parameters.size()) && chain.model != nullptr)
        names = chain.model->parameter_names();
      const bool has_truth = chain.data != nullptr && chain.data->true_parameters &&
                             chain.data->true_parameters->size() == learner.parameters.size();
      for (Eigen::Index i = 0; i < learner.parameters.size(); ++i) {
        const std::string name = static_cast<size_t>(i) < names.size()
                                     ? names[static_cast<size_t>(i)]
                                     : "theta" + std::to_string(i);
        metrics[prefix + "theta." + name] = learner.parameters[i];
        if (learner.bound.standard_error.size() == learner.parameters.size())
          metrics[prefix + "theta_crlb_sigma." + name] = learner.bound.standard_error[i];
        if (has_truth)
          metrics[prefix + "theta_error." + name] =
              learner.parameters[i] - (*chain.data->true_parameters)[i];
      }
      metrics[prefix + "iterations"] = learner.iterations;
      metrics[prefix + "converged"] = learner.converged ? 1.0 : 0.0;
      wrote = true;
    }
    if (!wrote)
      context.warning("sink.summary_metrics: upstream node '" + chain.node + "' (a " +
                      plugin_kind_name(chain.kind) + ") has no results to summarize");
  }
}

}  // namespace estgraph::plugins
