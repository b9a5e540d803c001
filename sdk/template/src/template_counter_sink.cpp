#include "template_counter_sink.hpp"

#include <cstdio>
#include <estgraph/error.hpp>
#include <estgraph/output_file.hpp>
#include <fstream>

namespace estgraph_template {

estgraph::PluginManifest TemplateCounterSink::manifest() {
  estgraph::PluginManifest m;
  m.name = "sink.template_counter";
  m.kind = estgraph::PluginKind::Sink;
  m.version = "1.0.0";
  m.description = "Counts epochs and measurements per chain (estgraph plugin template)";
  m.parameters.string("file_suffix", "_counts.csv", "Suffix of the per-chain CSV file name")
      .boolean("write_files", true, "Write the per-epoch CSV files (metrics are reported either way)");
  return m;
}

TemplateCounterSink::TemplateCounterSink(const estgraph::Parameters& parameters)
    : file_suffix_(parameters.string("file_suffix")), write_files_(parameters.boolean("write_files")) {
  // A plugin's own checks: Parameters::fail names the graph file, line and column.
  if (file_suffix_.find('/') != std::string::npos)
    parameters.fail("file_suffix", "must be a file name suffix without '/', got '" + file_suffix_ + "'");
}

void TemplateCounterSink::consume(const std::vector<estgraph::ChainResult>& inputs,
                                  const estgraph::RunContext& context, estgraph::Metrics& metrics) {
  for (const estgraph::ChainResult& chain : inputs) {
    if (chain.data == nullptr)
      throw estgraph::ConfigError("sink.template_counter: input '" + chain.node + "' carries no data set");
    const estgraph::DataSet& data = *chain.data;
    long measurements = 0;
    for (const estgraph::MeasurementEpoch& epoch : data.epochs) measurements += static_cast<long>(epoch.y.size());
    metrics[chain.node + ".epochs"] = data.epoch_count();
    metrics[chain.node + ".measurements"] = static_cast<double>(measurements);
    if (chain.filter != nullptr) metrics[chain.node + ".log_likelihood"] = chain.filter->log_likelihood;
    if (measurements == 0) context.warning("input '" + chain.node + "' has no measurements");
    if (!write_files_) continue;
    // output_file() refuses a name (or a planted link) that would lead out of the run's folder.
    const auto path = estgraph::output_file(context, chain.node + file_suffix_);
    std::ofstream out(path);
    out << "epoch,time[s],measurements\n";
    char line[96];
    for (int t = 1; t <= data.epoch_count(); ++t) {
      std::snprintf(line, sizeof line, "%d,%.17g,%d\n", t, data.epoch(t).time, static_cast<int>(data.epoch(t).y.size()));
      out << line;
    }
    if (!out) throw estgraph::Error("sink.template_counter: cannot write " + path.string());
  }
}

void TemplateCounterSink::summarize(const estgraph::CampaignSummary& summary, const estgraph::RunContext& context) {
  // Called once after all runs with every run's metrics (as this sink reported them).
  std::ofstream out(estgraph::output_file(context, "counter_campaign.csv"));
  out << "run,label,metric,value\n";
  for (std::size_t run = 0; run < summary.runs.size(); ++run)
    for (const auto& [name, value] : summary.runs[run])
      out << run << "," << summary.labels[run] << "," << name << "," << value << "\n";
}

}  // namespace estgraph_template
