#pragma once
/// \file campaign_distribution.hpp
/// A campaign shared out among several processes (MPI ranks: mpi_campaign.hpp; the runner sees
/// only this interface, so it builds without MPI). Rank 0, the coordinator, owns the results
/// folder: it creates the staging folder, hands out run indices in small batches on request,
/// computes runs itself on its own threads meanwhile, merges every run's outcome and writes the
/// summaries. The other ranks run the batches they are given, write each run's own files into
/// the shared staging folder, and send each run's outcome (run_outcome_codec.hpp: metrics as
/// their bits, warnings, counters, or the failure) to rank 0 with their next request.

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "estgraph/framework/isolated_run.hpp"

namespace estgraph::framework {

class CampaignDistribution {
 public:
  virtual ~CampaignDistribution();

  virtual int rank() const = 0;
  virtual int ranks() const = 0;
  bool coordinator() const { return rank() == 0; }

  /// Collective: every rank passes what keeps it from going on ("" if nothing); every rank gets
  /// every rank's, indexed by rank, so that rank 0 alone can report them.
  virtual std::vector<std::string> gather_problems(const std::string& mine) = 0;
  /// Collective: rank 0's `text` on every rank (the others' argument is ignored).
  virtual std::string broadcast(const std::string& text) = 0;

  /// What rank 0 does with the other ranks' requests (called from the serving thread).
  struct Coordinator {
    /// The next batch of jobs for a rank; empty: no more (the rank stops).
    std::function<std::vector<int>()> next_jobs;
    /// The outcomes a rank reported, in the order it ran them.
    std::function<void(int rank, std::vector<IsolatedRunOutcome>& outcomes)> take_outcomes;
    /// For the message when the launcher ends the job (a rank died): "; runs lost (in flight):
    /// rank 1: run 31; rank 0: run 33; 30 of 50 runs completed; partial results in ...", from the
    /// jobs each other rank had been given and not reported.
    std::function<std::string(const std::map<int, std::vector<int>>& in_flight_by_rank)> lost_runs;
  };
  /// Rank 0: serves the other ranks until each has called finished(); throws Error on a
  /// communication failure or a malformed report.
  virtual void serve(const Coordinator& coordinator) = 0;

  /// Other ranks (any thread; serialized inside): sends the encoded outcomes of the previous
  /// batch (empty before the first) and returns the next batch, empty when there is no more.
  virtual std::vector<int> exchange(const std::string& outcomes) = 0;
  /// Other ranks: tells rank 0 this rank is done (every thread's exchange returned empty).
  virtual void finished() = 0;
};

}  // namespace estgraph::framework
