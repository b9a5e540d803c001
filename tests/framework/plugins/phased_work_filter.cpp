// filter.phased_work: waits for given times inside named phases (estgraph/phase_timer.hpp) and
// returns the prior at every epoch (test plugin of the run profile): phase "outer" of outer_ms
// with phase "inner" of inner_ms nested in it, then rest_ms outside any phase. phase_name
// replaces "outer" (to test the host's check of phase names).
#include <estgraph/filter.hpp>
#include <estgraph/phase_timer.hpp>
#include <estgraph/plugin.hpp>

#include "prior_result.hpp"

#include <chrono>
#include <thread>

namespace {

void wait_ms(double ms) { std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(ms)); }

class PhasedWorkFilter : public estgraph::Filter {
 public:
  static estgraph::PluginManifest manifest() {
    estgraph::PluginManifest m;
    m.name = "filter.phased_work";
    m.kind = estgraph::PluginKind::Filter;
    m.version = "1.0.0";
    m.description = "Waits inside named phases, returns the prior (framework test plugin of --profile)";
    m.parameters.real("outer_ms", 20.0, "ms", "Time in phase 'outer', the inner phase included", 0.0)
        .real("inner_ms", 8.0, "ms", "Time in phase 'outer/inner'", 0.0)
        .real("rest_ms", 5.0, "ms", "Time after the phases, in no phase", 0.0)
        .string("phase_name", "outer", "Name of the outer phase");
    return m;
  }
  explicit PhasedWorkFilter(const estgraph::Parameters& p)
      : outer_ms_(p.real("outer_ms")), inner_ms_(p.real("inner_ms")), rest_ms_(p.real("rest_ms")),
        phase_name_(p.string("phase_name")) {}

  void run(const estgraph::Model& model, const estgraph::RunContext&, estgraph::FilterResult& r) override {
    {
      const estgraph::PhaseTimer outer(phase_name_.c_str());
      {
        const estgraph::PhaseTimer inner("inner");
        wait_ms(inner_ms_);
      }
      wait_ms(outer_ms_ - inner_ms_);
    }
    wait_ms(rest_ms_);
    fill_with_prior(model, r);
  }

 private:
  double outer_ms_, inner_ms_, rest_ms_;
  std::string phase_name_;
};

}  // namespace

ESTGRAPH_PLUGIN(PhasedWorkFilter)
