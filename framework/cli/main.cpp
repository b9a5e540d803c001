// estgraph: command-line front end of the host runtime.
//   estgraph plugins [--schemas]
//   estgraph describe <plugin>
//   estgraph validate <graph.yaml> [--set node.param=value]...
//   estgraph run <graph.yaml> [--out DIR] [--runs N] [--threads N] [--seed S] [--set ...]... [--quiet]
//                [--fail-fast] [--isolate [--max-memory MIB]] [--profile] [--fresh]
//   estgraph run --resume DIR [--threads N] [--isolate ...] [--retry-failed] [--profile] [--quiet]
// A run writes its results folder beside DIR and replaces DIR only when it completes, and only
// if DIR is absent, empty or estgraph's own (staged_results_folder.hpp); there is no --force,
// since estgraph never deletes what it did not write.
// Exit codes (docs/campaigns.md): 0 success, 1 the campaign could not run (with --fail-fast: a
// run failed), 2 configuration, validation or usage error, 3 the campaign ran to its end but
// some runs failed (results folder written, failed_runs.csv lists them), 130 interrupted.

#include <CLI/CLI.hpp>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>

#include "estgraph/framework/campaign_resume.hpp"
#include "estgraph/framework/close_names.hpp"
#include "estgraph/framework/experiment_runner.hpp"
#include "estgraph/framework/graph_validation.hpp"
#include "estgraph/framework/mpi_campaign.hpp"
#include "estgraph/framework/mpi_launch.hpp"
#include "estgraph/framework/plugin_registry.hpp"
#include "estgraph/framework/progress_display.hpp"
#include "estgraph/framework/run_failure.hpp"
#include "estgraph/framework/run_heap.hpp"
#include "estgraph/version.hpp"

namespace fw = estgraph::framework;
namespace fs = std::filesystem;

namespace {

constexpr int kExitRuntimeError = 1;
constexpr int kExitConfigError = 2;
constexpr int kExitSomeRunsFailed = 3;
constexpr int kExitInterrupted = 130;

std::atomic<bool> g_cancel{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the SIGINT handler needs a lock-free flag");

extern "C" void on_interrupt(int) {
  g_cancel.store(true);
  std::signal(SIGINT, SIG_DFL);  // a second Ctrl-C terminates at once
}

std::vector<fs::path> as_paths(const std::vector<std::string>& texts) {
  return std::vector<fs::path>(texts.begin(), texts.end());
}

std::string default_text(const estgraph::ParameterSpec& spec) {
  if (spec.required) return "required";
  if (!spec.default_value || spec.default_value->is_null()) return "optional (default: none)";
  std::string text = spec.default_value->to_string();
  if (text.size() > 60) text = text.substr(0, 57) + "...";
  return "default " + text;
}

void print_schema(const estgraph::PluginManifest& manifest, std::ostream& out, const std::string& indent) {
  const auto& specs = manifest.parameters.specs();
  if (specs.empty()) {
    out << indent << "(no parameters)\n";
    return;
  }
  for (const estgraph::ParameterSpec& spec : specs) {
    out << indent << spec.name << ": " << fw::describe_parameter_type(spec);
    if (!spec.unit.empty()) out << ", unit " << spec.unit;
    out << ", " << default_text(spec) << "\n";
    if (!spec.doc.empty()) out << indent << "    " << spec.doc << "\n";
  }
}

void print_refusals(const fw::PluginRegistry& registry) {
  for (const fw::PluginRefusal& refusal : registry.refusals()) std::cerr << "refused: " << refusal.reason << "\n";
  for (const std::string& note : registry.shadowed()) std::cerr << "note: " << note << "\n";
  if (const std::string insecure = registry.insecure_warning(); !insecure.empty())
    std::cerr << "warning: " << insecure << "\n";
}

int command_plugins(const std::vector<std::string>& plugin_paths, bool schemas) {
  fw::PluginRegistry registry(fw::plugin_search_path({}, as_paths(plugin_paths)));
  if (registry.libraries().empty()) {
    std::string folders;
    for (const fs::path& p : registry.search_path()) folders += "\n  " + p.string();
    std::cout << "no plugins found; searched:" << (folders.empty() ? std::string(" (no folders)") : folders) << "\n";
  } else {
    std::size_t w_name = 4, w_kind = 4, w_version = 7, w_description = 11;
    for (const auto& [name, library] : registry.libraries()) {
      w_name = std::max(w_name, name.size());
      w_kind = std::max(w_kind, std::string(estgraph::plugin_kind_name(library->manifest().kind)).size());
      w_version = std::max(w_version, library->manifest().version.size());
      w_description = std::max(w_description, std::min<std::size_t>(library->manifest().description.size(), 70));
    }
    auto cell = [](std::string text, std::size_t width) {
      if (text.size() > width) text = text.substr(0, width - 3) + "...";
      return text + std::string(width - text.size() + 2, ' ');
    };
    std::cout << cell("NAME", w_name) << cell("KIND", w_kind) << cell("VERSION", w_version)
              << cell("DESCRIPTION", w_description) << "LIBRARY\n";
    for (const auto& [name, library] : registry.libraries()) {
      const estgraph::PluginManifest& m = library->manifest();
      std::cout << cell(name, w_name) << cell(estgraph::plugin_kind_name(m.kind), w_kind) << cell(m.version, w_version)
                << cell(m.description, w_description) << library->path().string() << "\n";
      if (schemas) {
        print_schema(m, std::cout, "    ");
        std::cout << "\n";
      }
    }
  }
  print_refusals(registry);
  return 0;
}

int command_describe(const std::vector<std::string>& plugin_paths, const std::string& name) {
  fw::PluginRegistry registry(fw::plugin_search_path({}, as_paths(plugin_paths)));
  fw::PluginLibraryPtr library = registry.find(name);
  if (!library) {
    std::cerr << "error: " << registry.unknown_plugin_message(name) << "\n";
    return kExitConfigError;
  }
  const estgraph::PluginManifest& m = library->manifest();
  std::cout << m.name << " " << m.version << " (" << estgraph::plugin_kind_name(m.kind) << ")\n";
  if (!m.description.empty()) std::cout << "  " << m.description << "\n";
  std::cout << "  library: " << library->path().string() << "\n";
  const estgraph_plugin_handshake& h = library->handshake();
  std::cout << "  built with: SDK ABI " << h.abi_version << ", API " << h.api_major << "." << h.api_minor << ", Eigen "
            << h.eigen_world << "." << h.eigen_major << "." << h.eigen_minor << ", EIGEN_MAX_ALIGN_BYTES "
            << h.eigen_max_align_bytes << ", SIMD " << fw::simd_flags_name(h.simd_flags) << "\n";
  std::cout << "parameters:\n";
  print_schema(m, std::cout, "  ");
  return 0;
}

int report_graph_error(const estgraph::ConfigError& e) {
  if (dynamic_cast<const fw::GraphError*>(&e) != nullptr)
    std::cerr << e.what() << "\n";
  else
    std::cerr << "error: " << e.what() << "\n";
  return kExitConfigError;
}

int command_validate(const std::vector<std::string>& plugin_paths, const std::string& graph_file,
                     const std::vector<std::string>& sets) {
  try {
    std::vector<std::string> warnings;
    fw::ValidatedGraph graph = fw::load_graph(graph_file, sets, as_paths(plugin_paths), &warnings);
    for (const std::string& w : warnings) std::cerr << w << "\n";
    std::cout << graph_file << ": valid — " << graph.nodes.size() << " nodes, " << graph.graph.edges.size()
              << " edges; " << fw::experiment_mode_name(graph.mode) << ", " << graph.runs << " run"
              << (graph.runs == 1 ? "" : "s");
    if (graph.sweep) std::cout << " x " << graph.sweep->values.size() << " sweep values";
    std::cout << ", seed " << graph.seed << "\n";
    return 0;
  } catch (const estgraph::ConfigError& e) {
    return report_graph_error(e);
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitConfigError;
  }
}

/// --seed as the graph's experiment.seed takes it: a non-negative integer (CLI11 alone would
/// wrap "-5" to 2^64 - 5). Returns the reason if `text` is not one.
std::string parse_seed(const std::string& text, std::uint64_t& seed) {
  const bool digits = !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
  if (!digits) return "--seed: expected an integer >= 0, got " + text;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), seed);
  if (error != std::errc() || end != text.data() + text.size())
    return "--seed: " + text + " is too large (at most " + std::to_string(std::numeric_limits<std::uint64_t>::max()) + ")";
  return {};
}

std::string wall_time(double seconds) {
  if (seconds >= 60) return fw::ProgressDisplay::format_duration(seconds);
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2f s", seconds);
  return buffer;
}

struct RunArguments {
  std::string graph;
  std::string out;
  std::optional<int> runs, threads;
  std::optional<std::uint64_t> seed;
  std::vector<std::string> sets;
  bool quiet = false;
  bool fail_fast = false;
  bool isolate = false;
  bool profile = false;
  std::optional<long long> max_memory_mib;
  std::string resume;
  bool retry_failed = false;
  bool fresh = false;
};

/// A rank other than 0 of an MPI job: computes what rank 0 gives it and prints nothing but its
/// own fatal error, prefixed with its rank. A configuration error is every rank's (the same
/// options, the same graph), and a rank that resolved the graph differently is named by rank 0:
/// rank 0 reports those, and this rank ends with 0 so that the launcher passes rank 0's status on.
/// `base`: the results folder, runs and seed (given, or a resumed campaign's).
int run_as_other_rank(const fw::ValidatedGraph& graph, const RunArguments& a, const fw::RunOptions& base,
                      fw::CampaignDistribution& mpi) {
  fw::RunOptions options;
  options.output_directory = base.output_directory;
  options.runs = base.runs;
  options.threads = a.threads;
  options.seed = base.seed;
  options.quiet = true;
  options.fail_fast = a.fail_fast;
  options.isolate = a.isolate;
  options.max_memory_mib = a.max_memory_mib;
  options.distribution = &mpi;
  try {
    fw::run_validated_graph(graph, options);
    return 0;
  } catch (const estgraph::ConfigError&) {
    return 0;  // the same on rank 0, which reports it
  } catch (const std::exception& e) {
    std::cerr << "rank " << mpi.rank() << ": error: " << e.what() << "\n";
    return kExitRuntimeError;
  }
}

/// Whether every rank of an MPI job loaded the graph. Rank 0 alone reports: its own message, or
/// the other ranks' (prefixed with the rank). Returns the exit code, or -1 if every rank is
/// ready; ranks other than 0 end with 0, so that the launcher passes rank 0's status on.
int agree_on_graph(fw::CampaignDistribution& mpi, const std::string& error, int error_code) {
  const std::vector<std::string> problems = mpi.gather_problems(error);
  const bool any = std::any_of(problems.begin(), problems.end(), [](const std::string& p) { return !p.empty(); });
  if (!any) return -1;
  if (mpi.rank() != 0) return 0;
  if (!problems[0].empty()) {
    std::cerr << problems[0];
    return error_code;
  }
  for (std::size_t r = 1; r < problems.size(); ++r)
    if (!problems[r].empty()) std::cerr << "rank " << r << ": " << problems[r];
  std::cerr << "error: MPI rank(s) above could not load the graph; every rank must see the same graph, input files "
               "and plugins\n";
  return kExitConfigError;
}

/// What --resume continues, as every rank of an MPI job needs it: the stored graph and how it
/// was run. `folder` (the campaign's own folder) is rank 0's alone.
struct ResumeSpec {
  std::string graph_text;
  fs::path graph_file;
  std::vector<std::string> overrides;
  std::vector<fs::path> search;
  fs::path target;
  fs::path folder;
  std::optional<int> runs;
  std::optional<std::uint64_t> seed;
};

void put_field(std::string& out, const std::string& field) { out += std::to_string(field.size()) + "\n" + field; }

std::string get_field(const std::string& in, std::size_t& at) {
  const std::size_t newline = in.find('\n', at);
  const std::size_t size = std::stoul(in.substr(at, newline - at));
  at = newline + 1 + size;
  return in.substr(newline + 1, size);
}

std::string encode_resume_spec(const ResumeSpec& spec) {
  std::string out;
  put_field(out, spec.graph_text);
  put_field(out, spec.graph_file.string());
  put_field(out, spec.target.string());
  put_field(out, std::to_string(*spec.runs));
  put_field(out, std::to_string(*spec.seed));
  put_field(out, std::to_string(spec.overrides.size()));
  for (const std::string& o : spec.overrides) put_field(out, o);
  put_field(out, std::to_string(spec.search.size()));
  for (const fs::path& p : spec.search) put_field(out, p.string());
  return out;
}

ResumeSpec decode_resume_spec(const std::string& in) {
  ResumeSpec spec;
  std::size_t at = 0;
  spec.graph_text = get_field(in, at);
  spec.graph_file = get_field(in, at);
  spec.target = get_field(in, at);
  spec.runs = std::stoi(get_field(in, at));
  spec.seed = std::stoull(get_field(in, at));
  for (std::size_t n = std::stoul(get_field(in, at)); n > 0; --n) spec.overrides.push_back(get_field(in, at));
  for (std::size_t n = std::stoul(get_field(in, at)); n > 0; --n) spec.search.emplace_back(get_field(in, at));
  return spec;
}

/// --resume: the campaign to continue and the options it was started with (those given on
/// the command line replace them, and the runner refuses if they differ); nullopt when DIR
/// holds a completed campaign (said on stdout).
std::optional<ResumeSpec> find_resume(const std::vector<std::string>& plugin_paths, const RunArguments& a) {
  const fw::ResumeLookup lookup = fw::find_resumable_campaign(a.resume);
  if (lookup.complete) {
    if (!a.quiet)
      std::cout << a.resume << " holds a completed campaign: nothing to resume (run the graph again to start anew)\n";
    return std::nullopt;
  }
  const fw::ResumableCampaign& c = lookup.campaign;
  if (!a.graph.empty()) {
    std::error_code ec;
    if (!fs::equivalent(a.graph, c.graph_file, ec))
      throw estgraph::ConfigError("--resume " + a.resume + ": the campaign there was started from " +
                                  c.graph_file.string() + ", not " + a.graph +
                                  "; leave the graph out (--resume takes it from the results folder)");
  }
  const std::vector<std::string> changes = fw::graph_file_changes(c);
  if (!changes.empty()) {
    std::string listing;
    for (const std::string& line : changes) listing += "\n  " + line;
    throw estgraph::ConfigError("cannot resume " + c.folder.string() + ": its graph " + c.graph_file.string() +
                                " changed since the campaign started (--- as started, stored in " +
                                (c.folder / "graph.yaml").string() + "; +++ now):" + listing +
                                "\nrestore the graph to resume, or run the changed graph as a new campaign");
  }
  ResumeSpec spec;
  spec.graph_text = c.graph_text;
  spec.graph_file = c.graph_file;
  spec.overrides = a.sets.empty() ? c.overrides : a.sets;
  spec.search = c.plugin_folders;  // where the campaign found its plugins, first
  for (const fs::path& p : as_paths(plugin_paths)) spec.search.push_back(p);
  spec.target = c.target;
  spec.folder = c.folder;
  spec.runs = a.runs ? a.runs : std::optional<int>(c.runs);
  spec.seed = a.seed ? a.seed : std::optional<std::uint64_t>(c.seed);
  return spec;
}

/// The stored graph of `spec`, and the options that continue its campaign.
void load_resume(const ResumeSpec& spec, bool print_warnings, fw::ValidatedGraph& graph, fw::RunOptions& options) {
  std::vector<std::string> warnings;
  graph = fw::load_graph_text(spec.graph_text, spec.graph_file, spec.overrides, spec.search, &warnings);
  if (print_warnings)
    for (const std::string& w : warnings) std::cerr << w << "\n";
  options.output_directory = spec.target;
  options.resume_folder = spec.folder;
  options.runs = spec.runs;
  options.seed = spec.seed;
}

int command_run(const std::vector<std::string>& plugin_paths, const RunArguments& a) {
  // Several processes of an MPI job: one campaign shared among them (mpi_campaign.hpp).
  const fw::MpiLaunch launch = fw::detect_mpi_launch();
  std::unique_ptr<fw::CampaignDistribution> mpi;
  if (launch.processes > 1) {
    if (!fw::built_with_mpi()) {
      if (launch.rank <= 0) std::cerr << "error: " << fw::mpi_launch_without_mpi_message(launch) << "\n";
      return kExitConfigError;
    }
    // Refused before MPI starts, by rank 0 alone; the others end with 0 (mpirun passes rank 0's
    // status on).
    if (a.isolate) {
      if (launch.rank <= 0) std::cerr << "error: " << fw::mpi_isolate_message() << "\n";
      return launch.rank <= 0 ? kExitConfigError : 0;
    }
    try {
      mpi = fw::start_mpi_campaign();
    } catch (const std::exception& e) {
      std::cerr << (launch.rank > 0 ? "rank " + std::to_string(launch.rank) + ": " : std::string()) << "error: "
                << e.what() << "\n";
      return kExitRuntimeError;
    }
  }
  const int rank = mpi ? mpi->rank() : 0;
  fw::ValidatedGraph graph;
  fw::RunOptions options;
  options.output_directory = a.out;
  options.runs = a.runs;
  options.seed = a.seed;
  std::string error;
  const int error_code = kExitConfigError;
  // --resume: rank 0 finds the campaign and tells the other ranks what to load (they must not
  // look for it themselves: rank 0 takes the folder over).
  std::optional<ResumeSpec> resume;
  if (!a.resume.empty() && rank == 0) {
    try {
      resume = find_resume(plugin_paths, a);
    } catch (const estgraph::ConfigError& e) {
      if (mpi) mpi->broadcast("");  // the other ranks stop
      return report_graph_error(e);
    } catch (const std::exception& e) {
      if (mpi) mpi->broadcast("");
      std::cerr << "error: " << e.what() << "\n";
      return kExitConfigError;
    }
    if (mpi) mpi->broadcast(resume ? encode_resume_spec(*resume) : std::string());
    if (!resume) return 0;
  } else if (!a.resume.empty()) {
    const std::string spec = mpi->broadcast("");
    if (spec.empty()) return 0;  // rank 0 says why
    resume = decode_resume_spec(spec);
  }
  {
    std::ostringstream messages;
    try {
      if (resume) {
        load_resume(*resume, rank == 0, graph, options);
        if (rank != 0) options.resume_folder.clear();  // rank 0's to take over
      } else {
        std::vector<std::string> warnings;
        graph = fw::load_graph(a.graph, a.sets, as_paths(plugin_paths), &warnings);
        if (rank == 0)
          for (const std::string& w : warnings) std::cerr << w << "\n";
      }
    } catch (const estgraph::ConfigError& e) {
      if (dynamic_cast<const fw::GraphError*>(&e) != nullptr)
        messages << e.what() << "\n";
      else
        messages << "error: " << e.what() << "\n";
    } catch (const std::exception& e) {
      messages << "error: " << e.what() << "\n";
    }
    error = messages.str();
  }
  if (mpi) {
    if (const int code = agree_on_graph(*mpi, error, error_code); code >= 0) return code;
  } else if (!error.empty()) {
    std::cerr << error;
    return error_code;
  }
  if (rank != 0) return run_as_other_rank(graph, a, options, *mpi);
  options.threads = a.threads;
  options.retry_failed = a.retry_failed;
  options.fresh = a.fresh;
  options.quiet = a.quiet;
  options.fail_fast = a.fail_fast;
  options.isolate = a.isolate;
  options.profile = a.profile;
  options.max_memory_mib = a.max_memory_mib;
  options.cancel = &g_cancel;
  options.distribution = mpi.get();
  std::signal(SIGINT, on_interrupt);
  try {
    const fw::ExperimentResult result = fw::run_validated_graph(graph, options);
    std::signal(SIGINT, SIG_DFL);
    if (result.cancelled) {
      std::cerr << "interrupted: " << result.runs_completed << " of " << result.runs_requested
                << " runs completed; partial results and error.txt in " << result.output_directory.string() << " ("
                << result.requested_directory.string() << " left as it was); continue with 'estgraph run --resume "
                << result.requested_directory.string() << "'\n";
      return kExitInterrupted;
    }
    if (!a.quiet)
      std::cout << "wrote " << result.output_directory.string() << ": " << result.runs_completed << " run"
                << (result.runs_completed == 1 ? "" : "s")
                << (result.runs_resumed > 0 ? " (" + std::to_string(result.runs_resumed) + " resumed)" : std::string())
                << " in " << wall_time(result.wall_time_seconds)
                << (mpi ? " on " + std::to_string(mpi->ranks()) + " MPI ranks" : std::string()) << "\n";
    if (!a.quiet && a.profile) std::cout << fw::profile_table(result.profile, result.runs_completed);
    if (!result.failures.empty()) {
      // Last line, also with --quiet: the campaign's result is incomplete.
      std::cout.flush();
      std::cerr << fw::failed_runs_line(result.failures, result.runs_requested) << "\n";
      return kExitSomeRunsFailed;
    }
    return 0;
  } catch (const fw::RunError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitRuntimeError;
  } catch (const estgraph::ConfigError& e) {
    return report_graph_error(e);
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitRuntimeError;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"estgraph " ESTGRAPH_VERSION_STRING
               " — state estimation and calibration experiments from YAML graphs.\n"
               "Plugins are searched in the graph's plugin_paths, --plugin-path folders, $ESTGRAPH_PLUGIN_PATH "
               "(colon-separated), then the built-in plugin folder.",
               "estgraph"};
  app.set_version_flag("--version", ESTGRAPH_VERSION_STRING);
  app.require_subcommand(1);
  app.fallthrough();
  std::vector<std::string> plugin_paths;
  app.add_option("--plugin-path", plugin_paths, "Extra plugin folder (repeatable)")->type_name("DIR");

  CLI::App* plugins = app.add_subcommand("plugins", "List the plugins found: name, kind, version, description, library");
  bool schemas = false;
  plugins->add_flag("--schemas", schemas, "Also print each plugin's parameter schema");

  CLI::App* describe = app.add_subcommand("describe", "Print a plugin's manifest and parameter schema");
  std::string plugin_name;
  describe->add_option("plugin", plugin_name, "Plugin name, e.g. filter.ukf")->required();

  CLI::App* validate = app.add_subcommand("validate", "Check a graph (plugins, parameters, edges) without running it");
  std::string validate_graph;
  std::vector<std::string> validate_sets;
  validate->add_option("graph", validate_graph, "Graph file (YAML)")->required();
  validate->add_option("--set", validate_sets, "Override a parameter: node.param=value (value in YAML)")
      ->type_name("NODE.PARAM=VALUE");

  CLI::App* run = app.add_subcommand("run", "Run an experiment and write its results folder");
  RunArguments run_arguments;
  int runs = 0, threads = -1;
  std::string seed;
  run->add_option("graph", run_arguments.graph, "Graph file (YAML); not needed with --resume");
  run->add_option("--out", run_arguments.out, "Results folder (default: the graph's outputs.directory)")->type_name("DIR");
  CLI::Option* runs_option =
      run->add_option("--runs", runs, "Number of Monte Carlo runs (overrides experiment.runs; at most " +
                                           std::to_string(fw::kMaxCampaignRuns) + ")")
          ->check(CLI::Range(1, std::numeric_limits<int>::max()));
  CLI::Option* threads_option =
      run->add_option("--threads", threads, "Worker threads (0 = all cores; overrides experiment.threads)")
          ->check(CLI::Range(0, 4096));
  CLI::Option* seed_option =
      run->add_option("--seed", seed, "Master seed, an integer >= 0 (overrides experiment.seed)")->type_name("SEED");
  run->add_option("--set", run_arguments.sets, "Override a parameter: node.param=value (value in YAML)")
      ->type_name("NODE.PARAM=VALUE");
  run->add_flag("--quiet,-q", run_arguments.quiet, "No progress display and no warnings");
  run->add_flag("--fail-fast", run_arguments.fail_fast,
                "Stop at the first failed run and keep the results folder as it was (default: record the failed "
                "run, go on, exit 3)");
  run->add_flag("--isolate", run_arguments.isolate,
                "Run each run in a forked worker process: a crash (signal, exit(), memory limit) fails that run only");
  CLI::Option* resume_option =
      run->add_option("--resume", run_arguments.resume,
                      "Continue the killed or interrupted campaign of results folder DIR: its completed runs are "
                      "kept, the rest run (the graph, runs, seed and --set are those it was started with)")
          ->type_name("DIR");
  run->add_flag("--retry-failed", run_arguments.retry_failed,
                "With --resume: run the runs that failed again (by default they stay failed)")
      ->needs(resume_option);
  run->add_flag("--fresh", run_arguments.fresh,
                "Start over even if a killed campaign of the results folder left completed runs (deletes them)")
      ->excludes(resume_option);
  run->add_flag("--profile", run_arguments.profile,
                "Time every node call and the phases plugins mark: profile.csv in the results folder, a table at "
                "the end (not with --quiet); docs/profiling.md");
  long long max_memory = 0;
  CLI::Option* max_memory_option =
      run->add_option("--max-memory", max_memory, "With --isolate: address-space limit per worker, MiB (RLIMIT_AS)")
          ->type_name("MIB")
          ->check(CLI::Range(1LL, 1LL << 40));

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "error: " << e.what() << " (see 'estgraph --help')\n";
    return kExitConfigError;
  }

  try {
    if (plugins->parsed()) return command_plugins(plugin_paths, schemas);
    if (describe->parsed()) return command_describe(plugin_paths, plugin_name);
    if (validate->parsed()) return command_validate(plugin_paths, validate_graph, validate_sets);
    if (run->parsed()) {
      if (run_arguments.graph.empty() && run_arguments.resume.empty()) {
        std::cerr << "error: run: a graph file is required (or --resume DIR) (see 'estgraph run --help')\n";
        return kExitConfigError;
      }
      if (!run_arguments.resume.empty() && !run_arguments.out.empty()) {
        std::cerr << "error: --resume DIR continues the campaign of results folder DIR; --out cannot move it (see "
                     "'estgraph run --help')\n";
        return kExitConfigError;
      }
      if (runs_option->count() > 0) run_arguments.runs = runs;
      if (threads_option->count() > 0) run_arguments.threads = threads;
      if (max_memory_option->count() > 0) run_arguments.max_memory_mib = max_memory;
      if (seed_option->count() > 0) {
        std::uint64_t value = 0;
        const std::string problem = parse_seed(seed, value);
        if (!problem.empty()) {
          std::cerr << "error: " << problem << " (see 'estgraph --help')\n";
          return kExitConfigError;
        }
        run_arguments.seed = value;
      }
      fw::adopt_run_heap_policy(run_arguments.max_memory_mib.has_value());
      return command_run(plugin_paths, run_arguments);
    }
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitRuntimeError;
  }
  return kExitConfigError;
}
