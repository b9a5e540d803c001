#pragma once
/// \file run_outcome_codec.hpp
/// What a run that ran elsewhere reports to the process that merges the campaign: a forked
/// worker of --isolate (isolated_run.hpp) through its pipe, an MPI rank (mpi_campaign.hpp) in
/// its messages. A stream of frames, one tag byte and the tag's fields:
///
///     'J' int32 job                   a run starts (one per run, first)
///     'N' int32 node                  a node of it starts (only --isolate sends these)
///     'R' metrics, warnings, counters the run completed
///     'F' int32 run, node, message    the run threw (RunError's run and node, or -1 and "")
///     'D' int32 node, message         its worker process died in node `node` (-1: none yet),
///                                     e.g. "killed by signal 11 (SIGSEGV)" (an MPI rank's
///                                     --isolate worker, passed on to rank 0)
///
/// Strings are a uint32 length and the bytes; numbers their native bytes: the metrics arrive
/// with their exact bits, which is what makes a campaign's summaries identical whatever process
/// ran its runs. Sender and receiver must be the same binary on the same architecture.

#include <string>
#include <vector>

#include "estgraph/sink.hpp"
#include "estgraph/framework/isolated_run.hpp"
#include "estgraph/framework/run_reporter.hpp"

namespace estgraph::framework {

std::string encode_run_started(int job);
std::string encode_node_started(int node);
std::string encode_run_completed(const Metrics& metrics, const RunReporter& reporter);
std::string encode_run_threw(int run, const std::string& node, const std::string& message);
std::string encode_run_died(int node, const std::string& message);
/// The frames of an outcome that ended ('J' and 'R', 'F' or 'D').
std::string encode_run_outcome(const IsolatedRunOutcome& outcome);

/// Appends one outcome per 'J' frame of `data` to `outcomes` (status Died until its 'R', 'F'
/// or 'D' frame arrives, so the last one stays Died if its run did not end); false if the
/// stream is cut short or malformed. `every_run_ended`, if given: whether each run's 'J' was
/// followed by its end.
bool decode_run_outcomes(const std::string& data, std::vector<IsolatedRunOutcome>& outcomes,
                         bool* every_run_ended = nullptr);

}  // namespace estgraph::framework
