// filter.throwing: throws on purpose, to check that the host reports the plugin by name and
// survives (test plugin); it can also crash its process (segfault, abort, exit) in one run, to
// check --isolate. Its messages start with its own label, as the SDK's plugins' do
// (node_label()): the host must print the plugin's name once, not twice.
#include <estgraph/error.hpp>
#include <estgraph/filter.hpp>
#include <estgraph/plugin.hpp>

#include "prior_result.hpp"
#include <csignal>
#include <cstdlib>
#include <stdexcept>

namespace {

class ThrowingFilter : public estgraph::Filter {
 public:
  static estgraph::PluginManifest manifest() {
    estgraph::PluginManifest m;
    m.name = "filter.throwing";
    m.kind = estgraph::PluginKind::Filter;
    m.version = "6.6.6";
    m.description = "Throws from its constructor or run() (framework test plugin)";
    m.parameters.choice("where", "run", {"constructor", "run"}, "Where to throw")
        .choice("exception", "numerical", {"numerical", "std", "unknown"},
                "NumericalError, std::runtime_error or a non-std exception (an int)")
        .integer("run", -1, "", "Throw only in this run (-1: every run, unless runs is given)", -1)
        .vector("runs", Eigen::VectorXd(), "", "Throw only in these runs (replaces run when not empty)")
        .integer("crash_run", -1, "", "Crash the process in this run (-1: never)", -1)
        .choice("crash", "segfault", {"segfault", "abort", "exit"},
                "How to crash in crash_run: SIGSEGV, abort() or exit(7)");
    return m;
  }
  explicit ThrowingFilter(const estgraph::Parameters& p)
      : node_(p.node()), exception_(p.string("exception")), run_(static_cast<int>(p.integer("run"))),
        runs_(p.vector("runs")), crash_run_(static_cast<int>(p.integer("crash_run"))), crash_(p.string("crash")) {
    if (p.string("where") == "constructor") raise(-1);
  }
  void run(const estgraph::Model& model, const estgraph::RunContext& context, estgraph::FilterResult& r) override {
    if (context.run_index == crash_run_) crash();
    if (throws_in(context.run_index)) raise(context.run_index);
    fill_with_prior(model, r);  // other runs: a well-formed result
  }

 private:
  bool throws_in(int run) const {
    if (runs_.size() == 0) return run_ < 0 || run == run_;
    for (Eigen::Index i = 0; i < runs_.size(); ++i)
      if (runs_(i) == run) return true;
    return false;
  }
  [[noreturn]] void crash() const {
    if (crash_ == "abort") std::abort();
    if (crash_ == "exit") std::exit(7);
    // What a stray pointer does, without undefined behaviour in the test. The default action
    // first: under AddressSanitizer (the sanitizer suite) its SIGSEGV handler would print a
    // report and abort, and the run would die of SIGABRT instead.
    std::signal(SIGSEGV, SIG_DFL);
    std::raise(SIGSEGV);
    std::abort();
  }
  void raise(int run) const {
    const std::string what = estgraph::node_label("filter.throwing", node_) + ": deliberate failure" + (run >= 0 ? " in run " + std::to_string(run) : std::string());
    if (exception_ == "numerical") throw estgraph::NumericalError(what + ": covariance not positive definite at epoch 7");
    if (exception_ == "std") throw std::runtime_error(what + " (std::runtime_error)");
    throw 42;
  }
  std::string node_;
  std::string exception_;
  int run_;
  Eigen::VectorXd runs_;
  int crash_run_;
  std::string crash_;
};

}  // namespace

ESTGRAPH_PLUGIN(ThrowingFilter)
