#include "estgraph/framework/experiment_runner.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <exception>
#include <fstream>
#include <map>
#include <mutex>
#include <numeric>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include "estgraph/filter.hpp"
#include "estgraph/learner.hpp"
#include "estgraph/model.hpp"
#include "estgraph/phase_timer.hpp"
#include "estgraph/random.hpp"
#include "estgraph/sink.hpp"
#include "estgraph/smoother.hpp"
#include "estgraph/source.hpp"
#include "estgraph/version.hpp"
#include "estgraph/framework/campaign_distribution.hpp"
#include "estgraph/framework/plugin_message.hpp"
#include "estgraph/framework/first_touch_ahead.hpp"
#include "estgraph/framework/isolated_run.hpp"
#include "estgraph/framework/mpi_launch.hpp"
#include "estgraph/framework/run_journal.hpp"
#include "estgraph/framework/yaml_difference.hpp"
#include "estgraph/framework/progress_display.hpp"
#include "estgraph/framework/results_folder.hpp"
#include "estgraph/framework/run_outcome_codec.hpp"
#include "estgraph/framework/run_heap.hpp"
#include "estgraph/framework/run_reporter.hpp"
#include "estgraph/framework/staged_results_folder.hpp"
#include "estgraph/framework/usable_cpus.hpp"
#include "estgraph/framework/yaml_writer.hpp"

namespace estgraph::framework {

namespace fs = std::filesystem;

RunError::RunError(const std::string& message, int run, std::string node)
    : Error(message), run_(run), node_(std::move(node)) {}
RunError::~RunError() = default;

std::uint64_t run_seed(std::uint64_t master_seed, int run) {
  return Random::derive(master_seed, static_cast<std::uint64_t>(run));
}
std::uint64_t node_seed(std::uint64_t seed_of_run, const std::string& node) {
  return Random::derive(seed_of_run, Random::hash(node.c_str()));
}

namespace {

/// A graph may come from anyone: the folder it names for its results (outputs.directory, or
/// results/<name>) must stay below the working directory. Only the command line's --out (the
/// user's own choice) may name any folder.
void check_graph_output_directory(const Graph& graph, Diagnostics& diagnostics) {
  const std::string& directory = graph.output_directory;
  const bool written = graph.output_location.line > 0;
  const SourceLocation where = written ? graph.output_location : SourceLocation{graph.file, 0, 0};
  const std::string what = written ? "outputs.directory '" + directory + "'"
                                   : "the default results folder '" + directory + "' (results/<name>)";
  std::string problem;
  if (directory.empty()) problem = "is empty";
  else if (fs::path(directory).is_absolute()) problem = "is an absolute path";
  else
    for (const fs::path& component : fs::path(directory))
      if (component == "..") problem = "has a '..' component";
  if (!problem.empty())
    diagnostics.error(where, what + " " + problem +
                                 ": a graph may only name a results folder below the working directory; write a "
                                 "relative path without '..' (e.g. results/" + graph.name + ")");
}

ValidatedGraph validate_read_graph(Graph graph, Diagnostics& diagnostics, const fs::path& file,
                                   const std::vector<std::string>& sets, const std::vector<fs::path>& plugin_paths,
                                   std::vector<std::string>* warnings) {
  if (!diagnostics.has_errors()) check_graph_output_directory(graph, diagnostics);  // else the graph may be half read
  if (diagnostics.has_errors()) throw GraphError(diagnostics, file.string());
  // Malformed --set arguments are reported together with everything validation finds.
  std::vector<ParameterOverride> overrides = parse_overrides(sets, diagnostics);
  PluginRegistry registry(plugin_search_path(graph.plugin_paths, plugin_paths));
  std::optional<ValidatedGraph> validated = validate_graph(std::move(graph), registry, overrides, diagnostics);
  if (!validated || diagnostics.has_errors()) throw GraphError(diagnostics, file.string());
  if (warnings != nullptr)
    for (const Diagnostic& d : diagnostics.all())
      if (d.severity == Diagnostic::Severity::Warning) warnings->push_back(d.str());
  return std::move(*validated);
}

}  // namespace

ValidatedGraph load_graph(const fs::path& file, const std::vector<std::string>& sets,
                          const std::vector<fs::path>& plugin_paths, std::vector<std::string>* warnings) {
  Diagnostics diagnostics;
  Graph graph = read_graph_file(file, diagnostics);
  return validate_read_graph(std::move(graph), diagnostics, file, sets, plugin_paths, warnings);
}

ValidatedGraph load_graph_text(const std::string& text, const fs::path& file, const std::vector<std::string>& sets,
                               const std::vector<fs::path>& plugin_paths, std::vector<std::string>* warnings) {
  Diagnostics diagnostics;
  Graph graph = read_graph_text(text, file.string(), fs::absolute(file).parent_path(), diagnostics);
  return validate_read_graph(std::move(graph), diagnostics, file, sets, plugin_paths, warnings);
}

namespace {

/// The result contracts of filter.hpp / smoother.hpp: T+1 entries, entry 0 the prior. Checked
/// after every pass so that a plugin breaking them fails here, named, and not in a sink.
void check_filter_result(const Model& model, const FilterResult& r) {
  const std::size_t expected = static_cast<std::size_t>(model.epoch_count() + 1);
  const std::pair<const char*, std::size_t> sizes[] = {
      {"time", r.time.size()},
      {"filtered_mean", r.filtered_mean.size()},
      {"filtered_covariance", r.filtered_covariance.size()},
      {"predicted_mean", r.predicted_mean.size()},
      {"predicted_covariance", r.predicted_covariance.size()}};
  for (const auto& [name, size] : sizes)
    if (size != expected)
      throw PluginError("the filter returned " + std::to_string(size) + " entries in " + name + ", expected T+1 = " +
                        std::to_string(expected) + " (FilterResult contract, filter.hpp)");
}

void check_smoother_result(const Model& model, const SmootherResult& r) {
  const std::size_t expected = static_cast<std::size_t>(model.epoch_count() + 1);
  if (r.smoothed_mean.size() != expected || r.smoothed_covariance.size() != expected)
    throw PluginError("the smoother returned " + std::to_string(r.smoothed_mean.size()) + " smoothed means and " +
                      std::to_string(r.smoothed_covariance.size()) + " covariances, expected T+1 = " +
                      std::to_string(expected) + " (SmootherResult contract, smoother.hpp)");
}

/// Everything one node produced in one run. Results live here for the whole run so that
/// sinks receive pointers, not copies. A worker thread keeps its NodeOutputs from run to run:
/// the filter and smoother results keep their per-epoch storage, which resize_for() then
/// finds sized (learners reuse a result across E-steps the same way), so a run allocates and
/// frees no per-epoch storage after the first.
struct NodeOutput {
  /// Drops what belongs to the previous run (its data set, model and learner objects).
  void start_run() {
    executed = false;
    data.reset();
    model.reset();
    learner = LearnerResult{};
    learner_model.reset();
    chain = ChainResult{};
  }

  bool executed = false;
  DataSetPtr data;
  std::shared_ptr<Model> model;
  FilterResult filter;
  SmootherResult smoother;
  LearnerResult learner;
  std::shared_ptr<Model> learner_model;  // the learner's own model instance, at Θ̂
  FilterResult learner_filter;
  SmootherResult learner_smoother;
  ChainResult chain;
};

/// Runs `work` on `threads` threads (on this one if 1) and waits for them.
void run_on_threads(int threads, const std::function<void()>& work) {
  if (threads == 1) {
    work();
    return;
  }
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back(work);
  for (std::thread& t : pool) t.join();
}

/// run_seeds listed in resolved.yaml.
constexpr int kListedRunSeeds = 1000;

class Campaign {
 public:
  Campaign(const ValidatedGraph& graph, const RunOptions& options) : g_(graph), options_(options) {
    runs_ = options.runs.value_or(graph.runs);
    if (runs_ < 1) throw ConfigError("--runs: expected an integer >= 1, got " + std::to_string(runs_));
    const ExperimentSpec& spec = graph.graph.experiment;
    if (options.runs && runs_ > 1 && graph.mode == ExperimentMode::Single && spec.mode_location.line > 0)
      throw ConfigError("--runs " + std::to_string(runs_) + ": the graph sets experiment.mode: single (" +
                        spec.mode_location.str() + "), which runs exactly once; set mode: monte_carlo in the graph to "
                        "run a campaign of " + std::to_string(runs_) + " runs");
    mode_ = options.runs ? (runs_ > 1 ? ExperimentMode::MonteCarlo : graph.mode) : graph.mode;
    if (options.runs && runs_ > 1) mode_ = ExperimentMode::MonteCarlo;
    master_seed_ = options.seed.value_or(graph.seed);
    points_ = graph.sweep_points();
    const long long jobs = static_cast<long long>(points_) * runs_;
    if (jobs > kMaxCampaignRuns) {
      std::string asked = options.runs ? "--runs " + std::to_string(runs_)
                                       : (spec.runs_location.line > 0 ? spec.runs_location.str() + ": " : std::string()) +
                                             "experiment.runs " + std::to_string(runs_);
      if (points_ > 1) asked += " x " + std::to_string(points_) + " sweep values = " + std::to_string(jobs) + " runs";
      throw ConfigError(asked + ": a campaign has at most " + std::to_string(kMaxCampaignRuns) +
                        " runs (runs x sweep values; each run's metrics are kept for the summary); ask for fewer runs");
    }
    jobs_ = static_cast<int>(jobs);
    int threads = options.threads.value_or(graph.threads);
    if (threads < 0) throw ConfigError("--threads: expected an integer >= 0 (0 = all cores), got " + std::to_string(threads));
    if (threads == 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    threads_ = std::max(1, std::min(threads, jobs_));
    // The cores the runs in flight leave idle go to their node calls (RunContext::threads):
    // a single run on 4 cores may read its file on 4. MPI ranks are placed one per core by the
    // launcher.
    call_threads_ = distribution_ != nullptr ? 1 : std::max(1, std::min(threads, usable_cpus()) / threads_);
    output_ = options.output_directory.empty() ? fs::path(graph.graph.output_directory) : options.output_directory;
    check_isolation_options();
    check_distribution_options();
    mark_needed();
  }

  ExperimentResult run();

 private:
  int filter_of(int node) const;  // for a smoother or learner
  int model_of(int filter) const;
  int smoother_of(int learner) const;
  void mark_needed();
  std::string job_prefix(int point, int run) const;
  fs::path point_directory(int point) const {
    return g_.sweep ? root_ / sweep_folder_name(point, points_) : root_;
  }
  fs::path run_directory(int job) const {
    return point_directory(job_point(job)) / "runs" / run_folder_name(job % runs_, runs_);
  }
  bool resuming() const { return !options_.resume_folder.empty(); }
  /// Refuses (ConfigError listing the changed keys) to resume a campaign that differs.
  void check_resumable() const;
  /// The journal's records of the runs a resumed campaign keeps (their files are as recorded),
  /// sorted by job; removes what the other runs left behind, and the campaign-level files the
  /// campaign's end writes again.
  std::vector<JournalRecord> records_to_keep() const;
  /// The journal record of a run that ended (its files listed from its folder now).
  JournalRecord journal_record(int job, const Metrics& metrics, const RunReporter& reporter) const;
  JournalRecord journal_record(const RunFailure& failure) const;
  RunFailure failure_of(const JournalRecord& record) const;
  std::string timing_json(const ExperimentResult& result) const;
  void note(const std::string& line) const {
    if (!options_.quiet) std::fprintf(stderr, "%s\n", line.c_str());
  }
  /// `out`: the calling worker's node outputs, kept from its previous run; `channel`: set in a
  /// forked worker of --isolate (isolated_run.hpp).
  void run_job(int job, RunReporter& reporter, Metrics& metrics, std::vector<NodeOutput>& out,
               const IsolatedRunChannel* channel = nullptr);
  /// The source object of node `node` for a run at sweep point `point`: the campaign's one
  /// when the source says same_data_every_run() (source.hpp), else a new one.
  std::shared_ptr<Source> source_for(int node, int point);
  void check_isolation_options() const;
  void check_distribution_options() const;
  /// With MPI: runs per batch handed to another rank (a round trip to rank 0 per batch).
  int remote_batch() const;
  /// "run 31", "sweep point 1 (model.q=0.5), run 3".
  std::string job_name(int job) const;
  /// A rank other than 0: takes the staging folder from rank 0, runs the batches it is given
  /// and sends their outcomes back.
  ExperimentResult run_as_rank();
  /// Rank 0: the staging folder and the resolved graph to the other ranks; throws if a rank
  /// resolved the graph differently.
  void share_campaign();
  /// Takes what a forked worker reported for one run (isolated_run.hpp); throws RunError for a
  /// run that failed there.
  void take_isolated_outcome(IsolatedRunOutcome& outcome, RunReporter& reporter, Metrics& metrics) const;
  /// Runs per worker process with isolate: enough to amortize fork(), small enough to share
  /// the runs out among the worker processes.
  int isolated_batch(int to_run) const;
  /// --max-memory in bytes; 0: no limit.
  std::size_t memory_limit_bytes() const {
    return options_.max_memory_mib ? static_cast<std::size_t>(*options_.max_memory_mib) << 20 : 0;
  }
  RunFailure failure_of(int job, const RunError& error) const;
  /// error.txt in the failed run's own folder.
  void keep_failed_run_report(const RunFailure& failure) const;
  int job_point(int job) const { return job / runs_; }
  /// Runs the campaign into root_ (the staging folder); throws what failed.
  void execute(ExperimentResult& result);
  std::string resolved_yaml() const;
  /// Summary of jobs [first, first + count).
  std::string summary_json(const ExperimentResult& result, int first, int count) const;
  /// error.txt of a campaign that did not complete.
  std::string error_report(const std::string& status, const std::string& message, int run, const std::string& node,
                           const ExperimentResult& result) const;

  template <class Step>
  void guarded(int point, int run, const ResolvedNode& node, Step&& step) const {
    try {
      step();
    } catch (const std::exception& e) {
      throw RunError(job_prefix(point, run) + "node '" + node.name + "' (" + node.library->label() +
                         "): " + without_own_label(e.what(), node.library->name(), node.name),
                     run, node.name);
    } catch (...) {
      throw RunError(job_prefix(point, run) + "node '" + node.name + "' (" + node.library->label() +
                         "): unknown exception (not derived from std::exception)",
                     run, node.name);
    }
  }

  const ValidatedGraph& g_;
  const RunOptions& options_;
  CampaignDistribution* const distribution_ = options_.distribution;
  ExperimentMode mode_ = ExperimentMode::Single;
  int runs_ = 1, points_ = 1, jobs_ = 1, threads_ = 1;
  int call_threads_ = 1;  // RunContext::threads of every node call
  std::uint64_t master_seed_ = 0;
  fs::path output_;  // as asked for
  fs::path root_;    // where this campaign writes: beside output_ until it completes
  fs::path target_;  // output_, absolute (rank 0)
  bool shared_ = false;  // rank 0: the other ranks have the staging folder (share_campaign)
  std::atomic<int> completed_{0};
  std::vector<bool> needed_;
  std::unique_ptr<RunJournal> journal_;
  ProgressDisplay* display_ = nullptr;
  std::mutex callback_mutex_;
  std::mutex shared_sources_mutex_;
  std::map<std::pair<int, int>, std::shared_ptr<Source>> shared_sources_;  // (node, parameter set) ->
};

std::shared_ptr<Source> Campaign::source_for(int node, int point) {
  const ResolvedNode& n = g_.nodes[static_cast<std::size_t>(node)];
  const int parameter_set = g_.sweep && g_.sweep->node == node ? point : 0;
  const std::pair<int, int> key{node, parameter_set};
  {
    std::lock_guard<std::mutex> lock(shared_sources_mutex_);
    auto it = shared_sources_.find(key);
    if (it != shared_sources_.end()) return it->second;
  }
  std::shared_ptr<Source> source = n.library->create_as<Source>(g_.parameters_at(node, point));
  const bool model_input = std::any_of(n.inputs.begin(), n.inputs.end(), [&](int j) {
    return g_.nodes[static_cast<std::size_t>(j)].kind == PluginKind::Model;
  });
  if (model_input || !source->same_data_every_run()) return source;
  // Two runs may have made one each at the same time: both use the first kept.
  std::lock_guard<std::mutex> lock(shared_sources_mutex_);
  return shared_sources_.emplace(key, std::move(source)).first->second;
}

int Campaign::model_of(int filter) const {
  for (int j : g_.nodes[static_cast<std::size_t>(filter)].inputs)
    if (g_.nodes[static_cast<std::size_t>(j)].kind == PluginKind::Model) return j;
  return -1;
}

int Campaign::filter_of(int node) const {
  const ResolvedNode& n = g_.nodes[static_cast<std::size_t>(node)];
  for (int j : n.inputs)
    if (g_.nodes[static_cast<std::size_t>(j)].kind == PluginKind::Filter) return j;
  for (int j : n.inputs)
    if (g_.nodes[static_cast<std::size_t>(j)].kind == PluginKind::Smoother) return filter_of(j);
  return -1;
}

int Campaign::smoother_of(int learner) const {
  for (int j : g_.nodes[static_cast<std::size_t>(learner)].inputs)
    if (g_.nodes[static_cast<std::size_t>(j)].kind == PluginKind::Smoother) return j;
  return -1;
}

void Campaign::mark_needed() {
  // A node runs when a sink (or a leaf node) depends on its results. A learner does not need
  // its filter/smoother *results* (it runs its own instances), only the data its model is
  // bound to.
  const std::size_t count = g_.nodes.size();
  needed_.assign(count, false);
  for (std::size_t i = 0; i < count; ++i)
    if (g_.nodes[i].kind == PluginKind::Sink || g_.nodes[i].outputs.empty()) needed_[i] = true;
  for (auto it = g_.order.rbegin(); it != g_.order.rend(); ++it) {
    const int i = *it;
    if (!needed_[static_cast<std::size_t>(i)]) continue;
    const ResolvedNode& n = g_.nodes[static_cast<std::size_t>(i)];
    if (n.kind == PluginKind::Learner) {
      const int f = filter_of(i);
      if (f >= 0) {
        const int m = model_of(f);
        if (m >= 0) needed_[static_cast<std::size_t>(m)] = true;
      }
    } else {
      for (int j : n.inputs) needed_[static_cast<std::size_t>(j)] = true;
    }
  }
}

std::string Campaign::job_prefix(int point, int run) const {
  std::string prefix;
  if (g_.sweep) prefix = "sweep point " + std::to_string(point) + " (" + g_.sweep->labels[static_cast<std::size_t>(point)] + "), ";
  return prefix + "run " + std::to_string(run) + ", ";
}

void Campaign::run_job(int job, RunReporter& reporter, Metrics& metrics, std::vector<NodeOutput>& out,
                       const IsolatedRunChannel* channel) {
  const int point = job / runs_;
  const int run = job % runs_;
  const std::uint64_t seed = run_seed(master_seed_, run);
  const fs::path run_directory = point_directory(point) / "runs" / run_folder_name(run, runs_);
  std::error_code ec;
  fs::create_directories(run_directory, ec);
  if (ec) throw RunError(job_prefix(point, run) + "cannot create " + run_directory.string() + ": " + ec.message(), run, "");

  // --profile (run_profile.hpp): every node call timed, phases recorded on this thread.
  std::optional<RunProfiler> profiler;
  if (options_.profile) profiler.emplace();
  const double run_start = profiler ? RunProfiler::now() : 0.0;
  RunProfiler* const profiling = profiler ? &*profiler : nullptr;

  out.resize(g_.nodes.size());
  for (NodeOutput& o : out) o.start_run();
  auto context_for = [&](int node) {
    RunContext c;
    c.node = g_.nodes[static_cast<std::size_t>(node)].name;
    c.seed = node_seed(seed, c.node);
    c.run_index = run;
    c.reporter = &reporter;
    c.cancel = options_.cancel;
    c.output_directory = run_directory;
    c.threads = call_threads_;
    return c;
  };
  auto params = [&](int node) -> const Parameters& { return g_.parameters_at(node, point); };

  for (int i : g_.order) {
    const std::size_t k = static_cast<std::size_t>(i);
    const ResolvedNode& node = g_.nodes[k];
    NodeOutput& o = out[k];
    o.chain.node = node.name;
    o.chain.kind = node.kind;
    if (!needed_[k]) continue;
    if (channel != nullptr) channel->node_started(i);
    const RunContext context = context_for(i);
    advise_run_heap_growth();
    guarded(point, run, node, [&] {
      RunProfiler::NodeCall timed(profiling, i);
      switch (node.kind) {
        case PluginKind::Source: {
          std::shared_ptr<Source> source = source_for(i, point);
          for (int j : node.inputs)
            if (g_.nodes[static_cast<std::size_t>(j)].kind == PluginKind::Model)
              source->set_input_model(out[static_cast<std::size_t>(j)].model);
          o.data = source->generate(context);
          if (!o.data) throw PluginError("generate() returned no data set");
          o.chain.data = o.data.get();
          break;
        }
        case PluginKind::Model: {
          o.model = node.library->create_as<Model>(params(i));
          for (int j : node.inputs)
            if (g_.nodes[static_cast<std::size_t>(j)].kind == PluginKind::Source) {
              o.data = out[static_cast<std::size_t>(j)].data;
              o.model->bind(o.data);
            }
          o.chain.data = o.data.get();
          o.chain.model = o.data ? o.model.get() : nullptr;
          break;
        }
        case PluginKind::Filter: {
          const NodeOutput& m = out[static_cast<std::size_t>(model_of(i))];
          std::shared_ptr<Filter> filter = node.library->create_as<Filter>(params(i));
          filter->run(*m.model, context, o.filter);
          check_filter_result(*m.model, o.filter);
          o.chain.data = m.chain.data;
          o.chain.model = m.model.get();
          o.chain.filter = &o.filter;
          o.chain.filter_node = node.name;
          break;
        }
        case PluginKind::Smoother: {
          const int f = filter_of(i);
          const NodeOutput& fo = out[static_cast<std::size_t>(f)];
          std::shared_ptr<Smoother> smoother = node.library->create_as<Smoother>(params(i));
          smoother->run(*fo.chain.model, fo.filter, context, o.smoother);
          check_smoother_result(*fo.chain.model, o.smoother);
          o.chain = fo.chain;
          o.chain.node = node.name;
          o.chain.kind = node.kind;
          o.chain.smoother = &o.smoother;
          o.chain.smoother_node = node.name;
          break;
        }
        case PluginKind::Learner: {
          // Each learner gets its own model, filter and smoother instances bound to the same
          // data, so that Θ̂ and the re-run results belong to it alone.
          const int f = filter_of(i), s = smoother_of(i), m = model_of(f);
          const ResolvedNode& model_node = g_.nodes[static_cast<std::size_t>(m)];
          const ResolvedNode& filter_node = g_.nodes[static_cast<std::size_t>(f)];
          PhaseTimer bind_phase("model bind");
          o.learner_model = model_node.library->create_as<Model>(params(m));
          o.data = out[static_cast<std::size_t>(m)].data;
          o.learner_model->bind(o.data);
          bind_phase.stop();
          std::shared_ptr<Filter> filter = filter_node.library->create_as<Filter>(params(f));
          std::shared_ptr<Smoother> smoother;
          if (s >= 0) smoother = g_.nodes[static_cast<std::size_t>(s)].library->create_as<Smoother>(params(s));
          std::shared_ptr<Learner> learner = node.library->create_as<Learner>(params(i));
          try {
            const PhaseTimer learn_phase("learn");
            learner->run(*o.learner_model, *filter, smoother.get(), context, o.learner);
          } catch (const CapabilityError& e) {
            // The learner names itself; only the host knows which model node it was given.
            throw CapabilityError(std::string(e.what()) + " (model: node '" + model_node.name + "', " +
                                  model_node.library->name() + ")");
          }
          // Results at Θ̂ for the learner's sinks (ChainResult).
          PhaseTimer filter_phase("filter at estimate");
          filter->run(*o.learner_model, context_for(f), o.learner_filter);
          check_filter_result(*o.learner_model, o.learner_filter);
          filter_phase.stop();
          if (smoother) {
            const PhaseTimer smoother_phase("smoother at estimate");
            smoother->run(*o.learner_model, o.learner_filter, context_for(s), o.learner_smoother);
            check_smoother_result(*o.learner_model, o.learner_smoother);
          }
          o.chain.data = o.data.get();
          o.chain.model = o.learner_model.get();
          o.chain.filter = &o.learner_filter;
          o.chain.smoother = smoother ? &o.learner_smoother : nullptr;
          o.chain.learner = &o.learner;
          o.chain.filter_node = filter_node.name;
          o.chain.smoother_node = s >= 0 ? g_.nodes[static_cast<std::size_t>(s)].name : std::string();
          o.chain.learner_node = node.name;
          break;
        }
        case PluginKind::Sink: {
          std::shared_ptr<Sink> sink = node.library->create_as<Sink>(params(i));
          std::vector<ChainResult> inputs;
          inputs.reserve(node.inputs.size());
          for (int j : node.inputs) inputs.push_back(out[static_cast<std::size_t>(j)].chain);
          Metrics own;
          sink->consume(inputs, context, own);
          for (const auto& [name, value] : own) metrics[node.name + "." + name] = value;
          break;
        }
      }
      timed.end();
    });
    o.executed = true;
  }
  write_text_file(run_directory / "metrics.json", metrics_json(metrics));
  if (options_.on_run) {
    std::vector<ChainResult> chains;
    chains.reserve(out.size());
    for (const NodeOutput& o : out) chains.push_back(o.chain);
    std::lock_guard<std::mutex> lock(callback_mutex_);
    options_.on_run(run, chains);
  }
  if (profiler) reporter.keep_profile(profiler->finish(RunProfiler::now() - run_start));
}

void emit_value(YamlWriter& e, const Value& v) {
  switch (v.kind()) {
    case Value::Kind::Null: e.null(); break;
    case Value::Kind::Boolean: e.plain(v.as_bool() ? "true" : "false"); break;
    case Value::Kind::Integer:
    case Value::Kind::Real: e.plain(v.to_string()); break;
    case Value::Kind::String: e.double_quoted(v.as_string()); break;
    case Value::Kind::List:
      e.begin_flow_sequence();
      for (const Value& item : v.as_list()) emit_value(e, item);
      e.end_flow_sequence();
      break;
    case Value::Kind::Map:
      e.begin_flow_map();
      for (const auto& [key, item] : v.as_map()) {
        e.key(key);
        emit_value(e, item);
      }
      e.end_flow_map();
      break;
  }
}

std::string Campaign::resolved_yaml() const {
  // No thread count and no times here: this file must not depend on how the campaign ran.
  // The text is YAML::Emitter's (yaml_writer.hpp): --resume compares it with older campaigns'.
  YamlWriter e;
  auto entry = [&e](std::string_view key, std::string_view value) {
    e.key(key);
    e.plain(value);
  };
  auto quoted_entry = [&e](std::string_view key, std::string_view value) {
    e.key(key);
    e.double_quoted(value);
  };
  e.begin_map();
  entry("estgraph", std::to_string(kGraphFormatVersion));
  quoted_entry("name", g_.graph.name);
  if (!g_.graph.description.empty()) quoted_entry("description", g_.graph.description);
  quoted_entry("graph_file", (g_.graph.directory / fs::path(g_.graph.file).filename()).string());
  quoted_entry("estgraph_version", ESTGRAPH_VERSION_STRING);
  entry("sdk_abi_version", std::to_string(ESTGRAPH_SDK_ABI_VERSION));
  if (!g_.overrides.empty()) {
    e.key("overrides");
    e.begin_sequence();
    for (const ParameterOverride& o : g_.overrides) e.double_quoted(o.argument);
    e.end_sequence();
  }
  e.key("experiment");
  e.begin_map();
  entry("mode", experiment_mode_name(mode_));
  entry("runs", std::to_string(runs_));
  entry("seed", std::to_string(master_seed_));
  if (g_.sweep) {
    e.key("sweep");
    e.begin_map();
    entry("parameter", g_.nodes[static_cast<std::size_t>(g_.sweep->node)].name + "." + g_.sweep->parameter);
    e.key("values");
    e.begin_flow_sequence();
    for (const Value& v : g_.sweep->values) emit_value(e, v);
    e.end_flow_sequence();
    e.end_map();
  }
  // Written before the first run: listing every seed of a huge campaign would cost memory and
  // disk with nothing run yet, and every seed follows from the master seed anyway.
  const int listed = std::min(runs_, kListedRunSeeds);
  e.key("run_seeds");
  e.begin_flow_sequence();
  for (int r = 0; r < listed; ++r) e.plain(std::to_string(run_seed(master_seed_, r)));
  e.end_flow_sequence();
  if (listed < runs_)
    quoted_entry("run_seeds_listed", "the first " + std::to_string(listed) + " of " + std::to_string(runs_) +
                                         "; run r's seed is Random::derive(seed, r)");
  quoted_entry("node_seeds", "Random::derive(run_seed, Random::hash(node name))");
  e.end_map();
  e.key("nodes");
  e.begin_map();
  for (std::size_t i = 0; i < g_.nodes.size(); ++i) {
    const ResolvedNode& n = g_.nodes[i];
    e.key(n.name);
    e.begin_map();
    entry("plugin", n.library->name());
    entry("kind", plugin_kind_name(n.kind));
    quoted_entry("version", n.library->manifest().version);
    quoted_entry("library", n.library->path().string());
    e.key("inputs");
    e.begin_flow_sequence();
    for (int j : n.inputs) e.plain(g_.nodes[static_cast<std::size_t>(j)].name);
    e.end_flow_sequence();
    e.key("params");
    e.begin_map();
    for (const auto& [key, value] : n.parameters.values()) {
      e.key(key);
      emit_value(e, value);
    }
    e.end_map();
    e.end_map();
  }
  e.end_map();
  e.end_map();
  return e.text() + "\n";
}

std::string statistics_json(const std::map<std::string, MetricStatistics>& statistics, const std::string& indent) {
  std::string out = "{";
  bool first = true;
  for (const auto& [name, s] : statistics) {
    out += (first ? "\n" : ",\n") + indent + "  " + json_string(name) + ": {\"count\": " + std::to_string(s.count) +
           ", \"non_finite\": " + std::to_string(s.non_finite) +
           ", \"mean\": " + (s.count ? format_json_number(s.mean) : "null") +
           ", \"std\": " + (s.count ? format_json_number(s.standard_deviation) : "null") +
           ", \"min\": " + (s.count ? format_json_number(s.minimum) : "null") +
           ", \"max\": " + (s.count ? format_json_number(s.maximum) : "null") + "}";
    first = false;
  }
  return out + (first ? "}" : "\n" + indent + "}");
}

std::string Campaign::summary_json(const ExperimentResult& result, int first, int count) const {
  auto metrics_of = [&](int job) -> const Metrics* {
    const std::size_t j = static_cast<std::size_t>(job);
    return j < result.metrics.size() && result.metrics[j] ? &*result.metrics[j] : nullptr;
  };
  std::vector<const Metrics*> runs;
  for (int j = first; j < first + count; ++j)
    if (const Metrics* m = metrics_of(j)) runs.push_back(m);
  std::string out = "{\n";
  out += "  \"name\": " + json_string(g_.graph.name) + ",\n";
  out += "  \"mode\": " + json_string(experiment_mode_name(mode_)) + ",\n";
  out += "  \"runs\": " + std::to_string(count) + ",\n";
  out += "  \"runs_completed\": " + std::to_string(runs.size()) + ",\n";
  std::vector<RunFailure> failed;
  for (const RunFailure& f : result.failures)
    if (f.job >= first && f.job < first + count) failed.push_back(f);
  out += "  \"runs_failed\": " + std::to_string(failed.size()) + ",\n";
  if (!failed.empty()) out += "  \"failed_runs\": " + failed_runs_json(failed, "  ") + ",\n";
  out += "  \"cancelled\": " + std::string(result.cancelled ? "true" : "false") + ",\n";
  out += "  \"seed\": " + std::to_string(master_seed_) + ",\n";
  out += "  \"std_definition\": \"sample standard deviation (N - 1) over the runs with a finite value\",\n";
  out += "  \"metrics\": " + statistics_json(metric_statistics(runs), "  ");
  if (g_.sweep && count == jobs_) {
    out += ",\n  \"sweep\": [";
    for (int p = 0; p < points_; ++p) {
      std::vector<const Metrics*> point_runs;
      for (int r = 0; r < runs_; ++r)
        if (const Metrics* m = metrics_of(p * runs_ + r)) point_runs.push_back(m);
      out += std::string(p ? "," : "") + "\n    {\"point\": " + std::to_string(p) + ", \"label\": " +
             json_string(g_.sweep->labels[static_cast<std::size_t>(p)]) +
             ", \"folder\": " + json_string(sweep_folder_name(p, points_)) +
             ", \"metrics\": " + statistics_json(metric_statistics(point_runs), "    ") + "}";
    }
    out += "\n  ]";
  }
  out += ",\n  \"counters\": {";
  bool first_entry = true;
  for (const auto& [name, value] : result.counters) {
    out += (first_entry ? "\n    " : ",\n    ") + json_string(name) + ": " + format_json_number(value);
    first_entry = false;
  }
  out += first_entry ? "}" : "\n  }";
  out += ",\n  \"warnings\": [";
  first_entry = true;
  for (const std::string& w : result.warnings) {
    out += (first_entry ? "\n    " : ",\n    ") + json_string(w);
    first_entry = false;
  }
  out += first_entry ? "]" : "\n  ]";
  return out + "\n}\n";
}

RunFailure Campaign::failure_of(int job, const RunError& error) const {
  RunFailure f;
  f.job = job;
  f.sweep_point = g_.sweep ? job / runs_ : -1;
  f.run = job % runs_;
  f.seed = run_seed(master_seed_, f.run);
  f.node = error.node();
  for (const ResolvedNode& n : g_.nodes)
    if (n.name == f.node) f.plugin = n.library->label();
  f.message = error.what();
  return f;
}

void Campaign::check_resumable() const {
  const fs::path stored_file = options_.resume_folder / "resolved.yaml";
  std::ifstream in(stored_file, std::ios::binary);
  std::ostringstream stored;
  stored << in.rdbuf();
  if (!in) throw ConfigError("cannot resume " + options_.resume_folder.string() + ": cannot read " + stored_file.string());
  const std::string now = resolved_yaml();
  if (stored.str() == now) return;
  const std::vector<std::string> changes = yaml_differences(stored.str(), stored_file.string(), now, "now");
  if (changes.empty()) return;  // the same campaign, written differently
  std::string listing;
  for (const std::string& line : changes) listing += "\n  " + line;
  throw ConfigError("cannot resume " + options_.resume_folder.string() +
                    ": the campaign it would run now differs from the one started there (--- started, as in " +
                    stored_file.string() + "; +++ now):" + listing +
                    "\n--runs, --seed and --set must be those of the campaign (or left out), and each plugin the "
                    "version it ran with; to run the changed campaign, start it anew");
}

std::vector<JournalRecord> Campaign::records_to_keep() const {
  JournalContents contents;
  std::error_code ec;
  const fs::path file = root_ / kRunJournalName;
  if (fs::exists(fs::symlink_status(file, ec))) contents = read_journal(file);
  if (!contents.stopped.empty())
    note("note: " + file.string() + " " + contents.stopped + ": the runs it does not record run again");
  // A job recorded twice (a worker that recorded its run and died before reporting it, which
  // the host then recorded as failed): the last record is the campaign's outcome.
  std::vector<std::size_t> last(static_cast<std::size_t>(jobs_), contents.records.size());
  for (std::size_t i = 0; i < contents.records.size(); ++i) {
    const int job = contents.records[i].job;
    if (job >= 0 && job < jobs_) last[static_cast<std::size_t>(job)] = i;
  }
  std::vector<JournalRecord> kept;
  for (std::size_t i = 0; i < contents.records.size(); ++i) {
    JournalRecord& r = contents.records[i];
    if (r.job < 0 || r.job >= jobs_ || last[static_cast<std::size_t>(r.job)] != i) continue;
    if (r.failed && options_.retry_failed) continue;
    const fs::path folder = run_directory(r.job);
    const std::string problem = run_files_problem(folder, r.files, r.files_hashed_with);
    if (!problem.empty()) {
      note("note: " + job_prefix(job_point(r.job), r.job % runs_) + folder.string() + ": " + problem +
           "; the run runs again");
      continue;
    }
    kept.push_back(std::move(r));
  }
  std::sort(kept.begin(), kept.end(), [](const JournalRecord& a, const JournalRecord& b) { return a.job < b.job; });

  // What the runs not kept left behind goes (each runs again from an empty folder), and so do
  // the files the end of the campaign writes (an interrupted campaign's summary, error.txt).
  auto remove_campaign_files = [](const fs::path& folder) {
    std::error_code ignored;
    for (const char* name : {"error.txt", "summary.json", "metrics.csv", "failed_runs.csv", "timing.json"})
      fs::remove(folder / name, ignored);
    for (const fs::directory_entry& e : fs::directory_iterator(folder, ignored)) {
      const std::string name = e.path().filename().string();
      if (name.size() > std::strlen(kPartialFileSuffix) &&
          name.compare(name.size() - std::strlen(kPartialFileSuffix), std::string::npos, kPartialFileSuffix) == 0)
        fs::remove(e.path(), ignored);
    }
  };
  remove_campaign_files(root_);
  for (int p = 0; p < points_; ++p) {
    const fs::path runs = point_directory(p) / "runs";
    if (g_.sweep) remove_campaign_files(point_directory(p));
    std::set<std::string> keep;
    for (const JournalRecord& r : kept)
      if (job_point(r.job) == p) keep.insert(run_folder_name(r.job % runs_, runs_));
    std::vector<fs::path> left;
    for (const fs::directory_entry& e : fs::directory_iterator(runs, ec)) {
      const std::string name = e.path().filename().string();
      if (name.rfind("run-", 0) == 0 && keep.count(name) == 0) left.push_back(e.path());
    }
    for (const fs::path& folder : left) fs::remove_all(folder, ec);
  }
  return kept;
}

JournalRecord Campaign::journal_record(int job, const Metrics& metrics, const RunReporter& reporter) const {
  JournalRecord r;
  r.job = job;
  r.files = list_run_files(run_directory(job));
  r.metrics = metrics;
  r.warnings = reporter.warnings();
  r.counters = reporter.counters();
  return r;
}

JournalRecord Campaign::journal_record(const RunFailure& failure) const {
  JournalRecord r;
  r.job = failure.job;
  r.failed = true;
  r.files = list_run_files(run_directory(failure.job));
  r.node = failure.node;
  r.plugin = failure.plugin;
  r.message = failure.message;
  return r;
}

RunFailure Campaign::failure_of(const JournalRecord& record) const {
  RunFailure f;
  f.job = record.job;
  f.sweep_point = g_.sweep ? record.job / runs_ : -1;
  f.run = record.job % runs_;
  f.seed = run_seed(master_seed_, f.run);
  f.node = record.node;
  f.plugin = record.plugin;
  f.message = record.message;
  return f;
}

std::string Campaign::timing_json(const ExperimentResult& result) const {
  // Fixed widths: the file's size, which the folder's marker records, stays the same.
  char text[256];
  std::snprintf(text, sizeof text,
                "{\n  \"threads\": %6d,\n  \"wall_time_seconds\": %18.6f,\n  \"runs_resumed\": %10d,\n"
                "  \"runs_computed\": %10d\n}\n",
                threads_, std::min(result.wall_time_seconds, 1e11), result.runs_resumed,
                result.runs_completed + static_cast<int>(result.failures.size()) - result.runs_resumed);
  return text;
}

void Campaign::keep_failed_run_report(const RunFailure& failure) const {
  // Best effort: the failure itself may have been that the run folder could not be made; it
  // is listed in failed_runs.csv and summary.json either way.
  const fs::path folder = point_directory(job_point(failure.job)) / "runs" / run_folder_name(failure.run, runs_);
  std::error_code ec;
  fs::create_directories(folder, ec);
  try {
    write_text_file(folder / "error.txt", failed_run_report(failure));
  } catch (const std::exception&) {
  }
}

void Campaign::check_isolation_options() const {
  if (options_.max_memory_mib && !options_.isolate)
    throw ConfigError("--max-memory limits the worker processes of --isolate; add --isolate or drop --max-memory");
  if (options_.max_memory_mib && *options_.max_memory_mib < 1)
    throw ConfigError("--max-memory: expected a number of MiB >= 1, got " + std::to_string(*options_.max_memory_mib));
  if (options_.isolate && options_.on_run)
    throw ConfigError("RunOptions::on_run cannot be used with isolate: the run's results stay in its worker process");
}

void Campaign::check_distribution_options() const {
  if (distribution_ == nullptr) return;
  if (options_.on_run)
    throw ConfigError("RunOptions::on_run cannot be used with MPI: the results of most runs stay in other processes");
  if (options_.isolate) throw ConfigError(mpi_isolate_message());
}

int Campaign::remote_batch() const {
  if (options_.fail_fast) return 1;  // no run starts after a failure
  return std::clamp(jobs_ / (8 * distribution_->ranks() * threads_), 1, 16);
}

std::string Campaign::job_name(int job) const {
  const std::string prefix = job_prefix(job_point(job), job % runs_);
  return prefix.substr(0, prefix.size() - 2);  // without the trailing ", "
}

namespace {

/// The first line where two texts differ, "line 12: 'a' on rank 3, 'b' on rank 0".
std::string first_difference(const std::string& mine, const std::string& theirs, int rank) {
  std::istringstream a(mine), b(theirs);
  std::string x, y;
  for (int line = 1;; ++line) {
    const bool more_a = static_cast<bool>(std::getline(a, x)), more_b = static_cast<bool>(std::getline(b, y));
    if (!more_a && !more_b) return "no difference";
    if (!more_a) x = "(end)";
    if (!more_b) y = "(end)";
    if (x != y) return "line " + std::to_string(line) + ": '" + x + "' on rank " + std::to_string(rank) + ", '" + y + "' on rank 0";
  }
}

}  // namespace

void Campaign::share_campaign() {
  distribution_->broadcast(root_.string() + "\n" + resolved_yaml());
  shared_ = true;
  const std::vector<std::string> problems = distribution_->gather_problems("");
  std::string text;
  for (std::size_t r = 1; r < problems.size(); ++r)
    if (!problems[r].empty()) text += (text.empty() ? "" : "; ") + std::string("MPI rank ") + std::to_string(r) + " " + problems[r];
  if (!text.empty())
    throw ConfigError(text + ": every rank must read the same graph and load the same plugins (the same "
                             "installation on every host)");
}

ExperimentResult Campaign::run_as_rank() {
  ExperimentResult result;
  result.rank = distribution_->rank();
  const std::string setup = distribution_->broadcast("");
  if (setup.empty()) return result;  // rank 0 could not start the campaign; it says why
  const std::size_t newline = setup.find('\n');
  root_ = setup.substr(0, newline);
  const std::string theirs = setup.substr(newline + 1), mine = resolved_yaml();
  const std::string problem =
      mine == theirs ? std::string()
                     : "resolved the graph differently from rank 0 (resolved.yaml " + first_difference(mine, theirs, result.rank) + ")";
  const std::vector<std::string> problems = distribution_->gather_problems(problem);
  if (std::any_of(problems.begin(), problems.end(), [](const std::string& p) { return !p.empty(); }))
    return result;  // rank 0 reports them

  std::mutex failure_mutex;
  std::exception_ptr failure;  // of the communication with rank 0 (a run's failure is an outcome)
  auto work = [&] {
    std::vector<NodeOutput> outputs;  // this thread's, reused from run to run
    std::string report;
    for (;;) try {
      const std::vector<int> jobs = distribution_->exchange(report);
      report.clear();
      if (jobs.empty()) break;
      for (int job : jobs) {
        report += encode_run_started(job);
        try {
          RunReporter reporter;
          Metrics metrics;
          run_job(job, reporter, metrics, outputs);
          report += encode_run_completed(metrics, reporter);
        } catch (const RunError& e) {
          report += encode_run_threw(e.run(), e.node(), e.what());
        } catch (const std::exception& e) {
          report += encode_run_threw(-1, "", e.what());
        } catch (...) {
          report += encode_run_threw(-1, "", "unknown exception (not derived from std::exception)");
        }
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(failure_mutex);
      if (!failure) failure = std::current_exception();
      return;
    }
  };
  run_on_threads(threads_, work);
  if (failure) std::rethrow_exception(failure);
  distribution_->finished();
  return result;
}

int Campaign::isolated_batch(int to_run) const {
  if (!options_.isolate || options_.fail_fast) return 1;  // fail_fast: no run starts after a failure
  return std::clamp(to_run / (8 * threads_), 1, 32);
}

void Campaign::take_isolated_outcome(IsolatedRunOutcome& outcome, RunReporter& reporter, Metrics& metrics) const {
  const int point = job_point(outcome.job), run = outcome.job % runs_;
  const std::size_t limit = memory_limit_bytes();
  const std::string memory_note =
      limit > 0 ? " (the worker's address space is limited to " + std::to_string(*options_.max_memory_mib) +
                      " MiB by --max-memory)"
                : std::string();
  switch (outcome.status) {
    case IsolatedRunOutcome::Status::Completed:
      metrics = std::move(outcome.metrics);
      reporter.restore(outcome.warnings, outcome.counters);
      if (outcome.profile) reporter.keep_profile(std::move(*outcome.profile));
      return;
    case IsolatedRunOutcome::Status::Threw: {
      const bool out_of_memory = outcome.message.find("std::bad_alloc") != std::string::npos;
      std::string message = outcome.error_run >= 0 ? outcome.message : job_prefix(point, run) + outcome.message;
      throw RunError(message + (out_of_memory ? memory_note : std::string()), run, outcome.error_node);
    }
    case IsolatedRunOutcome::Status::Died: break;
  }
  std::string where, node;
  if (outcome.last_node >= 0) {
    const ResolvedNode& n = g_.nodes[static_cast<std::size_t>(outcome.last_node)];
    node = n.name;
    where = "node '" + n.name + "' (" + n.library->label() + "): ";
  }
  throw RunError(job_prefix(point, run) + where + "worker process " + outcome.message + memory_note, run, node);
}

std::string Campaign::error_report(const std::string& status, const std::string& message, int run,
                                   const std::string& node, const ExperimentResult& result) const {
  std::string out = "status: " + status + "\n";
  out += "graph: " + (g_.graph.directory / fs::path(g_.graph.file).filename()).string() + "\n";
  if (run >= 0) out += "run: " + std::to_string(run) + "\n";
  if (!node.empty()) out += "node: " + node + "\n";
  out += "message: " + message + "\n";
  out += "runs_completed: " + std::to_string(completed_.load()) + " of " + std::to_string(jobs_) + "\n";
  out += "results_folder: " + result.requested_directory.string() + " (left as it was)\n";
  return out;
}

ExperimentResult Campaign::run() {
  if (distribution_ != nullptr && !distribution_->coordinator()) return run_as_rank();
  if (resuming()) check_resumable();  // before the folder is touched
  // Both refuse a folder that is not estgraph's before any run.
  std::optional<StagedResultsFolder> staged;
  try {
    if (resuming())
      staged.emplace(output_, options_.resume_folder);
    else
      staged.emplace(output_, options_.fresh ? ResumableStaging::Remove : ResumableStaging::Refuse);
  } catch (...) {
    if (distribution_ != nullptr) distribution_->broadcast("");  // the other ranks stop
    throw;
  }
  StagedResultsFolder& folder = *staged;
  target_ = folder.target();
  if (!options_.quiet)
    for (const std::string& line : folder.removed_stale_folders()) std::fprintf(stderr, "%s\n", line.c_str());
  root_ = folder.staging();
  ExperimentResult result;
  result.requested_directory = folder.target();
  try {
    execute(result);
  } catch (...) {
    // Keep what the campaign wrote, say why in error.txt, and name both folders in the one
    // message the caller prints.
    std::string message = "unknown exception (not derived from std::exception)";
    int run = -1;
    std::string node;
    try {
      throw;
    } catch (const RunError& e) {
      message = e.what();
      run = e.run();
      node = e.node();
    } catch (const std::exception& e) {
      message = e.what();
    } catch (...) {
    }
    if (distribution_ != nullptr && !shared_) distribution_->broadcast("");  // the other ranks stop
    const fs::path kept = folder.keep_incomplete("failed", error_report("failed", message, run, node, result));
    const std::string note = " (" + folder.target().string() + " left as it was; partial results and error.txt in " +
                             kept.string() + ")";
    try {
      throw;
    } catch (const RunError& e) {
      throw RunError(e.what() + note, e.run(), e.node());
    } catch (const ConfigError& e) {
      throw ConfigError(e.what() + note);
    } catch (const std::exception& e) {
      throw Error(e.what() + note);
    } catch (...) {
      throw Error(message + note);
    }
  }
  if (result.cancelled) {
    result.output_directory = folder.keep_incomplete(
        "interrupted", error_report("interrupted",
                                    "interrupted after " + std::to_string(result.runs_completed) + " of " +
                                        std::to_string(jobs_) + " runs",
                                    -1, "", result));
    return result;
  }
  folder.commit();
  result.output_directory = folder.target();
  return result;
}

void Campaign::execute(ExperimentResult& result) {
  const auto start = std::chrono::steady_clock::now();
  result.runs_requested = jobs_;
  write_text_file(root_ / "graph.yaml", g_.graph.text);
  write_text_file(root_ / "resolved.yaml", resolved_yaml());
  const std::vector<JournalRecord> kept = resuming() ? records_to_keep() : std::vector<JournalRecord>();
  journal_ = std::make_unique<RunJournal>(root_ / kRunJournalName, kept);
  // The jobs to run: all of them, or those the journal of a resumed campaign does not keep.
  // Only when resuming: a campaign of millions of runs must not allocate a list of them before
  // its first run (ResultsFolderSafety.AHugeCampaignAllocatesLittleBeforeItsFirstRun).
  std::vector<int> todo_jobs;
  if (resuming()) {
    std::vector<bool> done(static_cast<std::size_t>(jobs_), false);
    for (const JournalRecord& r : kept) done[static_cast<std::size_t>(r.job)] = true;
    for (int j = 0; j < jobs_; ++j)
      if (!done[static_cast<std::size_t>(j)]) todo_jobs.push_back(j);
  }
  const int to_run = resuming() ? static_cast<int>(todo_jobs.size()) : jobs_;
  auto job_at = [&](int i) { return resuming() ? todo_jobs[static_cast<std::size_t>(i)] : i; };
  result.runs_resumed = static_cast<int>(kept.size());
  if (resuming()) {
    const auto failed = std::count_if(kept.begin(), kept.end(), [](const JournalRecord& r) { return r.failed; });
    note("resumed " + output_.string() + ": " + std::to_string(kept.size()) + " of " + std::to_string(jobs_) +
         " runs done" + (failed > 0 ? " (" + std::to_string(failed) + " of them failed)" : std::string()) + ", " +
         std::to_string(to_run) + " to run");
  }

  ProgressDisplay display(to_run, ProgressDisplay::default_style(options_.quiet));
  display_ = &display;
  std::atomic<int> next{0};
  std::atomic<bool> stop{false};
  std::mutex failure_mutex;
  int failed_job = -1, failures = 0;
  std::exception_ptr failure;
  auto cancelled = [&] { return options_.cancel != nullptr && options_.cancel->load(); };

  // Completed runs are merged in job order (deterministic whatever the schedule); a run that
  // finishes ahead of an earlier one waits in `pending` (at most about one per thread).
  std::mutex completion_mutex;
  std::map<int, std::unique_ptr<RunReporter>> pending;
  int next_to_merge = 0;
  std::map<std::pair<std::string, std::string>, std::pair<std::size_t, int>> warning_counts;  // -> (first seen, runs)
  std::vector<std::pair<std::string, std::string>> warning_order;
  std::vector<RunProfile> profiles;  // --profile: completed runs, in job order
  auto merge = [&](const RunReporter& reporter) {
    ++result.runs_completed;
    if (reporter.profile()) profiles.push_back(*reporter.profile());
    for (const auto& [name, value] : reporter.counters()) result.counters[name] += value;
    for (const auto& w : reporter.warnings()) {
      auto [it, inserted] = warning_counts.try_emplace(w, warning_order.size(), 0);
      if (inserted) warning_order.push_back(w);
      ++it->second.second;
    }
  };
  auto merge_ready = [&] {  // under completion_mutex
    for (auto it = pending.begin(); it != pending.end() && it->first == next_to_merge; it = pending.erase(it)) {
      if (it->second) merge(*it->second);  // null: a failed run
      ++next_to_merge;
    }
  };
  // A campaign-level failure (the journal cannot be written): stop, rethrown after the threads.
  auto fail_campaign = [&](std::exception_ptr error) {
    std::lock_guard<std::mutex> lock(failure_mutex);
    if (!failure) failure = error;
    stop.store(true);
  };
  auto journal = [&](const std::function<JournalRecord()>& record) {
    try {
      journal_->append(record());
      return true;
    } catch (...) {
      fail_campaign(std::current_exception());
      return false;
    }
  };
  for (const JournalRecord& r : kept) {  // the resumed runs, as if they had just ended
    const std::size_t j = static_cast<std::size_t>(r.job);
    if (r.failed) {
      result.failures.push_back(failure_of(r));
      pending.emplace(r.job, nullptr);
      continue;
    }
    if (result.metrics.size() <= j) result.metrics.resize(j + 1);
    result.metrics[j] = r.metrics;
    auto reporter = std::make_unique<RunReporter>();
    reporter->restore(r.warnings, r.counters);
    pending.emplace(r.job, std::move(reporter));
    ++completed_;
  }
  merge_ready();

  // One job: `produce` runs it (or takes what its worker process reported); false if this
  // thread should stop.
  // `journaled`: a forked worker recorded the run if it completed.
  auto finish = [&](int job, const std::function<void(RunReporter&, Metrics&)>& produce, bool journaled = false) {
    auto reporter = std::make_unique<RunReporter>(&display);
    Metrics metrics;
    try {
      produce(*reporter, metrics);
    } catch (...) {
      std::exception_ptr error = std::current_exception();
      try {
        std::rethrow_exception(error);
      } catch (const RunError&) {
      } catch (const std::exception& e) {
        error = std::make_exception_ptr(RunError(job_prefix(job / runs_, job % runs_) + e.what(), job % runs_, ""));
      }
      if (options_.fail_fast) {
        std::lock_guard<std::mutex> lock(failure_mutex);
        ++failures;
        if (failed_job < 0 || job < failed_job) {
          failed_job = job;
          failure = error;
        }
        stop.store(true);
        return false;
      }
      if (cancelled()) return false;  // the run may have failed because it was cut short
      RunFailure failed;
      try {
        std::rethrow_exception(error);
      } catch (const RunError& e) {
        failed = failure_of(job, e);
      }
      keep_failed_run_report(failed);
      if (!journal([&] { return journal_record(failed); })) return false;
      {
        std::lock_guard<std::mutex> lock(completion_mutex);
        result.failures.push_back(failed);
        pending.emplace(job, nullptr);
        merge_ready();
      }
      display.run_finished();
      return true;
    }
    if (cancelled()) return false;  // the run may have been cut short: do not count it
    // Recorded once all its files are written: from here on the run counts as complete.
    if (!journaled && !journal([&] { return journal_record(job, metrics, *reporter); })) return false;
    {
      std::lock_guard<std::mutex> lock(completion_mutex);
      const std::size_t j = static_cast<std::size_t>(job);
      if (result.metrics.size() <= j) result.metrics.resize(j + 1);
      result.metrics[j] = std::move(metrics);
      pending.emplace(job, std::move(reporter));
      merge_ready();
    }
    ++completed_;
    display.run_finished();
    return true;
  };

  // With MPI: the other ranks' runs, served from a thread of this rank (mpi_campaign.hpp), and
  // this rank's runs in flight, for the message when the job is ended.
  std::mutex local_mutex;
  std::set<int> local_in_flight;
  CampaignDistribution::Coordinator coordinator;
  coordinator.next_jobs = [&] {
    std::vector<int> jobs;
    if (stop.load() || cancelled()) return jobs;
    const int batch_size = remote_batch();
    const int first = next.fetch_add(batch_size);  // an index into the jobs to run, as on this rank's threads
    for (int i = first; i < std::min(to_run, first + batch_size); ++i) jobs.push_back(job_at(i));
    return jobs;
  };
  coordinator.take_outcomes = [&](int, std::vector<IsolatedRunOutcome>& outcomes) {
    for (IsolatedRunOutcome& outcome : outcomes)
      finish(outcome.job, [&](RunReporter& reporter, Metrics& metrics) { take_isolated_outcome(outcome, reporter, metrics); });
  };
  coordinator.lost_runs = [&](const std::map<int, std::vector<int>>& in_flight) {
    std::string text;
    auto add = [&](int rank, std::vector<int> jobs) {
      if (jobs.empty()) return;
      std::sort(jobs.begin(), jobs.end());
      text += std::string(text.empty() ? "" : "; ") + "rank " + std::to_string(rank) + ": ";
      // Consecutive runs of one sweep point as a range: "run 32-43".
      for (std::size_t i = 0; i < jobs.size();) {
        std::size_t last = i;
        while (last + 1 < jobs.size() && jobs[last + 1] == jobs[last] + 1 && job_point(jobs[last + 1]) == job_point(jobs[i]))
          ++last;
        text += (i ? ", " : "") + job_name(jobs[i]) + (last > i ? "-" + std::to_string(jobs[last] % runs_) : "");
        i = last + 1;
      }
    };
    for (const auto& [rank, jobs] : in_flight) add(rank, jobs);
    {
      std::lock_guard<std::mutex> lock(local_mutex);
      add(0, std::vector<int>(local_in_flight.begin(), local_in_flight.end()));
    }
    return "; runs lost (in flight): " + (text.empty() ? std::string("none") : text) + "; " +
           std::to_string(completed_.load()) + " of " + std::to_string(jobs_) + " runs completed; partial results in " +
           root_.string() + " (" + target_.string() + " left as it was)";
  };
  std::exception_ptr serving_failure;
  std::thread serving;
  if (distribution_ != nullptr) share_campaign();
  if (distribution_ != nullptr)
    serving = std::thread([&] {
      try {
        distribution_->serve(coordinator);
      } catch (...) {
        serving_failure = std::current_exception();
        stop.store(true);
      }
    });
  // Whatever happens here, the other ranks are told to stop before this frame goes.
  struct StopServing {
    std::thread& serving;
    std::atomic<bool>& stop;
    ~StopServing() {
      if (!serving.joinable()) return;
      stop.store(true);
      serving.join();
    }
  } stop_serving{serving, stop};

  const std::size_t memory_limit = memory_limit_bytes();
  if (options_.isolate) {
    // One thread forks and watches every worker (isolated_run.hpp): the host has no other
    // thread at a fork() (MPI, which has, refuses --isolate: check_distribution_options).
    std::vector<NodeOutput> outputs;  // each worker process's copy, reused from run to run there
    const IsolatedRunBody isolated_body = [this, &outputs](int job, const IsolatedRunChannel& channel,
                                                           RunReporter& reporter, Metrics& metrics) {
      run_job(job, reporter, metrics, outputs, &channel);
      // Recorded by the worker as soon as the run's files are written: the host hears of a
      // worker's runs only when its batch ends, and a kill must cost no more than the runs in flight.
      journal_->append_in_forked_process(journal_record(job, metrics, reporter));
    };
    std::vector<int> all_jobs = todo_jobs;  // --isolate's pool takes a list
    if (!resuming()) {
      all_jobs.resize(static_cast<std::size_t>(jobs_));
      std::iota(all_jobs.begin(), all_jobs.end(), 0);
    }
    IsolatedPoolCallbacks callbacks;
    callbacks.keep_starting = [&] { return !stop.load() && !cancelled(); };
    callbacks.run_ended = [&](IsolatedRunOutcome& outcome) {
      if (cancelled()) return false;
      return finish(outcome.job, [&](RunReporter& reporter, Metrics& metrics) {
        take_isolated_outcome(outcome, reporter, metrics);
      }, /*journaled=*/true);
    };
    callbacks.start_failed = [&](int job, std::exception_ptr error) {  // no worker process: the run fails with the reason
      return finish(job, [&](RunReporter&, Metrics&) { std::rethrow_exception(error); });
    };
    run_isolated_pool(all_jobs, isolated_batch(to_run), threads_, isolated_body, memory_limit, options_.cancel, callbacks);
  } else {
    auto worker = [&] {
      std::vector<NodeOutput> outputs;  // this thread's, reused from run to run
      while (!stop.load() && !cancelled()) {
        const int i = next.fetch_add(1);
        if (i >= to_run) break;
        const int job = job_at(i);
        if (distribution_ != nullptr) {
          std::lock_guard<std::mutex> lock(local_mutex);
          local_in_flight.insert(job);
        }
        const bool go_on =
            finish(job, [&](RunReporter& reporter, Metrics& metrics) { run_job(job, reporter, metrics, outputs); });
        if (distribution_ != nullptr) {
          std::lock_guard<std::mutex> lock(local_mutex);
          local_in_flight.erase(job);
        }
        if (!go_on) break;
      }
    };
    // Runs in flight leave a core idle (a single run, or fewer threads than CPUs): it takes the
    // first touch of the results' large blocks off the computing threads (first_touch_ahead.hpp).
    std::optional<FirstTouchAhead> first_touch;
    if (call_threads_ > 1 && FirstTouchAhead::available()) first_touch.emplace();
    run_on_threads(threads_, worker);
  }
  if (serving.joinable()) serving.join();  // every other rank has stopped: the staging folder is ours alone
  if (serving_failure) std::rethrow_exception(serving_failure);
  display_ = nullptr;
  for (const auto& [job, reporter] : pending)  // those after a run that did not complete
    if (reporter) merge(*reporter);
  pending.clear();
  std::sort(result.failures.begin(), result.failures.end(),
            [](const RunFailure& a, const RunFailure& b) { return a.job < b.job; });
  if (result.metrics.size() < static_cast<std::size_t>(jobs_) && !result.failures.empty())
    result.metrics.resize(std::max(result.metrics.size(), static_cast<std::size_t>(result.failures.back().job) + 1));
  for (std::size_t j = 0; j < result.metrics.size(); ++j)
    result.labels.push_back(g_.sweep ? g_.sweep->labels[j / static_cast<std::size_t>(runs_)] : std::string());

  for (const auto& w : warning_order) {
    const int count = warning_counts[w].second;
    std::string text = "node '" + w.first + "': " + w.second;
    if (jobs_ > 1) text += " (in " + std::to_string(count) + " of " + std::to_string(jobs_) + " runs)";
    result.warnings.push_back(text);
  }
  result.cancelled = cancelled() && failure == nullptr &&
                     result.runs_completed + static_cast<int>(result.failures.size()) < jobs_;
  if (failure) {
    journal_.reset();
    display.finish("");
    if (failures > 1) {
      try {
        std::rethrow_exception(failure);
      } catch (const RunError& e) {
        throw RunError(std::string(e.what()) + " (" + std::to_string(failures - 1) + " other run" +
                           (failures > 2 ? "s" : "") + " also failed)",
                       e.run(), e.node());
      }
    }
    std::rethrow_exception(failure);
  }
  if (!result.cancelled && !result.failures.empty() && result.runs_completed == 0) {
    // Nothing to summarize: a campaign that could not run at all, which must not replace the
    // results folder (exit 1, <folder>.failed).
    const RunFailure& first_failure = result.failures.front();
    const std::size_t count = result.failures.size();
    throw RunError(first_failure.message + (count > 1 ? " (all " + std::to_string(count) + " runs failed)" : std::string()),
                   first_failure.run, first_failure.node);
  }

  journal_.reset();
  if (!result.cancelled) sort_journal(root_ / kRunJournalName);  // the same whatever the schedule

  // Campaign-level summaries by the sinks (all runs, in order, with sweep labels).
  if (!result.cancelled) {
    for (int i : g_.order) {
      const ResolvedNode& node = g_.nodes[static_cast<std::size_t>(i)];
      if (node.kind != PluginKind::Sink) continue;
      CampaignSummary summary;
      const std::string prefix = node.name + ".";
      for (std::size_t j = 0; j < result.metrics.size(); ++j) {
        if (!result.metrics[j]) continue;  // a failed run: summaries are over the completed runs
        Metrics own;
        for (const auto& [name, value] : *result.metrics[j])
          if (name.compare(0, prefix.size(), prefix) == 0) own[name.substr(prefix.size())] = value;
        summary.runs.push_back(std::move(own));
        summary.labels.push_back(result.labels[j]);
      }
      RunContext context;
      context.node = node.name;
      context.seed = node_seed(master_seed_, node.name);
      context.run_index = -1;
      RunReporter reporter;
      context.reporter = &reporter;
      context.cancel = options_.cancel;
      context.output_directory = root_;
      try {
        node.library->create_as<Sink>(g_.parameters_at(i, 0))->summarize(summary, context);
      } catch (const std::exception& e) {
        throw RunError("campaign summary, node '" + node.name + "' (" + node.library->label() + "): " + e.what(), -1,
                       node.name);
      } catch (...) {
        throw RunError("campaign summary, node '" + node.name + "' (" + node.library->label() +
                           "): unknown exception (not derived from std::exception)",
                       -1, node.name);
      }
      for (const auto& w : reporter.warnings()) result.warnings.push_back("node '" + w.first + "': " + w.second);
      for (const auto& [name, value] : reporter.counters()) result.counters[name] += value;
    }
  }

  result.wall_time_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // Tables: per sweep point and for the whole experiment (completed runs only).
  std::vector<MetricsRow> all_rows;
  const std::string sweep_parameter =
      g_.sweep ? g_.nodes[static_cast<std::size_t>(g_.sweep->node)].name + "." + g_.sweep->parameter : std::string();
  for (int p = 0; p < points_; ++p) {
    std::vector<MetricsRow> rows;
    for (int r = 0; r < runs_; ++r) {
      const std::size_t j = static_cast<std::size_t>(p * runs_ + r);
      if (j >= result.metrics.size() || !result.metrics[j]) continue;
      MetricsRow row;
      row.run = r;
      row.metrics = &*result.metrics[j];
      if (g_.sweep) {
        row.sweep_point = p;
        row.sweep_value = g_.sweep->values[static_cast<std::size_t>(p)].to_string();
      }
      rows.push_back(row);
    }
    if (g_.sweep) {
      std::vector<MetricsRow> plain = rows;
      for (MetricsRow& row : plain) row.sweep_point = -1;
      write_text_file(point_directory(p) / "metrics.csv", metrics_csv(plain));
      write_text_file(point_directory(p) / "summary.json", summary_json(result, p * runs_, runs_));
    }
    all_rows.insert(all_rows.end(), rows.begin(), rows.end());
  }
  write_text_file(root_ / "metrics.csv", metrics_csv(all_rows, sweep_parameter));
  if (!result.failures.empty()) write_text_file(root_ / "failed_runs.csv", failed_runs_csv(result.failures, g_.sweep.has_value()));
  write_text_file(root_ / "summary.json", summary_json(result, 0, jobs_));
  write_text_file(root_ / "timing.json", timing_json(result));
  if (options_.profile) {
    std::vector<std::string> names, plugins;
    for (const ResolvedNode& n : g_.nodes) {
      names.push_back(n.name);
      plugins.push_back(n.library->name());
    }
    result.profile = summarize_profiles(profiles, names, plugins);
    write_text_file(root_ / "profile.csv", profile_csv(result.profile));
  }

  display.finish("");
  if (!options_.quiet)
    for (const std::string& w : result.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
}

}  // namespace

ExperimentResult run_validated_graph(const ValidatedGraph& graph, const RunOptions& options) {
  Campaign campaign(graph, options);
  return campaign.run();
}

ExperimentResult run_experiment(const fs::path& graph, const RunOptions& options) {
  std::vector<std::string> warnings;
  ValidatedGraph validated = load_graph(graph, options.sets, options.plugin_paths, &warnings);
  if (!options.quiet)
    for (const std::string& w : warnings) std::fprintf(stderr, "%s\n", w.c_str());
  return run_validated_graph(validated, options);
}

}  // namespace estgraph::framework
