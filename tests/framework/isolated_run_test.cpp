// The worker pool of --isolate (isolated_run.hpp) on its own: every job ends exactly once, a
// dead worker fails its run in flight only and its other runs go to a new worker, and the pool
// refuses to fork beside another thread.
#include <gtest/gtest.h>

#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdlib>
#include <future>
#include <map>
#include <numeric>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "estgraph/error.hpp"
#include "estgraph/framework/isolated_run.hpp"

namespace estgraph::framework {
namespace {

/// Job j yields metric "j" = j² and "pid" = its worker's pid; job 7 dies of SIGSEGV, job 13
/// calls exit(9), job 21 throws.
void faulty_body(int job, const IsolatedRunChannel& channel, RunReporter& reporter, Metrics& metrics) {
  channel.node_started(job % 3);
  if (job == 7) {
    std::signal(SIGSEGV, SIG_DFL);
    std::raise(SIGSEGV);
  }
  if (job == 13) std::exit(9);
  if (job == 21) throw Error("job 21 refused");
  reporter.count("body", "counted", 1.0);
  metrics["j"] = static_cast<double>(job) * job;
  metrics["pid"] = static_cast<double>(::getpid());
}

struct PoolRecord {
  std::map<int, IsolatedRunOutcome> outcomes;
  int duplicates = 0;
};

PoolRecord run_pool(int jobs, int batch, int parallel) {
  std::vector<int> all(static_cast<std::size_t>(jobs));
  std::iota(all.begin(), all.end(), 0);
  PoolRecord record;
  IsolatedPoolCallbacks callbacks;
  callbacks.keep_starting = [] { return true; };
  callbacks.run_ended = [&](IsolatedRunOutcome& outcome) {
    if (!record.outcomes.emplace(outcome.job, outcome).second) ++record.duplicates;
    return true;
  };
  callbacks.start_failed = [](int, std::exception_ptr error) -> bool { std::rethrow_exception(error); };
  run_isolated_pool(all, batch, parallel, faulty_body, 0, nullptr, callbacks);
  return record;
}

TEST(IsolatedRunPool, EveryJobEndsOnceAndOnlyTheFaultyOnesFail) {
  for (const auto& [batch, parallel] : std::vector<std::pair<int, int>>{{1, 1}, {4, 2}, {32, 3}}) {
    SCOPED_TRACE("batch " + std::to_string(batch) + ", parallel " + std::to_string(parallel));
    const PoolRecord record = run_pool(30, batch, parallel);
    EXPECT_EQ(record.duplicates, 0);
    ASSERT_EQ(record.outcomes.size(), 30u);
    std::set<double> pids;
    for (const auto& [job, outcome] : record.outcomes) {
      SCOPED_TRACE("job " + std::to_string(job));
      EXPECT_EQ(outcome.last_node, job % 3);
      if (job == 7) {
        EXPECT_EQ(outcome.status, IsolatedRunOutcome::Status::Died);
        EXPECT_EQ(outcome.message, "killed by signal 11 (SIGSEGV)");
      } else if (job == 13) {
        EXPECT_EQ(outcome.status, IsolatedRunOutcome::Status::Died);
        EXPECT_EQ(outcome.message, "exited with status 9 before the run completed (exit() called in it?)");
      } else if (job == 21) {
        EXPECT_EQ(outcome.status, IsolatedRunOutcome::Status::Threw);
        EXPECT_EQ(outcome.message, "job 21 refused");
      } else {
        ASSERT_EQ(outcome.status, IsolatedRunOutcome::Status::Completed);
        EXPECT_EQ(outcome.metrics.at("j"), static_cast<double>(job) * job);
        EXPECT_EQ(outcome.counters.at("body.counted"), 1.0);
        EXPECT_NE(outcome.metrics.at("pid"), static_cast<double>(::getpid()));  // not in the host
        pids.insert(outcome.metrics.at("pid"));
      }
    }
    // Batches of one: a worker per job; otherwise far fewer workers than jobs.
    if (batch == 1) EXPECT_EQ(pids.size(), 27u);
    if (batch == 32) EXPECT_EQ(pids.size(), 3u);  // one batch, restarted after jobs 7 and 13
  }
}

TEST(IsolatedRunPool, StopsStartingWorkersWhenTold) {
  std::vector<int> all(40);
  std::iota(all.begin(), all.end(), 0);
  int ended = 0;
  IsolatedPoolCallbacks callbacks;
  callbacks.keep_starting = [&] { return ended < 5; };
  callbacks.run_ended = [&](IsolatedRunOutcome&) { return ++ended < 5; };
  callbacks.start_failed = [](int, std::exception_ptr) { return false; };
  run_isolated_pool(all, 1, 2, [](int, const IsolatedRunChannel&, RunReporter&, Metrics&) {}, 0, nullptr, callbacks);
  EXPECT_GE(ended, 5);
  EXPECT_LE(ended, 6);  // the worker running beside the fifth one ends its run
}

TEST(IsolatedRunPool, RefusesToForkBesideAnotherThread) {
  std::promise<void> release;
  std::thread other([future = release.get_future()]() mutable { future.wait(); });
  IsolatedPoolCallbacks callbacks;
  callbacks.keep_starting = [] { return true; };
  callbacks.run_ended = [](IsolatedRunOutcome&) { return true; };
  callbacks.start_failed = [](int, std::exception_ptr) { return true; };
  try {
    run_isolated_pool({0, 1}, 1, 1, faulty_body, 0, nullptr, callbacks);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "--isolate: the host has 2 threads where it forks its worker processes, and a fork() beside other "
              "threads can leave a worker blocked on a lock for ever (an estgraph bug: please report it)");
  }
  release.set_value();
  other.join();
}

}  // namespace
}  // namespace estgraph::framework
